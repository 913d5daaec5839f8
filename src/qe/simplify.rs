//! Formula simplification: REDLOG-style "smart simplification" over normal-form atoms.
//!
//! [`simplify`] returns a formula equivalent to its input over the reals, smaller or equal in
//! practice, printed in a deterministic order so that QE answers print small and stable.
//! Quantifiers are kept: a quantified subformula is simplified inside, never eliminated.
//!
//! # Atoms
//! Atoms are first put in normal form ([`super::atom`]).
//!
//! # Connectives
//! `not` is pushed into atoms (and through quantifiers, which turns `ex` into `all`),
//! `==>` becomes a disjunction, `<==>` is expanded only when both sides are small and
//! quantifier-free. Nested conjunctions and disjunctions are flattened, constants folded,
//! duplicates removed. Atoms over the same *key* are merged: the key of `q rel 0` is the
//! canonical associate `N` of the non-constant part of `q`, so that `q rel 0` says `N` lies in a
//! set of reals with one rational breakpoint (`2*x + 2*y - 3 < 0` is `x + y < 3/2`). The sets of a
//! conjunction are intersected and those of a disjunction united, exactly (finite unions of
//! points and open intervals with rational ends), which covers `p < 0 and p <= 0` (`p < 0`),
//! `p <= 0 and p >= 0` (`p = 0`), `p < 0 or p > 0` (`p <> 0`), `p and -p`, scaled copies and
//! constant offsets (`x > 1 and x > 3` is `x > 3`). The merged sets of a conjunction's atoms are
//! *knowledge* when its other members are simplified (and the negated atoms of a disjunction for
//! its other members): an atom implied by the knowledge becomes `true`, one contradicting it
//! `false` (`x > 0 and (x < 0 or y > 0)` is `x > 0 and y > 0`), also inside quantifiers for
//! polynomials free of the bound variables. Knowledge also
//! * fixes variables: a sibling `v = t` (or `v <> t` in a disjunction) substitutes `t` for `v` in
//!   the other members (`a = 0 and a*b + c > 0` is `a = 0 and c > 0`);
//! * divides out known strict signs: `a > 0 and a^2 - a > 0` is `a > 0 and a - 1 > 0`, then
//!   merged to `a - 1 > 0`;
//! * lets a set be described relative to what is known: of the set itself, its union with the
//!   complement of the knowledge and its intersection with it, the shortest description wins
//!   (`a = 0 or (4*a - 1 <= 0 and a <> 0)` is `4*a - 1 <= 0`).
//!
//! Absorption removes
//! `A or B` next to `A` in a conjunction, and a disjunction whose disjuncts include those of
//! another member (duals likewise); a member shared by several dual members is factored out
//! (`(A and X) or (A and Y)` is `A and (X or Y)`). Members are sorted by (kind, degree, printed
//! text).
//! Finally the whole pass repeats until nothing changes (at most [`MAX_ROUNDS`] rounds), so the
//! result is a fixed point in practice: `simplify(simplify(f)) == simplify(f)`.
//!
//! Every step is an equivalence over the reals; no floating-point value takes part.

use crate::arith::{RSet, Rat, Rel};
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, Var};
use crate::hash::FastMap;
use std::collections::BTreeMap;

use super::atom::{key_of, normalize_atom, set_formula, STAGE};

/// The most rounds of the whole pass [`simplify`] runs before returning.
pub const MAX_ROUNDS: usize = 8;

/// Junctions with more members than this are not searched for common factors.
const MAX_FACTOR_MEMBERS: usize = 32;

/// Simplify a formula (see the module documentation). Quantified subformulas are simplified
/// inside, not eliminated.
///
/// Given any formula; returns an equivalent one, a fixed point of the pass in practice.
///
/// ```
/// use qeplan::{logic::parse_formula, qe::simplify::simplify, Budget};
/// let b = Budget::default();
/// let f = parse_formula("x^2*y > 0 and 2*y >= 0 and not (x < 0 or x > 0)", &b).unwrap();
/// assert_eq!(simplify(&f, &b).unwrap().to_string(), "false");
/// ```
///
/// # Errors
/// [`crate::Error::Budget`] (stage "simplification", or a polynomial stage) if the budget runs
/// out.
pub fn simplify(f: &Formula, budget: &Budget) -> Result<Formula> {
    let mut s = Simp { budget, cache: FastMap::default() };
    let mut cur = s.simp(f, false, &Know::default())?;
    // The pass is a function of its input: an input it returns unchanged is a fixed point
    // already (the driver simplifies formulas that are simplified), no confirming pass.
    if cur == *f {
        return Ok(cur);
    }
    for _ in 1..MAX_ROUNDS {
        let next = s.simp(&cur, false, &Know::default())?;
        if next == cur {
            break;
        }
        cur = next;
    }
    Ok(cur)
}

// ---------------------------------------------------------------------------------------------
// The pass.

/// What is known about keys: `N` lies in the set.
type Know = FastMap<MPoly, RSet>;

struct Simp<'b> {
    budget: &'b Budget,
    cache: FastMap<Atom, Formula>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Op {
    And,
    Or,
}

thread_local! {
    /// Normal forms of atoms shared by every [`simplify`] call within one [`AtomCache`] scope
    /// (one quantifier elimination: its steps simplify overlapping formulas again and again).
    static SHARED: std::cell::RefCell<Option<FastMap<Atom, Formula>>> = const { std::cell::RefCell::new(None) };
}

/// The most atoms the shared cache holds before it is emptied.
const SHARED_LEN: usize = 1 << 16;

/// While alive, [`simplify`] calls on this thread share the atoms' normal forms (a hit costs
/// one step, as within one call). Scopes nest: only the outermost one empties the cache when
/// dropped, so what a request pays does not depend on the requests before it.
pub struct AtomCache {
    outermost: bool,
}

impl AtomCache {
    pub fn enter() -> AtomCache {
        let outermost = SHARED.with(|c| {
            let mut c = c.borrow_mut();
            if c.is_none() {
                *c = Some(FastMap::default());
                true
            } else {
                false
            }
        });
        AtomCache { outermost }
    }
}

impl Drop for AtomCache {
    fn drop(&mut self) {
        if self.outermost {
            SHARED.with(|c| *c.borrow_mut() = None);
        }
    }
}

impl Simp<'_> {
    /// The normal form of `a` (negated if `neg`) with the variables `know` fixes substituted;
    /// the atom is copied only when it changes.
    fn known_atom(&mut self, a: &Atom, neg: bool, know: &Know) -> Result<Formula> {
        if !neg && !fixes_a_variable(a, know) {
            return self.atom(a);
        }
        let a = subst_known(if neg { a.negate() } else { a.clone() }, know, self.budget)?;
        self.atom(&a)
    }

    /// The normal form of an atom, from the elimination's shared cache when one is open (one
    /// lookup), else from this call's.
    fn atom(&mut self, a: &Atom) -> Result<Formula> {
        let shared = SHARED.with(|c| c.borrow().as_ref().map(|m| m.get(a).cloned()));
        match shared {
            Some(Some(f)) => {
                self.budget.spend(STAGE, 1)?;
                return Ok(f);
            }
            Some(None) => {
                let f = normalize_atom(a, self.budget)?;
                SHARED.with(|c| {
                    if let Some(m) = c.borrow_mut().as_mut() {
                        if m.len() >= SHARED_LEN {
                            m.clear();
                        }
                        m.insert(a.clone(), f.clone());
                    }
                });
                return Ok(f);
            }
            None => {}
        }
        if let Some(f) = self.cache.get(a) {
            self.budget.spend(STAGE, 1)?;
            return Ok(f.clone());
        }
        let f = normalize_atom(a, self.budget)?;
        self.cache.insert(a.clone(), f.clone());
        Ok(f)
    }

    /// Simplify `f` (negated if `neg`) given the knowledge `know`.
    fn simp(&mut self, f: &Formula, neg: bool, know: &Know) -> Result<Formula> {
        self.budget.spend(STAGE, 1)?;
        Ok(match f {
            Formula::True => Formula::constant(!neg),
            Formula::False => Formula::constant(neg),
            Formula::Not(g) => self.simp(g, !neg, know)?,
            Formula::Atom(a) => {
                let g = self.known_atom(a, neg, know)?;
                match g {
                    Formula::Atom(_) => self.junction(Op::And, vec![(&g, false)], know)?,
                    Formula::And(_) | Formula::Or(_) => self.junction_normalized(g, know)?,
                    g => g,
                }
            }
            Formula::And(v) | Formula::Or(v) => {
                let is_and = matches!(f, Formula::And(_)) != neg;
                let op = if is_and { Op::And } else { Op::Or };
                self.junction(op, v.iter().map(|c| (c, neg)).collect(), know)?
            }
            Formula::Implies(a, b) => {
                if neg {
                    self.junction(Op::And, vec![(a, false), (b, true)], know)?
                } else {
                    self.junction(Op::Or, vec![(a, true), (b, false)], know)?
                }
            }
            Formula::Equiv(a, b) => {
                let a1 = self.simp(a, false, know)?;
                let b1 = self.simp(b, neg, know)?; // not (a <==> b) is a <==> not b
                match (&a1, &b1) {
                    (Formula::True, _) => b1,
                    (Formula::False, _) => self.simp(&b1, true, know)?,
                    (_, Formula::True) => a1,
                    (_, Formula::False) => self.simp(&a1, true, know)?,
                    _ if a1 == b1 => Formula::True,
                    _ if small_qf(&a1) && small_qf(&b1) => {
                        let x = Formula::And(vec![a1.clone(), b1.clone()]);
                        let y = Formula::And(vec![Formula::Not(Box::new(a1)), Formula::Not(Box::new(b1))]);
                        self.junction(Op::Or, vec![(&x, false), (&y, false)], know)?
                    }
                    _ => {
                        let (mut l, mut r) = (a1, b1);
                        if sort_key(&r) < sort_key(&l) {
                            std::mem::swap(&mut l, &mut r);
                        }
                        Formula::Equiv(Box::new(l), Box::new(r))
                    }
                }
            }
            Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
                let exists = matches!(f, Formula::Exists(..)) != neg;
                // Knowledge about polynomials free of the bound variables stays valid inside.
                let inner: Know =
                    know.iter().filter(|(n, _)| !vs.iter().any(|&v| n.contains_var(v))).map(|(n, s)| (n.clone(), s.clone())).collect();
                let body = self.simp(body, neg, &inner)?;
                let free = body.free_vars();
                let vs: Vec<Var> = vs.iter().copied().filter(|v| free.contains(v)).collect();
                if exists {
                    Formula::exists(vs, body)
                } else {
                    Formula::forall(vs, body)
                }
            }
        })
    }

    /// A conjunction or disjunction of normalised atoms (from [`normalize_atom`]) under `know`.
    fn junction_normalized(&mut self, g: Formula, know: &Know) -> Result<Formula> {
        let (op, v) = match g {
            Formula::And(v) => (Op::And, v),
            Formula::Or(v) => (Op::Or, v),
            g => return Ok(g),
        };
        let refs: Vec<(&Formula, bool)> = v.iter().map(|c| (c, false)).collect();
        self.junction(op, refs, know)
    }

    /// `op` over the children (each negated if its flag is set) under `know`.
    fn junction(&mut self, op: Op, children: Vec<(&Formula, bool)>, know: &Know) -> Result<Formula> {
        // Syntactic flattening: members of the same effective connective are spliced.
        let mut flat: Vec<(&Formula, bool)> = Vec::new();
        let mut stack: Vec<(&Formula, bool)> = children.into_iter().rev().collect();
        while let Some((f, neg)) = stack.pop() {
            self.budget.spend(STAGE, 1)?;
            match f {
                Formula::Not(g) => stack.push((g, !neg)),
                Formula::And(v) | Formula::Or(v) if (matches!(f, Formula::And(_)) != neg) == (op == Op::And) => {
                    stack.extend(v.iter().rev().map(|c| (c, neg)));
                }
                Formula::Implies(a, b) if (op == Op::And) == neg => {
                    // a ==> b is (not a) or b; not (a ==> b) is a and not b.
                    stack.push((b, neg));
                    stack.push((a, !neg));
                }
                _ => flat.push((f, neg)),
            }
        }
        let absorbing = Formula::constant(op == Op::Or);
        // Groups of atoms by key (BTreeMap on the printed key for a deterministic order).
        let mut groups: BTreeMap<String, (MPoly, RSet)> = BTreeMap::new();
        let mut others: Vec<Formula> = Vec::new();
        let mut rest: Vec<(&Formula, bool)> = Vec::new();
        let mut pending: Vec<Formula> = Vec::new();
        for (f, neg) in flat {
            if let Formula::Atom(a) = f {
                pending.push(self.known_atom(a, neg, know)?);
            } else if matches!(f, Formula::True | Formula::False) {
                pending.push(if neg { f.clone().not() } else { f.clone() });
            } else {
                rest.push((f, neg));
            }
        }
        // Sibling atoms fixing a variable (`v = t` in a conjunction, `v <> t` in a disjunction,
        // where the other members may assume `v = t`) substitute it in the other atoms.
        let fix_rel = if op == Op::And { Rel::Eq } else { Rel::Ne };
        let mut fixed: Vec<(Var, Rat, usize)> = Vec::new();
        for (i, g) in pending.iter().enumerate() {
            if let Formula::Atom(a) = g {
                if a.rel == fix_rel && a.poly.total_degree() == 1 && a.poly.vars().len() == 1 {
                    let v = a.poly.vars()[0];
                    if fixed.iter().all(|(w, _, _)| *w != v) {
                        let cs = a.poly.coeffs_in(v);
                        fixed.push((v, -(&cs[0].constant_term() / &cs[1].constant_term()), i));
                    }
                }
            }
        }
        if !fixed.is_empty() {
            for (i, slot) in pending.iter_mut().enumerate() {
                if fixed.iter().any(|&(_, _, j)| j == i) {
                    continue;
                }
                let g = &*slot;
                if !g.atoms().iter().any(|a| fixed.iter().any(|(v, _, _)| a.poly.contains_var(*v))) {
                    continue;
                }
                let budget = self.budget;
                let mut err = None;
                let sub = g.map_atoms(&mut |a: &Atom| {
                    let mut p = a.poly.clone();
                    for (v, t, _) in &fixed {
                        match p.subst_rat_budgeted(*v, t, STAGE, budget) {
                            Ok(q) => p = q,
                            Err(e) => {
                                err.get_or_insert(e);
                                return Formula::True;
                            }
                        }
                    }
                    Formula::atom(p, a.rel)
                });
                if let Some(e) = err {
                    return Err(e.into());
                }
                *slot = self.simp(&sub, false, &Know::default())?;
            }
        }
        // Absorb the atoms; `add` returns false when the junction is decided.
        let decided = |groups: &mut BTreeMap<String, (MPoly, RSet)>, others: &mut Vec<Formula>, g: Formula| -> bool {
            let mut todo = vec![g];
            while let Some(g) = todo.pop() {
                match g {
                    Formula::True | Formula::False => {
                        if g == absorbing {
                            return true;
                        }
                    }
                    Formula::And(v) if op == Op::And => todo.extend(v),
                    Formula::Or(v) if op == Op::Or => todo.extend(v),
                    Formula::Atom(a) => match key_of(&a) {
                        Some((n, s)) => {
                            let k = n.to_string();
                            match groups.get_mut(&k) {
                                Some((_, old)) => *old = if op == Op::And { old.meet(&s) } else { old.join(&s) },
                                None => {
                                    groups.insert(k, (n, s));
                                }
                            }
                        }
                        None => others.push(Formula::Atom(a)),
                    },
                    g => others.push(g),
                }
            }
            false
        };
        for g in pending {
            if decided(&mut groups, &mut others, g) {
                return Ok(absorbing);
            }
        }
        // Knowledge for the other members. The outer knowledge is copied twice here and its keys
        // printed once to sort them below: charged by its size, as nested junctions pay it again
        // at every level.
        self.budget.spend(STAGE, know.keys().map(|n| 2 + 6 * n.len() as u64).sum::<u64>() + groups.len() as u64)?;
        // (Only junctions with non-atom members need the copy.)
        if !rest.is_empty() {
            let mut inner = know.clone();
            for (n, s) in groups.values() {
                let s = if op == Op::And { s.clone() } else { s.complement() };
                let e = inner.entry(n.clone()).or_insert_with(RSet::full);
                *e = e.meet(&s);
            }
            for (f, neg) in rest {
                let g = self.simp(f, neg, &inner)?;
                if decided(&mut groups, &mut others, g) {
                    return Ok(absorbing);
                }
            }
        }
        // A key of known strict sign that divides a sign condition's key is divided out:
        // `a > 0 and a^2 - a > 0` is `a > 0 and a - 1 > 0`. The signs known here: the outer
        // knowledge met with the groups' sets (read in place, not copied).
        let mut signs: Vec<(MPoly, i32)> = Vec::new();
        {
            let mut grouped: FastMap<&MPoly, RSet> = FastMap::default();
            for (n, s) in groups.values() {
                let s = if op == Op::And { s.clone() } else { s.complement() };
                let e = grouped.entry(n).or_insert_with(RSet::full);
                *e = e.meet(&s);
            }
            for (m, s) in know {
                if !grouped.contains_key(m) {
                    let sg = s.strict_sign();
                    if sg != 0 {
                        signs.push((m.clone(), sg));
                    }
                }
            }
            for (n, s) in grouped {
                let sg = match know.get(n) {
                    Some(k) => k.meet(&s).strict_sign(),
                    None => s.strict_sign(),
                };
                if sg != 0 {
                    signs.push((n.clone(), sg));
                }
            }
        }
        signs.sort_by_cached_key(|(m, _)| m.to_string());
        loop {
            let mut change = None;
            'find: for (k, (n, s)) in &groups {
                if s.breakpoints().len() != 1 || !s.breakpoints()[0].is_zero() || n.total_degree() < 2 {
                    continue;
                }
                for (m, sg) in &signs {
                    self.budget.spend(STAGE, (n.len() + m.len()) as u64)?;
                    if m == n || m.total_degree() >= n.total_degree() || m.vars().iter().any(|&v| !n.contains_var(v)) {
                        continue;
                    }
                    if let Some(r) = n.exact_div(m) {
                        change = Some((k.clone(), r, *sg));
                        break 'find;
                    }
                }
            }
            let Some((k, r, sg)) = change else { break };
            let (_, s) = groups.remove(&k).expect("the group just found");
            let rc = r.canonical_associate();
            // `s` has the one breakpoint 0, so reflecting it keeps that breakpoint.
            let s = if (sg < 0) != (r.lex_leading_sign() != rc.lex_leading_sign()) { s.reflected() } else { s };
            let g = set_formula(&rc, &s, op == Op::And);
            let g = self.simp(&g, false, &Know::default())?;
            if decided(&mut groups, &mut others, g) {
                return Ok(absorbing);
            }
        }
        // Atom groups against the outer knowledge, then back to formulas.
        let mut members: Vec<Formula> = Vec::new();
        for (n, s) in groups.values() {
            self.budget.spend(STAGE, s.breakpoints().len() as u64 + 1)?;
            let s = match know.get(n) {
                Some(k) => {
                    if op == Op::And {
                        if s.meet(k).is_empty() {
                            return Ok(absorbing);
                        }
                        if k.subset_of(s) {
                            continue;
                        }
                    } else {
                        if k.subset_of(s) {
                            return Ok(absorbing);
                        }
                        if s.meet(k).is_empty() {
                            continue;
                        }
                    }
                    s
                }
                None => s,
            };
            if (op == Op::And && s.is_empty()) || (op == Op::Or && s.is_full()) {
                return Ok(absorbing);
            }
            if (op == Op::And && s.is_full()) || (op == Op::Or && s.is_empty()) {
                continue;
            }
            // The shortest description, the connective's own on a tie: of the set itself, and
            // where the outer knowledge K holds, of the sets that agree with it on K.
            let mut cands = vec![s.clone()];
            if let Some(k) = know.get(n) {
                cands.push(s.join(&k.complement()));
                cands.push(s.meet(k));
            }
            let mut g: Option<Formula> = None;
            for c in &cands {
                if c.is_empty() || c.is_full() {
                    continue;
                }
                for conj in [op == Op::And, op != Op::And] {
                    let f = set_formula(n, c, conj);
                    if g.as_ref().map_or(true, |b| f.atoms().len() < b.atoms().len()) {
                        g = Some(f);
                    }
                }
            }
            let g = g.expect("the set itself is neither empty nor full");
            match g {
                Formula::And(v) if op == Op::And => members.extend(v),
                Formula::Or(v) if op == Op::Or => members.extend(v),
                g => members.push(g),
            }
        }
        members.extend(others);
        // Sort, remove duplicates, absorb.
        let mut keyed: Vec<(SortKey, Formula)> = members.into_iter().map(|f| (sort_key(&f), f)).collect();
        // The keys print every member in full (at every level of nesting): charged by length,
        // so that deep junctions over large members cannot outrun the budget.
        self.budget.spend(STAGE, keyed.iter().map(|(k, _)| k.2.len() as u64 / 3).sum())?;
        keyed.sort_by(|a, b| a.0.cmp(&b.0));
        keyed.dedup_by(|a, b| a.1 == b.1);
        self.budget.spend(STAGE, (keyed.len() * keyed.len()) as u64)?;
        let dual_members = |f: &Formula| -> Option<Vec<Formula>> {
            match (op, f) {
                (Op::And, Formula::Or(v)) | (Op::Or, Formula::And(v)) => Some(v.clone()),
                _ => None,
            }
        };
        let n = keyed.len();
        let mut drop = vec![false; n];
        for i in 0..n {
            let Some(di) = dual_members(&keyed[i].1) else { continue };
            for j in 0..n {
                if i == j || drop[j] {
                    continue;
                }
                let absorbed = match dual_members(&keyed[j].1) {
                    // j's members are a proper subset of i's: i is implied (and) / implies (or).
                    Some(dj) => dj.len() < di.len() && dj.iter().all(|x| di.contains(x)),
                    None => di.contains(&keyed[j].1),
                };
                if absorbed {
                    drop[i] = true;
                    break;
                }
            }
        }
        let out: Vec<Formula> =
            keyed.into_iter().zip(drop).filter(|(_, d)| !d).map(|((_, f), _)| f).collect();
        // Common members of dual members are factored out:
        // `(A and X) or (A and Y)` is `A and (X or Y)`, then simplified again.
        if let Some(f) = factor_common(op, &out) {
            self.budget.spend(STAGE, out.len() as u64)?;
            return self.simp(&f, false, know);
        }
        Ok(match (op, out.len()) {
            (Op::And, 0) => Formula::True,
            (Op::Or, 0) => Formula::False,
            (_, 1) => out.into_iter().next().expect("one member"),
            (Op::And, _) => Formula::And(out),
            (Op::Or, _) => Formula::Or(out),
        })
    }
}

/// `(A and X) or (A and Y) or Z` as `(A and (X or Y)) or Z` (dually for a conjunction of
/// disjunctions), for the member `A` shared by the most dual members (at least two); `None`
/// if no member is shared.
fn factor_common(op: Op, members: &[Formula]) -> Option<Formula> {
    fn dual_of(op: Op, f: &Formula) -> Option<&Vec<Formula>> {
        match (op, f) {
            (Op::Or, Formula::And(v)) | (Op::And, Formula::Or(v)) => Some(v),
            _ => None,
        }
    }
    let dual = |f| dual_of(op, f);
    let duals: Vec<(usize, &Vec<Formula>)> = members.iter().enumerate().filter_map(|(i, f)| dual(f).map(|v| (i, v))).collect();
    // Each factoring re-simplifies the junction: only for small ones (quadratic otherwise).
    if duals.len() < 2 || members.len() > MAX_FACTOR_MEMBERS {
        return None;
    }
    // The member shared by the most dual members (first in order on a tie).
    let mut best: Option<(&Formula, usize)> = None;
    for (_, v) in &duals {
        for a in v.iter() {
            let n = duals.iter().filter(|(_, w)| w.contains(a)).count();
            if n >= 2 && best.map_or(true, |(_, m)| n > m) {
                best = Some((a, n));
            }
        }
    }
    let (a, _) = best?;
    let group: Vec<usize> = duals.iter().filter(|(_, w)| w.contains(a)).map(|(i, _)| *i).collect();
    // Members common to the whole group.
    let common: Vec<Formula> =
        dual(&members[group[0]])?.iter().filter(|c| group.iter().all(|&i| dual(&members[i]).is_some_and(|w| w.contains(c)))).cloned().collect();
    let rests: Vec<Formula> = group
        .iter()
        .map(|&i| {
            let rest: Vec<Formula> = dual(&members[i]).into_iter().flatten().filter(|c| !common.contains(c)).cloned().collect();
            if op == Op::Or { Formula::and(rest) } else { Formula::or(rest) }
        })
        .collect();
    let inner = if op == Op::Or { Formula::or(rests) } else { Formula::and(rests) };
    let factored = if op == Op::Or { Formula::and([common, vec![inner]].concat()) } else { Formula::or([common, vec![inner]].concat()) };
    let mut out: Vec<Formula> = members.iter().enumerate().filter(|(i, _)| !group.contains(i)).map(|(_, f)| f.clone()).collect();
    out.push(factored);
    Some(if op == Op::Or { Formula::or(out) } else { Formula::and(out) })
}

/// Whether the knowledge fixes a variable of `a` to a value ([`subst_known`] would change it).
fn fixes_a_variable(a: &Atom, know: &Know) -> bool {
    !know.is_empty() && a.poly.vars().into_iter().any(|v| know.get(&MPoly::var(v)).and_then(RSet::single_point).is_some())
}

/// The atom with the variables that the knowledge fixes to a value replaced by it.
fn subst_known(mut a: Atom, know: &Know, budget: &Budget) -> Result<Atom> {
    if !know.is_empty() {
        for v in a.poly.vars() {
            if let Some(t) = know.get(&MPoly::var(v)).and_then(RSet::single_point) {
                a.poly = a.poly.subst_rat_budgeted(v, &t, STAGE, budget)?;
            }
        }
    }
    Ok(a)
}

/// Whether `f` is quantifier-free with few atoms (so expanding an equivalence is cheap).
fn small_qf(f: &Formula) -> bool {
    f.is_quantifier_free() && f.atoms().len() <= 4
}

type SortKey = (u8, u32, String);

/// Members sort atoms first (by total degree, then text), then conjunctions and disjunctions,
/// then quantified formulas.
fn sort_key(f: &Formula) -> SortKey {
    let (rank, deg) = match f {
        Formula::True | Formula::False => (0, 0),
        Formula::Atom(a) => (1, a.poly.total_degree()),
        Formula::And(_) | Formula::Or(_) | Formula::Not(_) | Formula::Implies(..) | Formula::Equiv(..) => (2, 0),
        Formula::Exists(..) | Formula::Forall(..) => (3, 0),
    };
    (rank, deg, f.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::parse_formula;

    fn s(src: &str) -> String {
        let b = Budget::default();
        simplify(&parse_formula(src, &b).unwrap(), &b).unwrap().to_string()
    }

    #[test]
    fn atoms() {
        assert_eq!(s("x^2 >= 0"), "true");
        assert_eq!(s("x^2*y > 0"), "x <> 0 and y > 0");
        assert_eq!(s("(x - y)^2 = 0"), "x - y = 0");
        assert_eq!(s("-2*x + 4 < 0"), "x - 2 > 0");
        assert_eq!(s("3 < 2"), "false");
    }

    #[test]
    fn merging() {
        assert_eq!(s("p < 0 and p <= 0"), "p < 0");
        assert_eq!(s("p <= 0 and p >= 0"), "p = 0");
        assert_eq!(s("p < 0 and -p < 0"), "false");
        assert_eq!(s("x + y < 0 or 2*x + 2*y > 0"), "x + y <> 0");
        assert_eq!(s("x > 1 and x > 3"), "x - 3 > 0");
        assert_eq!(s("x > 0 and (x < 0 or y > 0)"), "x > 0 and y > 0");
    }
}
