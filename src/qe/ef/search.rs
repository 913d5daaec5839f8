//! The feasible side of the exists-forall decision: Nelder–Mead on the clearance proposes, the
//! rounded rationals are certified exactly (see the parent module's header).

use crate::arith::Rat;
use crate::budget::{Budget, BudgetExceeded};
use crate::error::Result;

use super::super::numeric::{nelder_mead, round_rational, solve_f64, FFormula, FPoly, BIG};
use super::{certify, solve_exact, EfReport, Param, Shape, CAP, DENOMINATORS, ITERS, SAMPLES};

struct Clearance {
    n: usize,
    plain: Vec<FFormula>,
    timed: Vec<(Vec<FPoly>, Vec<FPoly>, FFormula)>,
    lin: Vec<Vec<FPoly>>,
    rhs: Vec<FPoly>,
    cost: u64,
}

impl Clearance {
    fn new(shape: &Shape, p: &Param) -> Option<Clearance> {
        let mut vars = shape.outer.clone();
        vars.push(shape.t);
        let plain = shape
            .plain
            .iter()
            .enumerate()
            .filter(|(i, _)| !p.solved.contains(i))
            .map(|(_, c)| FFormula::of(c, &vars))
            .collect::<Option<Vec<_>>>()?;
        let mut timed = Vec::new();
        for tm in &shape.timed {
            let lo = tm.lo.iter().map(|q| FPoly::of(q, &vars)).collect::<Option<Vec<_>>>()?;
            let hi = tm.hi.iter().map(|q| FPoly::of(q, &vars)).collect::<Option<Vec<_>>>()?;
            timed.push((lo, hi, FFormula::of(&tm.body, &vars)?));
        }
        let lin = p.lin.iter().map(|row| row.iter().map(|q| FPoly::of(q, &vars)).collect::<Option<Vec<_>>>()).collect::<Option<Vec<_>>>()?;
        let rhs = p.rhs.iter().map(|q| FPoly::of(q, &vars)).collect::<Option<Vec<_>>>()?;
        let m = p.dep.len() as u64;
        let cost = plain.iter().map(FFormula::cost).sum::<u64>()
            + timed.iter().map(|(l, h, b)| l.iter().chain(h).map(FPoly::cost).sum::<u64>() + (SAMPLES as u64 + 1) * b.cost()).sum::<u64>()
            + lin.iter().flatten().chain(&rhs).map(FPoly::cost).sum::<u64>()
            + m * m * m
            + 1;
        Some(Clearance { n: shape.outer.len(), plain, timed, lin, rhs, cost })
    }

    /// The full f64 point for free values `z` (`None`: singular or not finite).
    fn point(&self, p: &Param, z: &[f64]) -> Option<Vec<f64>> {
        let mut x = vec![0.0; self.n + 1];
        for (&i, v) in p.free.iter().zip(z) {
            if !v.is_finite() {
                return None;
            }
            x[i] = *v;
        }
        if !p.dep.is_empty() {
            let a: Vec<Vec<f64>> = self.lin.iter().map(|row| row.iter().map(|q| q.eval(&x)).collect()).collect();
            let b: Vec<f64> = self.rhs.iter().map(|q| -q.eval(&x)).collect();
            let d = solve_f64(a, b)?;
            for (&i, v) in p.dep.iter().zip(d) {
                x[i] = v;
            }
        }
        Some(x)
    }

    /// The minimum margin (positive: every sampled constraint holds with room).
    fn value(&self, p: &Param, z: &[f64]) -> f64 {
        let Some(mut x) = self.point(p, z) else { return -BIG };
        let mut worst = BIG;
        for g in &self.plain {
            worst = worst.min(g.margin(&x));
        }
        for (lo, hi, body) in &self.timed {
            let l = lo.iter().map(|q| q.eval(&x)).fold(f64::NEG_INFINITY, f64::max);
            let h = hi.iter().map(|q| q.eval(&x)).fold(f64::INFINITY, f64::min);
            if !l.is_finite() || !h.is_finite() || l > h {
                continue;
            }
            for k in 0..=SAMPLES {
                x[self.n] = l + (h - l) * k as f64 / SAMPLES as f64;
                worst = worst.min(body.margin(&x));
            }
        }
        // Capped: beyond CAP the room is plenty, and the cap keeps the optimum near simple
        // values (unbounded margins would send the search to huge coordinates).
        if worst.is_finite() {
            worst.min(CAP)
        } else {
            -BIG
        }
    }
}

/// Starting points: the all-ones point, pushed along differences of two coordinates (they break
/// the symmetry of a straight path through an obstacle) and along each coordinate, at two sizes.
fn starts(k: usize) -> Vec<(Vec<f64>, f64)> {
    let base = vec![1.0; k];
    let mut out = vec![(base.clone(), 1.0)];
    for s in [4.0, 40.0] {
        for i in 0..k {
            for j in 0..k {
                if i != j {
                    let mut v = base.clone();
                    v[i] += s;
                    v[j] -= s;
                    out.push((v, s / 4.0));
                }
            }
        }
        for i in 0..k {
            for sign in [1.0, -1.0] {
                let mut v = base.clone();
                v[i] += sign * s;
                out.push((v, s / 4.0));
            }
        }
    }
    out
}

/// The feasible side: the free values of a certified witness (as the full point).
pub(super) fn search(shape: &Shape, p: &Param, report: &mut EfReport, budget: &Budget) -> Result<Option<Vec<Rat>>> {
    let Some(cl) = Clearance::new(shape, p) else { return Ok(None) };
    let k = p.free.len();
    for (x0, step) in starts(k) {
        let mut f = |z: &[f64]| -> std::result::Result<f64, BudgetExceeded> {
            budget.charge_words("exists-forall search", u128::from(cl.cost))?;
            Ok(-cl.value(p, z))
        };
        let (z, v) = nelder_mead(&mut f, &x0, step, ITERS)?;
        // A clearance that is not clearly negative is worth an exact try: tight sentences
        // (a bound reached exactly) have optimum 0, and rounding may land on it.
        if -v < -1e-6 {
            continue;
        }
        if let Some(w) = round_and_certify(shape, p, &z, report, budget)? {
            return Ok(Some(w));
        }
    }
    Ok(None)
}

fn round_and_certify(shape: &Shape, p: &Param, z: &[f64], report: &mut EfReport, budget: &Budget) -> Result<Option<Vec<Rat>>> {
    let mut last: Option<Vec<Rat>> = None;
    for den in DENOMINATORS {
        let Some(q) = z.iter().map(|v| round_rational(*v, den)).collect::<Option<Vec<Rat>>>() else { return Ok(None) };
        if last.as_ref() == Some(&q) {
            continue;
        }
        last = Some(q.clone());
        let Some(full) = solve_exact(shape, p, &q, budget)? else { continue };
        report.candidates += 1;
        if certify(shape, &full, budget)? {
            return Ok(Some(full));
        }
    }
    Ok(None)
}
