//! Virtual substitution: eliminating one existential quantifier of degree at most 2.
//!
//! Given a quantifier-free `phi(x, u)` in which `x` occurs with degree at most 2, compute a
//! quantifier-free formula in `u` equivalent to `ex x: phi`, as a disjunction of
//! `guard ∧ phi[x // t]` over finitely many *test values* `t`, each of which, when its disjunct
//! holds, is a witness for `x` (Weispfenning 1997, "Quantifier elimination for real algebra — the
//! quadratic case and beyond"; Košta's thesis; REDLOG's `ofsf`).
//!
//! # Method
//! 1. **Negation normal form.** `Not`, `Implies` and `Equiv` are pushed down to the atoms
//!    (`not (p < 0)` is `p >= 0`), leaving `And`/`Or` over atoms `p rel 0`. Such a formula is
//!    monotone in the truth values of its atoms, which the correctness argument below needs.
//! 2. **Degree reduction.** If every exponent of `x` is divisible by `g > 1`, `x^g` is renamed
//!    `x` (and `x >= 0` conjoined when `g` is even, since then `x^g` takes exactly the values
//!    `>= 0`). The test values are then values of `x^g`: [`eliminate_exists_reduced`] gives them
//!    as they are, [`eliminate_exists`] turns them into values of `x` ([`root_of_value`]) and
//!    refuses when one is not a quadratic root term (`ex x: x^4 = a` has the witness `a^(1/4)`).
//!    An atom of degree above 2 after reduction is refused as needing CAD.
//!    A *zero test* `x^k * q = 0` or `<> 0` (`q` free of `x`, `k >= 1`) does not count towards
//!    `g`: it says `x = 0 or q = 0` (resp. its negation), which is `x^g * q = 0` for every `g`, so
//!    it becomes `x * q rel 0` (`x*y = 1` solved for `y` leaves `x <> 0` next to
//!    `x^4 - a*x^2 + 1 = 0`), also when `g = 1` (`x^6 = 0` is `x = 0`).
//! 3. **Elimination set.** The set `{x : phi}` is a finite union of intervals whose ends are
//!    roots of atom polynomials `a2 x^2 + a1 x + a0` (not identically zero in `x`). If it is not
//!    empty it is unbounded below (test `-infinity`), or its infimum `r` is a root of some atom;
//!    by monotonicity `r` belongs to the set only if it is a root of a *weak* atom (`=`, `<=`,
//!    `>=`: test `r` itself), and otherwise `r + epsilon` belongs to it and `r` is a root of a
//!    *strict* atom (`<`, `>`, `<>`: test `r + epsilon`). The roots are the guarded terms
//!    `(-a1 ± sqrt(a1^2 - 4 a2 a0)) / (2 a2)` under `a2 <> 0 ∧ disc >= 0` and `-a0/a1` under
//!    `a2 = 0 ∧ a1 <> 0`. Guards on constant coefficients are decided at once; in generic mode
//!    a non-vanishing condition on a polynomial of the parameters only is *assumed*
//!    ([`VsContext::assumptions`]) and the degenerate branch dropped. Equal test values are
//!    merged (their guards or-ed).
//! 4. **Virtual substitution of a term** `(A + B sqrt C) / D` into `p rel 0`, `n = deg_x p`:
//!    `D^(n + n mod 2) p(t) = P + Q sqrt C` with polynomials `P, Q` (an even power of `D <> 0`, so
//!    the sign is kept), and, writing `R = P^2 - Q^2 C`:
//!    `P + Q sqrt C = 0 ⟺ P Q <= 0 ∧ R = 0`,
//!    `P + Q sqrt C < 0 ⟺ (P < 0 ∧ R > 0) ∨ (Q <= 0 ∧ (P < 0 ∨ R < 0))`,
//!    `P + Q sqrt C <= 0 ⟺ (P <= 0 ∧ R >= 0) ∨ (Q <= 0 ∧ R <= 0)`, and `>`, `>=` by negating
//!    `P, Q`; `<>` is the negation of `=`. With `B = 0` it is `P rel 0`.
//! 5. **Infinitesimals.** `p < 0` at `e + epsilon` iff `p(e) < 0`, or `p(e) = 0` and `p' < 0` at
//!    `e + epsilon` (recursively, ending at a constant); at `e - epsilon` the derivative's sign
//!    flips at each step. `p = 0` there iff every coefficient of `p` in `x` is 0. At `∓infinity`
//!    the sign of `p` is that of its leading non-vanishing coefficient (times `(-1)^k` at
//!    `-infinity`).
//! 6. **Output.** One disjunct `guard ∧ phi[x // t]` per test value, with constant atoms folded
//!    to `true`/`false` and `false` disjuncts dropped. The full simplifier lives elsewhere.
//!
//! Every decision here is symbolic or on exact rationals; nothing is approximated.

use super::{RootTerm, TestValue};
use crate::algebraic::Real;
use crate::arith::{Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, Monomial, UPoly, Var};
use crate::hash::{FastMap, FastSet};
use std::fmt;

const STAGE: &str = "virtual substitution";

/// Settings and state of a sequence of eliminations.
#[derive(Debug, Clone, Default)]
pub struct VsContext {
    /// Generic QE: assume non-degeneracy `p <> 0` for polynomials p in `params` only, instead of case splitting.
    pub generic: bool,
    /// The variables assumptions may mention (the input's free variables).
    pub params: Vec<Var>,
    /// Assumptions made so far (atoms `p <> 0`), appended to.
    pub assumptions: Vec<Formula>,
}

/// The result of [`eliminate_exists_reduced`]: the disjuncts with test values for `x^power`.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// The degree-reduction exponent `g` (1 when no reduction applied).
    pub power: u32,
    /// `ex x: phi` is the disjunction of the formulas; where one holds, giving `x^power` its test
    /// value (with `x >= 0` when `power` is even) makes `phi` true.
    pub disjuncts: Vec<(Formula, TestValue)>,
}

/// `ex x: phi` as a disjunction of guarded substitutions, each with a witness test value.
///
/// Given a quantifier-free `phi` (any Boolean structure) and the variable `x`.
/// Returns `(f_i, t_i)` such that `ex x: phi` is equivalent to `f_1 ∨ ... ∨ f_k` (under
/// `ctx.assumptions`, to which generic mode appends), no `f_i` mentions `x`, and wherever `f_i`
/// holds, `x := t_i` makes `phi` true (for an infinitesimal value: on an interval next to the
/// term). An empty list means false.
///
/// # Errors
/// [`Error::Unsupported`] ("needs CAD") when `x` has degree above 2 after degree reduction, or
/// when `phi` has a quantifier, or when degree reduction by `g` leaves a witness that is a
/// `g`-th root of a quadratic root term (not a root term itself; [`eliminate_exists_reduced`]
/// still eliminates); [`Error::Budget`] (stage "virtual substitution", "polynomial product").
pub fn eliminate_exists(x: Var, phi: &Formula, ctx: &mut VsContext, budget: &Budget) -> Result<Vec<(Formula, TestValue)>> {
    let red = eliminate_exists_reduced(x, phi, ctx, budget)?;
    if red.power == 1 {
        return Ok(red.disjuncts);
    }
    let mut out = Vec::with_capacity(red.disjuncts.len());
    for (f, t) in red.disjuncts {
        let Some(v) = root_of_value(&t, red.power, budget)? else {
            let which = match red.power {
                2 => "square root".to_string(),
                3 => "cube root".to_string(),
                g => format!("{g}th root"),
            };
            return Err(Error::unsupported(
                format!("the witness for `{x}` is the {which} of `{t}`, which is not a quadratic root term"),
                Some(format!("eliminate_exists_reduced gives the elimination with test values for {x}^{}", red.power)),
            ));
        };
        out.push((f, v));
    }
    Ok(out)
}

/// [`eliminate_exists`] with the test values for `x^power` after degree reduction (never
/// refuses a witness).
///
/// # Errors
/// As [`eliminate_exists`], except for the witness refusal.
pub fn eliminate_exists_reduced(x: Var, phi: &Formula, ctx: &mut VsContext, budget: &Budget) -> Result<Reduced> {
    // Step 1: negation normal form.
    let phi = nnf(phi, true)?;
    // Step 2: degree reduction; step 3: the degree check (on the user's atoms).
    let g = reduction_degree(&phi, x);
    let mut zero_tests = false;
    for a in phi.atoms() {
        let d = a.poly.degree_in(x);
        if let Some(k) = zero_test_power(a, x) {
            zero_tests |= k > 1;
            continue;
        }
        if d / g > 2 {
            let after = if g > 1 { format!(" ({} after degree reduction by {g})", d / g) } else { String::new() };
            return Err(Error::unsupported(
                format!("needs CAD: `{a}` has degree {d} in {x}{after}"),
                Some("virtual substitution handles variables of degree at most 2".to_string()),
            ));
        }
    }
    let phi = if g > 1 || zero_tests {
        let r = phi.map_atoms(&mut |a| match zero_test_power(a, x) {
            Some(k) => Formula::atom_folded(reduce_poly(&a.poly, x, k), a.rel),
            None => Formula::atom_folded(reduce_poly(&a.poly, x, g), a.rel),
        });
        if g > 1 && g % 2 == 0 {
            Formula::and(vec![r, Formula::atom(MPoly::var(x), Rel::Ge)])
        } else {
            r
        }
    } else {
        phi
    };
    let atoms: Vec<Atom> = {
        let mut seen = FastSet::default();
        phi.atoms().into_iter().filter(|a| seen.insert(*a)).cloned().collect()
    };
    // Step 4: the elimination set, equal values merged.
    let mut set: Vec<(TestValue, Vec<Formula>)> = vec![(TestValue::MinusInfinity, vec![Formula::True])];
    let mut index: FastMap<TestValue, usize> = FastMap::default();
    index.insert(TestValue::MinusInfinity, 0);
    for a in &atoms {
        budget.spend(STAGE, 1 + a.poly.len() as u64)?;
        if a.poly.degree_in(x) == 0 {
            continue;
        }
        for (guard, root) in atom_roots(&a.poly, x, ctx, budget)? {
            let value = if a.rel.is_weak() { TestValue::Term(root) } else { TestValue::PlusEpsilon(root) };
            match index.get(&value) {
                Some(&i) => {
                    // At most three guards per value and atom polynomial: a short list.
                    let gs = &mut set[i].1;
                    if !gs.contains(&guard) {
                        gs.push(guard)
                    }
                }
                None => {
                    index.insert(value.clone(), set.len());
                    set.push((value, vec![guard]));
                }
            }
        }
    }
    // Steps 5-7: guard ∧ phi[x // t].
    let mut disjuncts = Vec::new();
    for (value, guards) in set {
        let guard = Formula::or(guards);
        if guard == Formula::False {
            continue;
        }
        let body = subst_nnf(&phi, x, &value, budget)?;
        let f = Formula::and(vec![guard, body]);
        if f != Formula::False {
            disjuncts.push((f, value));
        }
    }
    Ok(Reduced { power: g, disjuncts })
}

/// Virtual substitution of a test value for `x` into a quantifier-free formula.
///
/// Returns a formula without `x` and without square roots, equivalent to `phi[x := t]` wherever
/// the term's denominator is non-zero and its radicand non-negative (for an infinitesimal value:
/// to "`phi` holds on an interval `(e, e + δ)`", resp. `(e - δ, e)`, `(-∞, -M)`, `(M, ∞)`).
/// Any degree in `x` is accepted.
///
/// # Errors
/// [`Error::Unsupported`] for a quantifier inside `phi`; [`Error::Budget`].
pub fn substitute(phi: &Formula, x: Var, t: &TestValue, budget: &Budget) -> Result<Formula> {
    let phi = nnf(phi, true)?;
    subst_nnf(&phi, x, t, budget)
}

// ---------------------------------------------------------------------------------------------
// Normal form and degree reduction

/// Negation normal form of `f` (`positive = false`: of `not f`), constants folded.
fn nnf(f: &Formula, positive: bool) -> Result<Formula> {
    Ok(match f {
        Formula::True => if positive { Formula::True } else { Formula::False },
        Formula::False => if positive { Formula::False } else { Formula::True },
        Formula::Atom(a) => {
            let a = if positive { a.clone() } else { a.negate() };
            Formula::atom_folded(a.poly, a.rel)
        }
        Formula::Not(g) => nnf(g, !positive)?,
        Formula::And(gs) | Formula::Or(gs) => {
            let parts = gs.iter().map(|g| nnf(g, positive)).collect::<Result<Vec<_>>>()?;
            if matches!(f, Formula::And(_)) == positive {
                and_dedup(parts)
            } else {
                or_dedup(parts)
            }
        }
        Formula::Implies(a, b) => {
            if positive {
                or_dedup(vec![nnf(a, false)?, nnf(b, true)?])
            } else {
                and_dedup(vec![nnf(a, true)?, nnf(b, false)?])
            }
        }
        Formula::Equiv(a, b) => {
            let (pa, na, pb, nb) = (nnf(a, true)?, nnf(a, false)?, nnf(b, true)?, nnf(b, false)?);
            if positive {
                or_dedup(vec![and_dedup(vec![pa, pb]), and_dedup(vec![na, nb])])
            } else {
                or_dedup(vec![and_dedup(vec![pa, nb]), and_dedup(vec![na, pb])])
            }
        }
        Formula::Exists(..) | Formula::Forall(..) => {
            return Err(Error::unsupported(
                format!("virtual substitution needs a quantifier-free formula, got `{f}`"),
                None,
            ))
        }
    })
}

/// [`Formula::and`] without repeated conjuncts.
fn and_dedup(v: Vec<Formula>) -> Formula {
    match Formula::and(v) {
        Formula::And(parts) => Formula::and(dedup(parts)),
        f => f,
    }
}

/// [`Formula::or`] without repeated disjuncts.
fn or_dedup(v: Vec<Formula>) -> Formula {
    match Formula::or(v) {
        Formula::Or(parts) => Formula::or(dedup(parts)),
        f => f,
    }
}

/// The formulas without repeats, in first-occurrence order (linear time: a wide conjunction
/// must not cost quadratically many comparisons).
fn dedup(parts: Vec<Formula>) -> Vec<Formula> {
    let mut seen: FastSet<Formula> = FastSet::with_capacity_and_hasher(parts.len(), Default::default());
    parts.into_iter().filter(|p| seen.insert(p.clone())).collect()
}

/// The gcd of the exponents of `x` in the formula's atoms (1 if `x` does not occur).
fn reduction_degree(phi: &Formula, x: Var) -> u32 {
    fn gcd(a: u32, b: u32) -> u32 {
        if b == 0 { a } else { gcd(b, a % b) }
    }
    let mut g = 0;
    for a in phi.atoms() {
        if zero_test_power(a, x).is_some() {
            continue;
        }
        for (m, _) in a.poly.terms() {
            g = gcd(g, m.degree_in(x));
        }
    }
    g.max(1)
}

/// `Some(k)` for a zero test `x^k * q = 0` or `x^k * q <> 0` with `k >= 1` and `q` free of `x`
/// (every term has degree `k` in `x`): its truth depends only on whether `x^g` is zero, for any
/// `g`, so degree reduction may ignore its exponent.
fn zero_test_power(a: &Atom, x: Var) -> Option<u32> {
    if !matches!(a.rel, Rel::Eq | Rel::Ne) {
        return None;
    }
    let mut k = None;
    for (m, _) in a.poly.terms() {
        let e = m.degree_in(x);
        if e == 0 || k.is_some_and(|k| k != e) {
            return None;
        }
        k = Some(e);
    }
    k
}

/// `p` with every `x^(g k)` replaced by `x^k` (every exponent of `x` divisible by `g`).
fn reduce_poly(p: &MPoly, x: Var, g: u32) -> MPoly {
    MPoly::from_terms(p.terms().map(|(m, c)| {
        let pairs: Vec<(Var, u32)> = m.pairs().iter().map(|&(v, e)| (v, if v == x { e / g } else { e })).collect();
        (c.clone(), Monomial::from_pairs(&pairs))
    }))
}

// ---------------------------------------------------------------------------------------------
// The elimination set

/// The condition `p <> 0`: `None` if `p` is identically zero, `Some(true)` for a non-zero
/// constant or (generic mode) an assumed parameter polynomial, otherwise the atom.
fn nonzero(p: &MPoly, ctx: &mut VsContext) -> Option<Formula> {
    if p.is_zero() {
        return None;
    }
    if p.as_constant().is_some() {
        return Some(Formula::True);
    }
    if ctx.generic && p.vars().iter().all(|v| ctx.params.contains(v)) {
        let a = Formula::atom(p.clone(), Rel::Ne);
        if !ctx.assumptions.contains(&a) {
            ctx.assumptions.push(a);
        }
        return Some(Formula::True);
    }
    Some(Formula::atom(p.clone(), Rel::Ne))
}

/// The guarded roots of `p` (degree 1 or 2 in `x`) as root terms.
fn atom_roots(p: &MPoly, x: Var, ctx: &mut VsContext, budget: &Budget) -> Result<Vec<(Formula, RootTerm)>> {
    let cs = p.coeffs_in(x);
    let zero = MPoly::zero();
    let a0 = &cs[0];
    let a1 = cs.get(1).unwrap_or(&zero);
    let a2 = cs.get(2).unwrap_or(&zero);
    let mut out = Vec::new();
    let mut linear_possible = true;
    if let Some(nz2) = nonzero(a2, ctx) {
        // a2 <> 0: the quadratic formula.
        let disc = &mul(a1, a1, budget)? - &mul(a2, a0, budget)?.scale(&Rat::from_i64(4));
        let two_a2 = a2.scale(&Rat::from_i64(2));
        let guard = Formula::and(vec![nz2.clone(), Formula::atom_folded(disc.clone(), Rel::Ge)]);
        if guard != Formula::False {
            if disc.is_zero() {
                out.push((guard, RootTerm::rational(-a1, two_a2)));
            } else {
                for s in [1, -1] {
                    let t = RootTerm::make(-a1, MPoly::constant(Rat::from_i64(s)), disc.clone(), two_a2.clone());
                    out.push((guard.clone(), t));
                }
            }
        }
        // The linear branch a2 = 0 is impossible when a2 is known or assumed non-zero.
        linear_possible = nz2 != Formula::True;
    }
    if linear_possible {
        if let Some(nz1) = nonzero(a1, ctx) {
            let guard = Formula::and(vec![Formula::atom_folded(a2.clone(), Rel::Eq), nz1]);
            if guard != Formula::False {
                out.push((guard, RootTerm::rational(-a0, a1.clone())));
            }
        }
    }
    Ok(out)
}

fn mul(a: &MPoly, b: &MPoly, budget: &Budget) -> Result<MPoly> {
    Ok(a.mul_budgeted(b, budget)?)
}

// ---------------------------------------------------------------------------------------------
// Virtual substitution

fn subst_nnf(phi: &Formula, x: Var, t: &TestValue, budget: &Budget) -> Result<Formula> {
    Ok(match phi {
        Formula::True | Formula::False => phi.clone(),
        Formula::Atom(a) => subst_atom(&a.poly, a.rel, x, t, budget)?,
        Formula::And(gs) => {
            let mut parts = Vec::with_capacity(gs.len());
            for g in gs {
                let s = subst_nnf(g, x, t, budget)?;
                if s == Formula::False {
                    return Ok(Formula::False);
                }
                parts.push(s);
            }
            and_dedup(parts)
        }
        Formula::Or(gs) => {
            let mut parts = Vec::with_capacity(gs.len());
            for g in gs {
                let s = subst_nnf(g, x, t, budget)?;
                if s == Formula::True {
                    return Ok(Formula::True);
                }
                parts.push(s);
            }
            or_dedup(parts)
        }
        // nnf leaves only And/Or/atoms/constants.
        _ => return Err(Error::unsupported(format!("virtual substitution into `{phi}`"), None)),
    })
}

/// `(p rel 0)[x // t]`.
fn subst_atom(p: &MPoly, rel: Rel, x: Var, t: &TestValue, budget: &Budget) -> Result<Formula> {
    budget.spend(STAGE, 1 + p.len() as u64)?;
    if p.degree_in(x) == 0 {
        return Ok(Formula::atom_folded(p.clone(), rel));
    }
    match t {
        TestValue::Term(r) => subst_term(p, rel, x, r, budget),
        TestValue::PlusEpsilon(r) => subst_eps(p, rel, x, (r, false), budget),
        TestValue::MinusEpsilon(r) => subst_eps(p, rel, x, (r, true), budget),
        TestValue::MinusInfinity => subst_inf(p, rel, x, true, budget),
        TestValue::PlusInfinity => subst_inf(p, rel, x, false, budget),
    }
}

/// `(p rel 0)[x // (A + B sqrt C)/D]` for a term.
fn subst_term(p: &MPoly, rel: Rel, x: Var, t: &RootTerm, budget: &Budget) -> Result<Formula> {
    let cs = p.coeffs_in(x);
    if cs.len() <= 1 {
        return Ok(Formula::atom_folded(p.clone(), rel));
    }
    let n = cs.len() - 1;
    let has_root = !t.b.is_zero() && !t.c.is_zero();
    // (A + B sqrt C)^k = pk + qk sqrt C and D^j, for k, j = 0..=n.
    let mut pows = vec![(MPoly::one(), MPoly::zero())];
    let mut dpows = vec![MPoly::one()];
    let bc = if has_root { mul(&t.b, &t.c, budget)? } else { MPoly::zero() };
    for k in 1..=n {
        budget.spend(STAGE, 1)?;
        let (pk, qk) = &pows[k - 1];
        let np = &mul(pk, &t.a, budget)? + &mul(qk, &bc, budget)?;
        let nq = if has_root { &mul(pk, &t.b, budget)? + &mul(qk, &t.a, budget)? } else { MPoly::zero() };
        pows.push((np, nq));
        dpows.push(mul(&dpows[k - 1], &t.d, budget)?);
    }
    let mut big_p = MPoly::zero();
    let mut big_q = MPoly::zero();
    for (k, c) in cs.iter().enumerate() {
        if c.is_zero() {
            continue;
        }
        let cd = mul(c, &dpows[n - k], budget)?;
        big_p = &big_p + &mul(&cd, &pows[k].0, budget)?;
        if has_root {
            big_q = &big_q + &mul(&cd, &pows[k].1, budget)?;
        }
    }
    if n % 2 == 1 {
        big_p = mul(&big_p, &t.d, budget)?;
        big_q = mul(&big_q, &t.d, budget)?;
    }
    sqrt_rel(&big_p, &big_q, &t.c, rel, budget)
}

/// `P + Q sqrt C rel 0` without the root (assuming `C >= 0`).
fn sqrt_rel(p: &MPoly, q: &MPoly, c: &MPoly, rel: Rel, budget: &Budget) -> Result<Formula> {
    if q.is_zero() || c.is_zero() {
        return Ok(Formula::atom_folded(p.clone(), rel));
    }
    budget.spend(STAGE, 1 + (p.len() + q.len() + c.len()) as u64)?;
    let r = &mul(p, p, budget)? - &mul(&mul(q, q, budget)?, c, budget)?;
    let pq = mul(p, q, budget)?;
    let at = |p: &MPoly, rel| Formula::atom_folded(p.clone(), rel);
    // P + Q sqrt C = 0 ⟺ P Q <= 0 ∧ R = 0 (for Q = 0 it says P = 0).
    let eq = |pq: &MPoly| and_dedup(vec![at(pq, Rel::Le), at(&r, Rel::Eq)]);
    // P + Q sqrt C < 0.
    let lt = |p: &MPoly, q: &MPoly| {
        or_dedup(vec![
            and_dedup(vec![at(p, Rel::Lt), at(&r, Rel::Gt)]),
            and_dedup(vec![at(q, Rel::Le), or_dedup(vec![at(p, Rel::Lt), at(&r, Rel::Lt)])]),
        ])
    };
    // P + Q sqrt C <= 0.
    let le = |p: &MPoly, q: &MPoly| {
        or_dedup(vec![
            and_dedup(vec![at(p, Rel::Le), at(&r, Rel::Ge)]),
            and_dedup(vec![at(q, Rel::Le), at(&r, Rel::Le)]),
        ])
    };
    let (np, nq) = (-p, -q);
    Ok(match rel {
        Rel::Eq => eq(&pq),
        Rel::Ne => or_dedup(vec![at(&pq, Rel::Gt), at(&r, Rel::Ne)]),
        Rel::Lt => lt(p, q),
        Rel::Le => le(p, q),
        Rel::Gt => lt(&np, &nq),
        Rel::Ge => le(&np, &nq),
    })
}

/// All coefficients of `p` in `x` vanish (`p` is zero on an interval).
fn all_zero(p: &MPoly, x: Var) -> Formula {
    and_dedup(p.coeffs_in(x).into_iter().map(|c| Formula::atom_folded(c, Rel::Eq)).collect())
}

/// Some coefficient of `p` in `x` is non-zero.
fn some_nonzero(p: &MPoly, x: Var) -> Formula {
    or_dedup(p.coeffs_in(x).into_iter().map(|c| Formula::atom_folded(c, Rel::Ne)).collect())
}

/// `(p rel 0)` at `e + epsilon` (`minus = false`) or `e - epsilon` (`minus = true`).
fn subst_eps(p: &MPoly, rel: Rel, x: Var, e: (&RootTerm, bool), budget: &Budget) -> Result<Formula> {
    let lt = |p: &MPoly| lt_eps(p, x, e.0, e.1, budget);
    Ok(match rel {
        Rel::Eq => all_zero(p, x),
        Rel::Ne => some_nonzero(p, x),
        Rel::Lt => lt(p)?,
        Rel::Le => or_dedup(vec![lt(p)?, all_zero(p, x)]),
        Rel::Gt => lt(&-p)?,
        Rel::Ge => or_dedup(vec![lt(&-p)?, all_zero(p, x)]),
    })
}

/// `(p rel 0)` at `+infinity` (`minus = false`) or `-infinity`.
fn subst_inf(p: &MPoly, rel: Rel, x: Var, minus: bool, budget: &Budget) -> Result<Formula> {
    Ok(match rel {
        Rel::Eq => all_zero(p, x),
        Rel::Ne => some_nonzero(p, x),
        Rel::Lt => lt_inf(p, x, minus, budget)?,
        Rel::Le => or_dedup(vec![lt_inf(p, x, minus, budget)?, all_zero(p, x)]),
        Rel::Gt => lt_inf(&-p, x, minus, budget)?,
        Rel::Ge => or_dedup(vec![lt_inf(&-p, x, minus, budget)?, all_zero(p, x)]),
    })
}

/// `p < 0` at `e + epsilon` (or `e - epsilon`): `p(e) < 0 ∨ (p(e) = 0 ∧ (±p') < 0 at e ± epsilon)`.
fn lt_eps(p: &MPoly, x: Var, e: &RootTerm, minus: bool, budget: &Budget) -> Result<Formula> {
    budget.spend(STAGE, 1 + p.len() as u64)?;
    if p.degree_in(x) == 0 {
        return Ok(Formula::atom_folded(p.clone(), Rel::Lt));
    }
    let here_lt = subst_term(p, Rel::Lt, x, e, budget)?;
    if here_lt == Formula::True {
        return Ok(Formula::True);
    }
    let here_eq = subst_term(p, Rel::Eq, x, e, budget)?;
    let dp = p.derivative(x);
    let next = if minus { -&dp } else { dp };
    let rest = if here_eq == Formula::False { Formula::False } else { lt_eps(&next, x, e, minus, budget)? };
    Ok(or_dedup(vec![here_lt, and_dedup(vec![here_eq, rest])]))
}

/// `p < 0` at `-infinity` (`minus`) or `+infinity`: by the leading non-vanishing coefficient.
fn lt_inf(p: &MPoly, x: Var, minus: bool, budget: &Budget) -> Result<Formula> {
    budget.spend(STAGE, 1 + p.len() as u64)?;
    let mut cs = p.coeffs_in(x);
    // Build from the constant term up: f_0 = a0 < 0, f_k = s_k a_k < 0 ∨ (a_k = 0 ∧ f_{k-1}).
    let mut acc = Formula::False;
    for (k, c) in cs.drain(..).enumerate() {
        let signed = if minus && k % 2 == 1 { -&c } else { c.clone() };
        acc = if k == 0 {
            Formula::atom_folded(signed, Rel::Lt)
        } else {
            or_dedup(vec![Formula::atom_folded(signed, Rel::Lt), and_dedup(vec![Formula::atom_folded(c, Rel::Eq), acc])])
        };
    }
    Ok(acc)
}

// ---------------------------------------------------------------------------------------------
// Undoing degree reduction

/// The test value of `x` when `x^g` takes the test value `t` (with `x >= 0` for even `g`, as
/// [`eliminate_exists_reduced`] conjoins), if it is a quadratic root term: `-infinity` (odd
/// `g`), `infinity`, `0`, and for `g = 2` the square root `sqrt(A D^3)/D^2` of a rational term
/// `A/D`, each with the same infinitesimal shift (`x ↦ x^g` is increasing there). `None`
/// otherwise (e.g. the square root of a term with a square root, or a cube root).
///
/// # Errors
/// [`Error::Budget`].
pub fn root_of_value(t: &TestValue, g: u32, budget: &Budget) -> Result<Option<TestValue>> {
    if g == 1 {
        return Ok(Some(t.clone()));
    }
    let root = |r: &RootTerm| -> Result<Option<RootTerm>> {
        if !r.b.is_zero() {
            return Ok(None);
        }
        if r.a.is_zero() {
            return Ok(Some(RootTerm::rational(MPoly::zero(), MPoly::one())));
        }
        if g != 2 {
            return Ok(None);
        }
        // sqrt(A/D) = sqrt(A D^3)/D^2 (not sqrt(A D)/D, which has the sign of D), and
        // A D^3 >= 0 wherever A/D >= 0.
        let d2 = mul(&r.d, &r.d, budget)?;
        let ad3 = mul(&mul(&r.a, &r.d, budget)?, &d2, budget)?;
        Ok(Some(RootTerm::make(MPoly::zero(), MPoly::one(), ad3, d2)))
    };
    Ok(match t {
        TestValue::MinusInfinity => if g % 2 == 1 { Some(TestValue::MinusInfinity) } else { None },
        TestValue::PlusInfinity => Some(TestValue::PlusInfinity),
        TestValue::Term(r) => root(r)?.map(TestValue::Term),
        TestValue::PlusEpsilon(r) => root(r)?.map(TestValue::PlusEpsilon),
        TestValue::MinusEpsilon(r) => root(r)?.map(TestValue::MinusEpsilon),
    })
}

// ---------------------------------------------------------------------------------------------
// Root terms

/// `num / den` in lowest terms (`18*t^4 / t^8` is `18 / t^4`), for small polynomials: the gcd
/// and the divisions run under a small private budget and the fraction is kept as it is when
/// that runs out. The value is the same either way; only the printed answer gets shorter.
fn cancel_common_factor(num: MPoly, den: MPoly) -> (MPoly, MPoly) {
    const MAX_TERMS: usize = 64;
    if num.len() > MAX_TERMS || den.len() > MAX_TERMS {
        return (num, den);
    }
    let budget = Budget::new(200_000);
    let Ok(g) = num.gcd_budgeted(&den, &budget) else { return (num, den) };
    if g.as_constant().is_some() {
        return (num, den);
    }
    match (crate::poly::div_exact(&num, &g, &budget), crate::poly::div_exact(&den, &g, &budget)) {
        (Ok(Some(n)), Ok(Some(d))) => (n, d),
        _ => (num, den),
    }
}

impl RootTerm {
    /// The rational-function term `num / den`.
    pub fn rational(num: MPoly, den: MPoly) -> RootTerm {
        RootTerm::make(num, MPoly::zero(), MPoly::zero(), den)
    }

    /// `(a + b sqrt c) / d`, normalised: `b = c = 0` when either is zero, a constant square `c`
    /// taken out of the root, and a rational term's constant denominator divided out.
    fn make(a: MPoly, b: MPoly, c: MPoly, d: MPoly) -> RootTerm {
        let (mut a, mut b, mut c, mut d) = (a, b, c, d);
        if let Some(k) = c.as_constant() {
            if let (Some(n), Some(m)) = (k.numer().exact_sqrt(), k.denom().exact_sqrt()) {
                a = &a + &b.scale(&Rat::new(n, m));
                b = MPoly::zero();
            }
        }
        if b.is_zero() || c.is_zero() {
            b = MPoly::zero();
            c = MPoly::zero();
            if d.as_constant().is_none() && !a.is_zero() {
                (a, d) = cancel_common_factor(a, d);
            }
            if let Some(k) = d.as_constant().and_then(|k| k.recip()) {
                a = a.scale(&k);
                d = MPoly::one();
            }
        }
        RootTerm { a, b, c, d }
    }

    /// The exact value at a point.
    ///
    /// Returns `None` if a variable of the term is unassigned, or `d = 0` or `c < 0` there.
    ///
    /// # Errors
    /// [`Error::Budget`] (root isolation of the value's quadratic).
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rat>, budget: &Budget) -> Result<Option<Real>> {
        let (Some(a), Some(b), Some(c), Some(d)) = (self.a.eval(value), self.b.eval(value), self.c.eval(value), self.d.eval(value))
        else {
            return Ok(None);
        };
        if d.is_zero() || c.is_negative() {
            return Ok(None);
        }
        if b.is_zero() || c.is_zero() {
            return Ok(Some(Real::from_rat(&a / &d)));
        }
        if let (Some(n), Some(m)) = (c.numer().exact_sqrt(), c.denom().exact_sqrt()) {
            return Ok(Some(Real::from_rat(&(&a + &(&b * &Rat::new(n, m))) / &d)));
        }
        // The value is the root of (d X - a)^2 - b^2 c = d^2 X^2 - 2ad X + a^2 - b^2 c whose
        // offset from a/d has the sign of b/d: the larger root iff b d > 0.
        let q = UPoly::new(vec![&(&a * &a) - &(&(&b * &b) * &c), -(&(&a * &d) * &Rat::from_i64(2)), &d * &d]);
        let roots = Real::roots_of(&q, budget)?;
        debug_assert_eq!(roots.len(), 2, "invariant: an irrational radicand gives two roots");
        let pick = if (&b * &d).is_positive() { roots.len() - 1 } else { 0 };
        Ok(roots.into_iter().nth(pick).map(|(r, _)| r))
    }
}

/// A polynomial as a factor of a product or quotient: bare if it is one term without a
/// fraction, parenthesised otherwise.
fn factor_str(p: &MPoly) -> String {
    let s = p.to_string();
    if p.len() <= 1 && !s.contains('/') {
        s
    } else {
        format!("({s})")
    }
}

/// A polynomial as a denominator: bare only for a variable or a positive integer.
fn denominator_str(p: &MPoly) -> String {
    let s = p.to_string();
    if s.chars().all(|ch| ch.is_alphanumeric() || ch == '_') {
        s
    } else {
        format!("({s})")
    }
}

impl fmt::Display for RootTerm {
    /// `-c/b`, `3/2`, `(-b + sqrt(b^2 - 4*a*c))/(2*a)`: polynomials in the qeplan grammar.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d_one = self.d.as_constant().is_some_and(|k| k.is_one());
        let num = if self.b.is_zero() {
            if d_one { self.a.to_string() } else { factor_str(&self.a) }
        } else {
            let root = format!("sqrt({})", self.c);
            let (neg, mag) = match self.b.as_constant() {
                Some(k) if k.is_negative() => (true, -&self.b),
                _ if self.b.len() == 1 && self.b.terms().all(|(_, k)| k.is_negative()) => (true, -&self.b),
                _ => (false, self.b.clone()),
            };
            let coef = if mag.as_constant().is_some_and(|k| k.is_one()) { root } else { format!("{}*{root}", factor_str(&mag)) };
            if self.a.is_zero() {
                if neg { format!("-{coef}") } else { coef }
            } else {
                let s = format!("{} {} {coef}", self.a, if neg { "-" } else { "+" });
                if d_one { s } else { format!("({s})") }
            }
        };
        if d_one {
            f.write_str(&num)
        } else {
            write!(f, "{num}/{}", denominator_str(&self.d))
        }
    }
}

impl fmt::Display for TestValue {
    /// `<term>`, `<term> + epsilon`, `<term> - epsilon`, `-infinity`, `infinity`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TestValue::Term(t) => write!(f, "{t}"),
            TestValue::PlusEpsilon(t) => write!(f, "{t} + epsilon"),
            TestValue::MinusEpsilon(t) => write!(f, "{t} - epsilon"),
            TestValue::MinusInfinity => f.write_str("-infinity"),
            TestValue::PlusInfinity => f.write_str("infinity"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arith::Sign;

    fn konst(n: i64, d: i64) -> MPoly {
        MPoly::constant(Rat::frac(n, d))
    }

    /// The sqrt-free forms of `P + Q sqrt C rel 0` against the exact sign of the real number.
    #[test]
    fn sqrt_relations_match_exact_signs() {
        let b = Budget::unlimited();
        let radicands = [(0, 1), (1, 1), (2, 1), (4, 1), (9, 4), (3, 1), (1, 2)];
        for pn in -3..=3 {
            for qn in -3..=3 {
                for &(cn, cd) in &radicands {
                    let c = Rat::frac(cn, cd);
                    let root = Real::sqrt_of_rat(&c).unwrap();
                    // The sign of P + Q X at X = sqrt(C).
                    let sign = root.sign_of(&UPoly::new(vec![Rat::from_i64(pn), Rat::from_i64(qn)]));
                    for rel in Rel::ALL {
                        let f = sqrt_rel(&konst(pn, 1), &konst(qn, 1), &konst(cn, cd), rel, &b).unwrap();
                        let want = if rel.holds(sign) { Formula::True } else { Formula::False };
                        assert_eq!(f, want, "{pn} + {qn}*sqrt({c}) {rel} 0");
                    }
                }
            }
        }
    }

    /// `p rel 0` at `e ± epsilon` against the lowest non-zero coefficient of `p(e ± t)`, and at
    /// `∓infinity` against the leading coefficient.
    #[test]
    fn infinitesimals_match_taylor_expansions() {
        let b = Budget::unlimited();
        let x = Var::new("x");
        let es = [Rat::frac(-1, 1), Rat::zero(), Rat::frac(1, 2), Rat::from_i64(2)];
        // Products of three factors: roots of every multiplicity up to 3 at the test points.
        let factors = [vec![1, -2], vec![0, 1], vec![-1, 2], vec![1, 1], vec![-2, 1], vec![1, 0, 1], vec![-3]];
        let mut polys = Vec::new();
        for (i, f) in factors.iter().enumerate() {
            for g in &factors[i..] {
                for h in &factors[i..] {
                    polys.push(&(&UPoly::from_i64s(f) * &UPoly::from_i64s(g)) * &UPoly::from_i64s(h));
                }
            }
        }
        for u in &polys {
            let p = MPoly::from_upoly(u, x);
            for e in &es {
                for minus in [false, true] {
                    // p(e ± t) = sum c_k t^k: near t = 0+ the sign is that of the lowest c_k != 0.
                    let shifted = u.shift(e);
                    let shifted = if minus { shifted.scale_var(&Rat::from_i64(-1)) } else { shifted };
                    let sign = shifted.coeffs().iter().find(|c| !c.is_zero()).map_or(Sign::Zero, |c| c.sign());
                    let t = RootTerm::rational(MPoly::constant(e.clone()), MPoly::one());
                    let tv = if minus { TestValue::MinusEpsilon(t) } else { TestValue::PlusEpsilon(t) };
                    for rel in Rel::ALL {
                        let f = subst_atom(&p, rel, x, &tv, &b).unwrap();
                        let want = if rel.holds(sign) { Formula::True } else { Formula::False };
                        assert_eq!(f, want, "({u}) {rel} 0 at {tv}");
                    }
                }
            }
            let n = u.degree().unwrap_or(0);
            let lead = u.lc().sign();
            let minus_sign = if n % 2 == 1 { -lead } else { lead };
            for rel in Rel::ALL {
                let want = |s: Sign| if rel.holds(s) { Formula::True } else { Formula::False };
                assert_eq!(subst_atom(&p, rel, x, &TestValue::MinusInfinity, &b).unwrap(), want(minus_sign), "{u} at -inf");
                assert_eq!(subst_atom(&p, rel, x, &TestValue::PlusInfinity, &b).unwrap(), want(lead), "{u} at +inf");
            }
        }
    }

    #[test]
    fn root_terms_are_normalised() {
        // sqrt(9/4) is taken out; a constant denominator of a rational term is divided out.
        let t = RootTerm::make(konst(1, 1), konst(2, 1), konst(9, 4), konst(2, 1));
        assert_eq!(t, RootTerm { a: konst(2, 1), b: MPoly::zero(), c: MPoly::zero(), d: MPoly::one() });
        let t = RootTerm::make(konst(1, 1), konst(1, 1), konst(2, 1), konst(2, 1));
        assert_eq!((t.c.clone(), t.d.clone()), (konst(2, 1), konst(2, 1)), "an irrational root is kept");
        assert_eq!(t.to_string(), "(1 + sqrt(2))/2");
        let y = MPoly::var(Var::new("y"));
        let t = RootTerm::make(MPoly::zero(), -&y, y.clone(), konst(1, 1));
        assert_eq!(t.to_string(), "-y*sqrt(y)");
    }

    #[test]
    fn negation_normal_form_keeps_the_meaning() {
        let b = Budget::unlimited();
        let phi = crate::logic::parse_formula("not ((x < 1 ==> y = 0) <==> not (x + y >= 2 or x*y <> 1))", &b).unwrap();
        let n = nnf(&phi, true).unwrap();
        let neg = nnf(&phi, false).unwrap();
        for v in [&n, &neg] {
            assert!(v.atoms().len() >= 4);
            assert!(!format!("{v}").contains("not") && !format!("{v}").contains("==>"), "{v}");
        }
        for xi in -3..=3 {
            for yi in -3..=3 {
                let val = |v: Var| Some(Rat::from_i64(if v.name() == "x" { xi } else { yi }));
                assert_eq!(n.eval(&val), phi.eval(&val));
                assert_eq!(neg.eval(&val), phi.eval(&val).map(|t| !t));
            }
        }
    }
}
