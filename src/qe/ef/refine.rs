//! The infeasible side of the exists-forall decision: counterexample-guided refinement over a
//! finite set of instances, each relaxation decided by the QE engine (see the parent module's
//! header, which says why every instance is sound).

use std::collections::HashMap;

use crate::algebraic::Real;
use crate::arith::{Bound, Interval, Rat};
use crate::budget::{Budget, BudgetExceeded};
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};

use super::super::{decide_interval, QeOptions, Quantifier};
use super::{certify, solve_exact, AlgebraicFraction, EfReport, Param, Shape, TimeInstance, ROUNDS};

pub(super) enum Refined {
    False,
    True(Vec<Rat>),
    Undecided(String),
}

fn instance(shape: &Shape, j: usize, sigma: &Rat) -> TimeInstance {
    let tm = &shape.timed[j];
    let (lo, hi) = (&tm.lo[0], &tm.hi[0]);
    let time = lo + &(hi - lo).scale(sigma);
    TimeInstance { conjunct: j, fraction: sigma.clone(), algebraic: None, time }
}

/// The instance at the algebraic fraction `(r - lo) / width` (`r` irrational, `width > 0`):
/// `r` is the root of `P` in `(rl, rh)`, so the fraction is the root of `P(lo + width*w)` in
/// `((rl - lo)/width, (rh - lo)/width)` (an increasing affine map keeps the isolation).
fn algebraic_instance(shape: &Shape, j: usize, r: &Real, lo: &Rat, width: &Rat, var: Var) -> Option<TimeInstance> {
    let p = r.defining_poly()?;
    let pq = UPoly::new(p.coeffs().iter().map(|c| Rat::from_int(c.clone())).collect());
    let q = pq.compose(&UPoly::new(vec![lo.clone(), width.clone()]));
    let (rl, rh) = r.enclosure();
    let (l, h) = ((rl - lo.clone()) / width.clone(), (rh - lo.clone()) / width.clone());
    let tm = &shape.timed[j];
    let (tlo, thi) = (&tm.lo[0], &tm.hi[0]);
    let time = tlo + &(&(thi - tlo) * &MPoly::var(var));
    let fraction = Rat::simplest_between(&l, &h);
    Some(TimeInstance { conjunct: j, fraction, algebraic: Some(AlgebraicFraction { var, poly: q, lo: l, hi: h }), time })
}

pub(super) fn refine(shape: &Shape, p: &Param, report: &mut EfReport, budget: &Budget) -> Result<Refined> {
    let mut times: Vec<TimeInstance> = (0..shape.timed.len()).map(|j| instance(shape, j, &Rat::frac(1, 2))).collect();
    let mut next_aux = 1;
    for round in 0..ROUNDS {
        report.rounds = round + 1;
        // The relaxation: A and every timed conjunct at its instances (universal instantiation).
        let mut parts = shape.plain.clone();
        let mut vars = shape.outer.clone();
        for inst in &times {
            if let Some(a) = &inst.algebraic {
                vars.push(a.var);
                parts.extend(inst.side());
            }
            let tm = &shape.timed[inst.conjunct];
            let stage = "exists-forall refinement";
            let g = tm.formula.map_atoms(&mut |a: &Atom| Formula::atom(a.poly.subst(shape.t, &inst.time), a.rel));
            budget.charge_words(stage, g.atoms().iter().map(|a| a.poly.len() as u128 * 8).sum::<u128>() + 1)?;
            parts.push(g);
        }
        let sentence = Formula::exists(vars, Formula::And(parts));
        let sub = Budget::new(budget.remaining());
        let out = super::super::eliminate(&sentence, &QeOptions::default(), &sub);
        budget.spend("exists-forall refinement", sub.spent().max(1))?;
        let out = match out {
            Ok(o) => o,
            Err(Error::Unsupported { .. }) => return Ok(Refined::Undecided(format!("the relaxation over {} instance(s) was not decided", times.len()))),
            // The inner call's budget was what remained of this one: report this one's limit,
            // and say where the refinement was.
            Err(Error::Budget(b)) => {
                let inner = b.reached.clone().map(|r| format!(": {r}")).unwrap_or_default();
                let reached = format!("exists-forall refinement, round {} over {} instance(s), deciding the relaxation{inner}", round + 1, times.len());
                return Err(Error::Budget(BudgetExceeded { limit: budget.limit(), reached: Some(reached), ..b }));
            }
            Err(e) => return Err(e),
        };
        if out.result == Formula::False {
            report.times = times;
            report.relaxation = Some(sentence);
            report.relaxation_method = Some(out.method);
            return Ok(Refined::False);
        }
        // A candidate from the relaxation's witness point.
        let Some(point) = out.point else { return Ok(Refined::Undecided("the relaxation is true but gave no witness point".to_string())) };
        let value = |v: Var| point.iter().find(|(w, _)| *w == v).map(|(_, r)| simple_rational(r)).unwrap_or_else(Rat::zero);
        let raw: Vec<Rat> = shape.outer.iter().map(|&v| value(v)).collect();
        let free_vals: Vec<Rat> = p.free.iter().map(|&i| raw[i].clone()).collect();
        let full = solve_exact(shape, p, &free_vals, budget)?.unwrap_or(raw);
        report.candidates += 1;
        if certify(shape, &full, budget)? {
            return Ok(Refined::True(full));
        }
        let new = violations(shape, &full, &mut next_aux, budget)?;
        let before = times.len();
        for inst in new {
            if !times.iter().any(|i| i.same(&inst)) {
                times.push(inst);
            }
        }
        if times.len() == before {
            report.times = times;
            return Ok(Refined::Undecided("the candidate gave no new rational violating time".to_string()));
        }
    }
    let n = times.len();
    report.times = times;
    Ok(Refined::Undecided(format!("no verdict after {ROUNDS} rounds ({n} instances)")))
}

/// A variable for the `k`-th algebraic fraction that the sentence does not use (`sigma1`, ...).
fn fresh(shape: &Shape, k: usize) -> Var {
    let used: Vec<&str> = shape.written.iter().map(|v| v.name()).chain(std::iter::once(shape.t.name())).collect();
    let mut name = format!("sigma{k}");
    while used.contains(&name.as_str()) {
        name.push('_');
    }
    Var::new(&name)
}

/// A rational inside the isolating interval of `r` (`r` itself when rational).
fn simple_rational(r: &Real) -> Rat {
    match r.as_rat() {
        Some(q) => q.clone(),
        None => {
            let (lo, hi) = r.enclosure();
            Rat::simplest_between(&lo, &hi)
        }
    }
}

/// Per timed conjunct that fails at the candidate: its earliest violating time (the first
/// failing cell's sample, when rational) as a fraction of the candidate's guard range.
fn violations(shape: &Shape, full: &[Rat], next_aux: &mut usize, budget: &Budget) -> Result<Vec<TimeInstance>> {
    let map: HashMap<Var, Rat> = shape.outer.iter().copied().zip(full.iter().cloned()).collect();
    let val = |q: &MPoly| q.eval(&|v| map.get(&v).cloned());
    let mut out = Vec::new();
    for (j, tm) in shape.timed.iter().enumerate() {
        let g = tm.formula.subst_free_budgeted(&map, budget)?.fold_constants();
        if matches!(g, Formula::True | Formula::False) {
            continue;
        }
        let d = decide_interval(Quantifier::Forall, shape.t, &g, &Interval::whole(), budget)?;
        if d.holds {
            continue;
        }
        let Some(first) = d.point else { continue };
        let mut r = first.clone();
        // A strict inequality first fails at an (often irrational) root: the earliest rational
        // violating time is then in the cells after it (up to a few roots on).
        for _ in 0..4 {
            if r.as_rat().is_some() {
                break;
            }
            let after = Interval::new(Bound::Open(r.clone()), Bound::Unbounded);
            match decide_interval(Quantifier::Forall, shape.t, &g, &after, budget)?.point {
                Some(next) => r = next,
                None => break,
            }
        }
        let (Some(lo), Some(hi)) = (val(&tm.lo[0]), val(&tm.hi[0])) else { continue };
        let width = hi - lo.clone();
        if !width.is_positive() {
            continue;
        }
        match r.as_rat() {
            Some(q) => out.push(instance(shape, j, &((q.clone() - lo) / width))),
            // Only irrational failing points (a tangency): the first one, exactly.
            None => {
                let var = fresh(shape, *next_aux);
                *next_aux += 1;
                if let Some(inst) = algebraic_instance(shape, j, &first, &lo, &width, var) {
                    out.push(inst);
                }
            }
        }
    }
    Ok(out)
}
