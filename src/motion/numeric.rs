//! The floating-point side of the curved search ([`super::curved`]): f64 copies of polynomials
//! and region formulas (an approximate signed distance), Nelder–Mead, and rounding to simple
//! rationals. Nothing here decides anything: its numbers only propose candidates that exact
//! arithmetic then certifies.

use crate::arith::{Rat, Rel};
use crate::error::Result;
use crate::logic::Formula;
use crate::poly::{MPoly, UPoly, Var};

pub(crate) fn to_f64s(u: &UPoly) -> Vec<f64> {
    u.coeffs().iter().map(|c| c.to_f64_approx()).collect()
}

pub(crate) fn eval_f(c: &[f64], t: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, x| acc * t + x)
}

pub(crate) fn deriv_f(c: &[f64]) -> Vec<f64> {
    c.iter().enumerate().skip(1).map(|(i, x)| x * i as f64).collect()
}

/// A polynomial in the position variables with f64 coefficients: terms (coefficient,
/// (variable index, exponent)...).
#[derive(Debug, Clone)]
pub(crate) struct FPoly(Vec<(f64, Vec<(usize, u32)>)>);

impl FPoly {
    pub(crate) fn of(p: &MPoly, vars: &[Var]) -> Option<FPoly> {
        let mut terms = Vec::new();
        for (m, c) in p.terms() {
            let mut pairs = Vec::new();
            for (v, e) in m.pairs() {
                pairs.push((vars.iter().position(|w| w == v)?, *e));
            }
            terms.push((c.to_f64_approx(), pairs));
        }
        Some(FPoly(terms))
    }

    pub(crate) fn eval(&self, x: &[f64]) -> f64 {
        self.0.iter().map(|(c, ps)| ps.iter().fold(*c, |acc, (i, e)| acc * x[*i].powi(*e as i32))).sum()
    }
}

/// A region formula for f64 margins (positive inside).
#[derive(Debug, Clone)]
pub(crate) enum FFormula {
    Const(bool),
    Atom { p: FPoly, grad: Vec<FPoly>, rel: Rel },
    And(Vec<FFormula>),
    Or(Vec<FFormula>),
    Not(Box<FFormula>),
}

impl FFormula {
    /// Terms evaluated per sample (the polynomial and its gradient at each atom).
    pub(crate) fn terms(&self) -> u64 {
        match self {
            FFormula::Const(_) => 1,
            FFormula::Atom { p, grad, .. } => (p.0.len() + grad.iter().map(|g| g.0.len()).sum::<usize>()) as u64 + 1,
            FFormula::And(gs) | FFormula::Or(gs) => gs.iter().map(FFormula::terms).sum::<u64>() + 1,
            FFormula::Not(g) => g.terms() + 1,
        }
    }

    pub(crate) fn of(f: &Formula, vars: &[Var]) -> Option<FFormula> {
        Some(match f {
            Formula::True => FFormula::Const(true),
            Formula::False => FFormula::Const(false),
            Formula::Atom(a) => FFormula::Atom {
                p: FPoly::of(&a.poly, vars)?,
                grad: vars.iter().map(|v| FPoly::of(&a.poly.derivative(*v), vars)).collect::<Option<_>>()?,
                rel: a.rel,
            },
            Formula::Not(g) => FFormula::Not(Box::new(FFormula::of(g, vars)?)),
            Formula::And(gs) => FFormula::And(gs.iter().map(|g| FFormula::of(g, vars)).collect::<Option<_>>()?),
            Formula::Or(gs) => FFormula::Or(gs.iter().map(|g| FFormula::of(g, vars)).collect::<Option<_>>()?),
            Formula::Implies(a, b) => FFormula::Or(vec![FFormula::Not(Box::new(FFormula::of(a, vars)?)), FFormula::of(b, vars)?]),
            Formula::Equiv(a, b) => {
                let (fa, fb) = (FFormula::of(a, vars)?, FFormula::of(b, vars)?);
                FFormula::Or(vec![
                    FFormula::And(vec![fa.clone(), fb.clone()]),
                    FFormula::And(vec![FFormula::Not(Box::new(fa)), FFormula::Not(Box::new(fb))]),
                ])
            }
            Formula::Exists(..) | Formula::Forall(..) => return None,
        })
    }

    /// An approximate signed distance: positive where the formula holds.
    pub(crate) fn margin(&self, x: &[f64]) -> f64 {
        const BIG: f64 = 1e6;
        match self {
            FFormula::Const(b) => if *b { BIG } else { -BIG },
            FFormula::Atom { p, grad, rel } => {
                let v = p.eval(x);
                let g = grad.iter().map(|q| q.eval(x).powi(2)).sum::<f64>().sqrt();
                let d = if g > 1e-9 { v / g } else { v * 1e9 };
                let d = if d.is_finite() { d.clamp(-BIG, BIG) } else { -BIG };
                match rel {
                    Rel::Lt | Rel::Le => -d,
                    Rel::Gt | Rel::Ge => d,
                    Rel::Eq => -d.abs(),
                    Rel::Ne => d.abs(),
                }
            }
            FFormula::And(gs) => gs.iter().map(|g| g.margin(x)).fold(BIG, f64::min),
            FFormula::Or(gs) => gs.iter().map(|g| g.margin(x)).fold(-BIG, f64::max),
            FFormula::Not(g) => -g.margin(x),
        }
    }
}


/// Nelder–Mead minimisation of `f` from `x0` with initial step `step`; charges the budget.
pub(crate) fn nelder_mead(f: &mut dyn FnMut(&[f64]) -> Result<f64>, x0: &[f64], step: f64, iters: usize) -> Result<(Vec<f64>, f64)> {
    let n = x0.len();
    let mut simplex: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut v = x0.to_vec();
        v[i] += step;
        simplex.push(v);
    }
    let mut vals: Vec<f64> = Vec::with_capacity(n + 1);
    for v in &simplex {
        vals.push(f(v)?);
    }
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| vals[a].partial_cmp(&vals[b]).unwrap_or(std::cmp::Ordering::Equal));
        simplex = idx.iter().map(|&i| simplex[i].clone()).collect();
        vals = idx.iter().map(|&i| vals[i]).collect();
        if (vals[n] - vals[0]).abs() < 1e-12 && simplex_size(&simplex) < 1e-9 {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|v| v[j]).sum::<f64>() / n as f64).collect();
        let along = |k: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + k * (simplex[n][j] - centroid[j])).collect() };
        let xr = along(-1.0);
        let fr = f(&xr)?;
        if fr < vals[0] {
            let xe = along(-2.0);
            let fe = f(&xe)?;
            if fe < fr {
                simplex[n] = xe;
                vals[n] = fe;
            } else {
                simplex[n] = xr;
                vals[n] = fr;
            }
        } else if fr < vals[n - 1] {
            simplex[n] = xr;
            vals[n] = fr;
        } else {
            let xc = if fr < vals[n] { along(-0.5) } else { along(0.5) };
            let fc = f(&xc)?;
            if fc < vals[n].min(fr) {
                simplex[n] = xc;
                vals[n] = fc;
            } else {
                // Shrink towards the best vertex.
                for i in 1..=n {
                    let v: Vec<f64> = (0..n).map(|j| simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j])).collect();
                    vals[i] = f(&v)?;
                    simplex[i] = v;
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| vals[a].partial_cmp(&vals[b]).unwrap_or(std::cmp::Ordering::Equal)).unwrap_or(0);
    Ok((simplex[best].clone(), vals[best]))
}

pub(crate) fn simplex_size(s: &[Vec<f64>]) -> f64 {
    s[1..].iter().map(|v| v.iter().zip(&s[0]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)).fold(0.0, f64::max)
}

/// The best rational approximation of `x` with denominator at most `max_den` (continued
/// fraction convergents); `None` for non-finite or huge values.
pub fn round_rational(x: f64, max_den: i64) -> Option<Rat> {
    if !x.is_finite() || x.abs() > 1e12 {
        return None;
    }
    let (mut h0, mut h1, mut k0, mut k1) = (0i64, 1i64, 1i64, 0i64);
    let mut r = x;
    let mut best = Rat::from_i64(x.round() as i64);
    for _ in 0..40 {
        let a = r.floor();
        if a.abs() > 1e12 {
            break;
        }
        let a = a as i64;
        let h2 = a.checked_mul(h1).and_then(|v| v.checked_add(h0))?;
        let k2 = a.checked_mul(k1).and_then(|v| v.checked_add(k0))?;
        if k2 > max_den {
            break;
        }
        best = Rat::frac(h2, k2);
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        let frac = r - a as f64;
        if frac.abs() < 1e-12 {
            break;
        }
        r = 1.0 / frac;
    }
    Some(best)
}
