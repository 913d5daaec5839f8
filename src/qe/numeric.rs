//! Floating-point helpers that only *propose* (issue 12): Nelder–Mead minimisation, rounding to
//! simple rationals by continued fractions, and f64 evaluation of polynomials and formulas with
//! an approximate signed margin. Nothing here decides anything: every proposal is certified
//! with exact arithmetic by the caller ([`super::ef`]).

use crate::arith::{Rat, Rel};
use crate::logic::Formula;
use crate::poly::{MPoly, Var};

/// Nelder–Mead minimisation of `f` from `x0` with initial step `step`, at most `iters`
/// iterations. `f` may fail (a budget error): the error is passed on.
///
/// # Errors
/// Whatever `f` returns.
pub fn nelder_mead<E>(f: &mut dyn FnMut(&[f64]) -> Result<f64, E>, x0: &[f64], step: f64, iters: usize) -> Result<(Vec<f64>, f64), E> {
    let n = x0.len();
    if n == 0 {
        let v = f(x0)?;
        return Ok((Vec::new(), v));
    }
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
    let order = |a: &f64, b: &f64| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal);
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| order(&vals[a], &vals[b]));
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
    let best = (0..=n).min_by(|&a, &b| order(&vals[a], &vals[b])).unwrap_or(0);
    Ok((simplex[best].clone(), vals[best]))
}

fn simplex_size(s: &[Vec<f64>]) -> f64 {
    s[1..].iter().map(|v| v.iter().zip(&s[0]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)).fold(0.0, f64::max)
}

/// The best rational approximation of `x` with denominator at most `max_den` (the last
/// continued-fraction convergent within the bound); `None` for non-finite or huge values.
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

/// A polynomial with f64 coefficients over indexed variables: terms (coefficient,
/// (variable index, exponent)...).
#[derive(Debug, Clone)]
pub struct FPoly(Vec<(f64, Vec<(usize, u32)>)>);

impl FPoly {
    /// `p` over the variables `vars` (`None` when `p` has another variable).
    pub fn of(p: &MPoly, vars: &[Var]) -> Option<FPoly> {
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

    /// The value at `x` (indexed as `vars`).
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.0.iter().map(|(c, ps)| ps.iter().fold(*c, |acc, (i, e)| acc * x[*i].powi(*e as i32))).sum()
    }

    /// Word operations of one evaluation (about one per variable power per term).
    pub fn cost(&self) -> u64 {
        self.0.iter().map(|(_, ps)| ps.len() as u64 + 1).sum()
    }
}

/// A quantifier-free formula for f64 margins (positive where it holds, roughly the signed
/// distance to the boundary of its set).
#[derive(Debug, Clone)]
pub enum FFormula {
    Const(bool),
    Atom { p: FPoly, grad: Vec<FPoly>, rel: Rel },
    And(Vec<FFormula>),
    Or(Vec<FFormula>),
    Not(Box<FFormula>),
}

/// The margin of a true constant (and the cap of every margin).
pub const BIG: f64 = 1e6;

impl FFormula {
    /// `f` over the variables `vars` (`None` for a quantifier or another variable).
    pub fn of(f: &Formula, vars: &[Var]) -> Option<FFormula> {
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

    /// Word operations of one [`Self::margin`].
    pub fn cost(&self) -> u64 {
        match self {
            FFormula::Const(_) => 1,
            FFormula::Atom { p, grad, .. } => p.cost() + grad.iter().map(FPoly::cost).sum::<u64>() + 1,
            FFormula::And(gs) | FFormula::Or(gs) => gs.iter().map(FFormula::cost).sum::<u64>() + 1,
            FFormula::Not(g) => g.cost() + 1,
        }
    }

    /// An approximate signed distance at `x`: each atom's value over its gradient's length,
    /// min over conjunctions, max over disjunctions; positive where the formula holds (up to
    /// rounding: never used to decide).
    pub fn margin(&self, x: &[f64]) -> f64 {
        match self {
            FFormula::Const(b) => {
                if *b {
                    BIG
                } else {
                    -BIG
                }
            }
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

/// Solve the square system `a x = b` in f64 by Gaussian elimination with partial pivoting;
/// `None` when (numerically) singular or not finite.
#[allow(clippy::needless_range_loop)] // row operations index two rows of the same matrix
pub fn solve_f64(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| a[i][col].abs().partial_cmp(&a[j][col].abs()).unwrap_or(std::cmp::Ordering::Equal))?;
        let p = a[piv][col].abs();
        if p.is_nan() || p <= 1e-12 * scale {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let k = a[r][col] / a[col][col];
            for c in col..n {
                a[r][c] -= k * a[col][c];
            }
            b[r] -= k * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|c| a[r][c] * x[c]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_finds_simple_fractions() {
        assert_eq!(round_rational(0.333_333_4, 10), Some(Rat::frac(1, 3)));
        assert_eq!(round_rational(-2.5, 4), Some(Rat::frac(-5, 2)));
        assert_eq!(round_rational(f64::NAN, 4), None);
    }

    #[test]
    fn nelder_mead_finds_a_quadratic_minimum() {
        let mut f = |x: &[f64]| -> Result<f64, ()> { Ok((x[0] - 1.0).powi(2) + (x[1] + 2.0).powi(2)) };
        let (x, v) = nelder_mead(&mut f, &[0.0, 0.0], 1.0, 500).unwrap();
        assert!(v < 1e-8 && (x[0] - 1.0).abs() < 1e-3 && (x[1] + 2.0).abs() < 1e-3);
    }

    #[test]
    fn gaussian_elimination_solves_and_refuses_singular() {
        let x = solve_f64(vec![vec![0.0, 2.0], vec![1.0, 1.0]], vec![4.0, 3.0]).unwrap();
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 2.0).abs() < 1e-12);
        assert!(solve_f64(vec![vec![1.0, 2.0], vec![2.0, 4.0]], vec![1.0, 2.0]).is_none());
    }
}
