//! The variable order. Levels are the free variables, then each quantifier block, outermost
//! first; within a group any order is sound. The choice matters enormously (QEPCAD B takes
//! 0.06 s on the paper's formula (9) in one order and more than 300 s in another), so the
//! candidates are projected and the one with the smallest sum of total degrees ("sotd",
//! Dolzmann, Seidl and Sturm 2004) wins, ties broken by the number of factors: every
//! combination of orders within the groups when there are at most [`MAX_CANDIDATES`], else a
//! greedy choice place by place from the top ([`choose_with`]). The candidates race: one whose
//! projection costs more than [`RACE`] times the cheapest scored so far is cut off unscored,
//! and the greedy choice tries them in the order of Brown's heuristic, the likely cheapest
//! first, so a hopeless order costs a few times the good one's work instead of its own.

use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::arith::Rel;
use crate::poly::{MPoly, Var};
use crate::qe::Quantifier;

use super::projection;
use super::Prepared;

/// The most candidate orders projected whole; beyond, the greedy choice.
pub const MAX_CANDIDATES: usize = 6;

/// A candidate order's projection may cost this many times the cheapest one scored so far
/// at the same place before it is cut off ([`choose_with`]).
pub const RACE: u64 = 2;

/// Steps every candidate may spend whatever the cheapest one cost (small projections are
/// never cut off).
pub const RACE_FLOOR: u64 = 20_000;

/// The groups of variables whose order is free: free variables, then each block.
fn groups(prep: &Prepared) -> Vec<Vec<Var>> {
    let mut g = Vec::new();
    if !prep.free.is_empty() {
        g.push(prep.free.clone());
    }
    for (_, vs) in &prep.blocks {
        g.push(vs.clone());
    }
    g
}

/// Check a user's order: a permutation of the variables, each group in its place.
///
/// # Errors
/// [`Error::Invalid`] in field `order`, naming the offending position.
pub fn check(prep: &Prepared, order: &[Var]) -> Result<Vec<Var>> {
    let gs = groups(prep);
    let all: Vec<Var> = gs.iter().flatten().copied().collect();
    // Variables written but absent after simplification are skipped.
    let order: Vec<Var> = order.iter().copied().filter(|v| all.contains(v)).collect();
    for v in &all {
        if !order.contains(v) {
            return Err(Error::invalid("order", format!("the order does not list `{v}`"))
                .with_hint(format!("list every variable of the formula once: {}", names(&all))));
        }
    }
    let mut at = 0;
    for (gi, g) in gs.iter().enumerate() {
        for (k, v) in order[at..at + g.len()].iter().enumerate() {
            if !g.contains(v) {
                let what = if gi == 0 && !prep.free.is_empty() { "the free variables" } else { "this quantifier block" };
                return Err(Error::invalid(
                    format!("order[{}]", at + k),
                    format!("`{v}` cannot be at position {}: that place belongs to {what} ({})", at + k + 1, names(g)),
                )
                .with_hint("free variables come first, then each quantifier block, outermost first; reorder only within a group"));
            }
        }
        at += g.len();
    }
    Ok(order)
}

fn names(vs: &[Var]) -> String {
    vs.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ")
}

fn permutations(v: &[Var]) -> Vec<Vec<Var>> {
    if v.len() <= 1 {
        return vec![v.to_vec()];
    }
    let mut out = Vec::new();
    for i in 0..v.len() {
        let mut rest = v.to_vec();
        let x = rest.remove(i);
        for mut p in permutations(&rest) {
            p.insert(0, x);
            out.push(p);
        }
    }
    out
}

/// Every order the groups allow (called for at most [`MAX_CANDIDATES`] of them).
fn candidates(prep: &Prepared) -> Vec<Vec<Var>> {
    let mut out: Vec<Vec<Var>> = vec![Vec::new()];
    for g in &groups(prep) {
        let mut next = Vec::new();
        for prefix in &out {
            for p in permutations(g) {
                let mut o = prefix.clone();
                o.extend(p);
                next.push(o);
            }
        }
        out = next;
    }
    out
}

/// The top level's equational constraint: for an `ex` top level, an atom `e = 0` among the
/// matrix's top-level conjuncts containing the top variable; for `all`, an atom `e <> 0`
/// among its top-level disjuncts. The one of least degree in the top variable.
pub fn equational_constraint(m: &Formula, top: Var, q: Quantifier) -> Option<MPoly> {
    let (parts, rel): (Vec<&Formula>, Rel) = match (m, q) {
        (Formula::And(v), Quantifier::Exists) => (v.iter().collect(), Rel::Eq),
        (Formula::Or(v), Quantifier::Forall) => (v.iter().collect(), Rel::Ne),
        (Formula::Atom(_), Quantifier::Exists) => (vec![m], Rel::Eq),
        (Formula::Atom(_), Quantifier::Forall) => (vec![m], Rel::Ne),
        _ => return None,
    };
    parts
        .into_iter()
        .filter_map(|p| match p {
            Formula::Atom(a) if a.rel == rel && a.poly.contains_var(top) => Some(a.poly.clone()),
            _ => None,
        })
        .min_by_key(|p| (p.degree_in(top), p.len()))
}

/// Choose the order by projecting the candidates.
///
/// # Errors
/// [`Error::Budget`] when not even one candidate's projection fits the budget.
pub fn choose(prep: &Prepared, budget: &Budget) -> Result<Vec<Var>> {
    choose_with(prep, budget, &projection::Memo::default())
}

/// [`choose`], keeping the projections' shared results in `memo` (the run's projection in
/// the chosen order then finds most of them there).
///
/// Small problems (at most [`MAX_CANDIDATES`] orders) score every order by its whole
/// projection. Larger ones are chosen greedily, top level first (Dolzmann, Seidl and Sturm's
/// greedy sotd): within each group, from its last place down, the variable whose projection
/// onto the levels below has the smallest sotd takes the place; `n` variables cost
/// `n (n + 1) / 2` partial projections instead of `n!` whole ones, and the memo shares what
/// the partial projections have in common.
///
/// # Errors
/// As [`choose`].
pub fn choose_with(prep: &Prepared, budget: &Budget, memo: &projection::Memo) -> Result<Vec<Var>> {
    let gs = groups(prep);
    let written: Vec<Var> = gs.iter().flatten().copied().collect();
    if gs.iter().all(|g| g.len() <= 1) {
        return Ok(written);
    }
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let polys = super::matrix_polys(&prep.matrix);
    let free = prep.free.len();
    let count: usize = gs.iter().map(|g| (1..=g.len()).fold(1usize, |a, b| a.saturating_mul(b))).fold(1usize, |a, b| a.saturating_mul(b));
    let evaluations: usize = if count <= MAX_CANDIDATES { count } else { gs.iter().map(|g| g.len() * (g.len() + 1) / 2).sum() };
    // Each projection may use a share of what is left, so a hopeless order cannot eat it all.
    let share = (budget.remaining() / (evaluations as u64 + 2)).max(1);
    let mut last_err = None;
    // The least cost of a projection scored so far, per place (`down_to`): a candidate whose
    // projection costs more than RACE times that is cut off unscored (a swelling projection
    // means large factors, which the sotd would rank worse anyway), so a hopeless order costs
    // a few times the good one's work, not its own.
    let mut cheapest: Vec<Option<u64>> = Vec::new();
    // Score `o` by its projection from the top down to level `down_to`; `None` when it
    // cannot beat `bound` (the best sotd at this place so far) or does not fit.
    let mut score = |o: &[Var], down_to: usize, bound: Option<u64>| -> Result<Option<(u64, usize)>> {
        let n = o.len();
        let eq = if n > free { equational_constraint(&prep.matrix, o[n - 1], quants[quants.len() - 1]) } else { None };
        if cheapest.len() <= down_to {
            cheapest.resize(down_to + 1, None);
        }
        let cap = cheapest[down_to].map_or(u64::MAX, |c| c.saturating_mul(RACE).max(RACE_FLOOR));
        let child = Budget::new(share.min(budget.remaining()).min(cap));
        let r = projection::project_bounded(&polys, o, eq.as_ref(), down_to, bound, &child, memo);
        budget.spend("CAD variable order", child.spent().max(1))?;
        match r {
            Ok(None) => Ok(None),
            Ok(Some(p)) => {
                let c = child.spent().max(1);
                cheapest[down_to] = Some(cheapest[down_to].map_or(c, |b| b.min(c)));
                Ok(Some((p.sotd(), p.levels.iter().map(Vec::len).sum::<usize>())))
            }
            Err(e) => {
                last_err = Some(e);
                Ok(None)
            }
        }
    };
    let chosen = if count <= MAX_CANDIDATES {
        let mut best: Option<((u64, usize), Vec<Var>)> = None;
        let mut seen: Vec<Vec<Var>> = Vec::new();
        for o in candidates(prep) {
            // An order that a symmetry of the input maps to one already scored has the same
            // projection up to renaming, so the same score (the monic quartic's roles differ;
            // Figure 1's p and q are interchangeable: one 2 s projection instead of two).
            budget.charge_words("CAD variable order", seen.len() as u128 * polys.iter().map(|p| p.len() as u128 * 8).sum::<u128>())?;
            // (Same top variable, so the same equational constraint, if any.)
            if seen.iter().any(|s| s.last() == o.last() && is_symmetry(&polys, s, &o)) {
                continue;
            }
            seen.push(o.clone());
            if let Some(sc) = score(&o, 1, best.as_ref().map(|b| b.0 .0))? {
                if best.as_ref().is_none_or(|(s, _)| sc < *s) {
                    best = Some((sc, o));
                }
            }
        }
        best.map(|b| b.1)
    } else {
        // Greedy: fix places from the top; the places below keep the written order.
        let mut fixed: Vec<Var> = Vec::new(); // the top places chosen so far, top last
        let mut ok = true;
        for gi in (0..gs.len()).rev() {
            let mut left = gs[gi].clone();
            while left.len() > 1 {
                let order_with = |v: Var| -> Vec<Var> {
                    let mut o: Vec<Var> = gs[..gi].iter().flatten().copied().collect();
                    o.extend(left.iter().copied().filter(|&u| u != v));
                    o.push(v);
                    o.extend(fixed.iter().rev().copied());
                    o
                };
                // Candidates in the order of Brown's heuristic on what is projected onto the
                // places up to this one (the same polynomials for every candidate, computed
                // once, shared through the memo): the likely cheapest first, so that the race
                // cuts the expensive ones short. Ties go to the written order.
                let mut ranked: Vec<(usize, Var)> = left.iter().copied().enumerate().collect();
                let first = order_with(left[left.len() - 1]);
                let place = first.len() - fixed.len() - 1;
                if place + 1 < first.len() {
                    let n = first.len();
                    let eq = if n > free { equational_constraint(&prep.matrix, first[n - 1], quants[quants.len() - 1]) } else { None };
                    let child = Budget::new(share.min(budget.remaining()));
                    let below = projection::project_with(&polys, &first, eq.as_ref(), place + 1, &child, memo);
                    budget.spend("CAD variable order", child.spent().max(1))?;
                    if let Ok(p) = below {
                        let lower: Vec<&MPoly> = p.levels[..=place].iter().flatten().collect();
                        let keys: Vec<(u32, u32, usize)> = ranked.iter().map(|&(_, v)| brown_key(&lower, v)).collect();
                        let mut idx: Vec<usize> = (0..ranked.len()).collect();
                        idx.sort_by_key(|&i| (keys[i], i));
                        ranked = idx.into_iter().map(|i| ranked[i]).collect();
                    }
                }
                let mut best: Option<((u64, usize), usize, Var)> = None;
                for &(pos, v) in &ranked {
                    let o = order_with(v);
                    if let Some(sc) = score(&o, place.max(1), best.as_ref().map(|b| b.0 .0))? {
                        if best.as_ref().is_none_or(|(s, p, _)| (sc, pos) < (*s, *p)) {
                            best = Some((sc, pos, v));
                        }
                    }
                }
                let Some((_, _, v)) = best else {
                    ok = false;
                    break;
                };
                left.retain(|&u| u != v);
                fixed.push(v);
            }
            if !ok {
                break;
            }
            fixed.extend(left);
        }
        ok.then(|| fixed.into_iter().rev().collect())
    };
    match (chosen, last_err) {
        (Some(o), _) => Ok(o),
        (None, Some(e)) if !matches!(e, Error::Budget(_)) => Err(e),
        // No projection fitted its share: go on with the written order and the whole budget
        // (the run then reports the stage that ran out).
        (None, _) => Ok(written),
    }
}

/// Brown's heuristic for projecting `v` away from `polys` (Brown 2004, as in QEPCAD B and
/// Maple): its greatest degree, then the greatest total degree of a term containing it, then
/// the number of terms containing it; smaller is cheaper.
fn brown_key(polys: &[&MPoly], v: Var) -> (u32, u32, usize) {
    let mut key = (0, 0, 0);
    for p in polys {
        for (m, _) in p.terms() {
            let e = m.degree_in(v);
            if e > 0 {
                key.0 = key.0.max(e);
                key.1 = key.1.max(m.degree());
                key.2 += 1;
            }
        }
    }
    key
}

/// Whether renaming `from[i]` to `to[i]` maps the set of polynomials `polys` onto itself.
fn is_symmetry(polys: &[MPoly], from: &[Var], to: &[Var]) -> bool {
    let map = |v: Var| from.iter().position(|&u| u == v).map_or(v, |i| to[i]);
    polys.iter().all(|p| {
        let r = p.rename(&map);
        polys.contains(&r)
    })
}

/// The most candidate orders [`well_oriented_alternative`] projects.
pub const MAX_ALTERNATIVES: usize = 24;

/// Factors of `p` that might be nullified (vanish identically) over a cell of positive
/// dimension, which makes McCallum's projection inapplicable: a factor at a level with at
/// least three variables below whose coefficients in its main variable are all non-constant
/// (a non-zero constant coefficient never vanishes; with at most two variables below, a
/// primitive factor's coefficients have finitely many common zeros). Only a heuristic for
/// choosing orders: the lifting still checks every cell.
pub fn nullification_risks(p: &projection::Projection) -> usize {
    p.levels
        .iter()
        .enumerate()
        .skip(3)
        .map(|(k, fs)| {
            let v = p.order[k];
            fs.iter().filter(|f| f.coeffs_in(v).iter().all(|c| c.is_zero() || c.as_constant().is_none())).count()
        })
        .sum()
}

/// Instead of `failed`, whose McCallum projection is likely not well-oriented: the order, among
/// all those the quantifier blocks allow (at most [`MAX_ALTERNATIVES`]; `None` beyond), whose
/// projection shows no factor that might be nullified ([`nullification_risks`]), the smallest
/// sotd (then fewest factors) first. `None` when no other order passes. Each projection may
/// use `cap` steps (shared polynomial work is found in `memo`).
///
/// # Errors
/// [`Error::Budget`] only when the budget itself runs out (an order whose projection does not
/// fit its share is passed over).
pub fn well_oriented_alternative(prep: &Prepared, failed: &[Var], cap: u64, budget: &Budget, memo: &projection::Memo) -> Result<Option<Vec<Var>>> {
    let gs = groups(prep);
    let count: usize = gs.iter().map(|g| (1..=g.len()).fold(1usize, |a, b| a.saturating_mul(b))).fold(1usize, |a, b| a.saturating_mul(b));
    if count <= 1 || count > MAX_ALTERNATIVES {
        return Ok(None);
    }
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let polys = super::matrix_polys(&prep.matrix);
    let free = prep.free.len();
    // Projections in some orders explode (a gcd or resultant swells): each candidate may
    // spend `cap`, and one that does not fit is passed over.
    let share = cap.min(budget.remaining() / count as u64).max(1);
    let mut best: Option<((u64, usize), Vec<Var>)> = None;
    for o in candidates(prep) {
        if o == failed {
            continue;
        }
        let n = o.len();
        let eq = if n > free { equational_constraint(&prep.matrix, o[n - 1], quants[quants.len() - 1]) } else { None };
        let child = Budget::new(share.min(budget.remaining()));
        let r = projection::project_with(&polys, &o, eq.as_ref(), 1, &child, memo);
        budget.spend("CAD variable order", child.spent().max(1))?;
        let Ok(p) = r else { continue };
        if nullification_risks(&p) > 0 {
            continue;
        }
        let sc = (p.sotd(), p.levels.iter().map(Vec::len).sum::<usize>());
        if best.as_ref().is_none_or(|(s, _)| sc < *s) {
            best = Some((sc, o));
        }
    }
    Ok(best.map(|b| b.1))
}
