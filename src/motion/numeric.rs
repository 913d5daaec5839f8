//! The floating-point side of the curved search ([`super::curved`]): f64 copies of polynomials
//! and region formulas (an approximate signed distance); Nelder–Mead and rounding to simple
//! rationals come from [`crate::qe::numeric`]. Nothing here decides anything: its numbers only propose candidates that exact
//! arithmetic then certifies.

use crate::arith::Rel;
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

// Nelder–Mead (and `round_rational`, re-exported by curved.rs) are the QE layer's: the
// exists-forall decision uses the same, one layer down.
pub(crate) use crate::qe::numeric::nelder_mead;
