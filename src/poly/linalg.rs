//! Exact division with a budget and Bareiss determinants over `Q[variables]`.
//!
//! [`div_exact`] divides by repeatedly cancelling the leading term in the graded lexicographic
//! order ([`Monomial::grlex_cmp`]); [`bareiss_det`] is Bareiss' fraction-free elimination, whose
//! every division is exact (Bareiss 1968, "Sylvester's identity and multistep integer-preserving
//! Gaussian elimination"). Both serve the linear-equation step of QE (Cramer's rule over the
//! parameters), whose stage name they charge.

use super::{MPoly, Monomial};
use crate::budget::Budget;
use crate::error::{Error, Result};

/// The budget stage charged (the only caller solves linear equations).
const STAGE: &str = "linear equations";

/// `p / d` when `d` divides `p` exactly (`None` otherwise, also for `d = 0`).
///
/// ```
/// use qeplan::poly::{div_exact, MPoly, Var};
/// use qeplan::Budget;
/// let (x, y) = (MPoly::var(Var::new("x")), MPoly::var(Var::new("y")));
/// let p = &(&x * &x) - &(&y * &y);
/// let b = Budget::default();
/// assert_eq!(div_exact(&p, &(&x + &y), &b).unwrap(), Some(&x - &y));
/// assert_eq!(div_exact(&p, &(&x + &MPoly::one()), &b).unwrap(), None);
/// ```
///
/// # Errors
/// [`crate::Error::Budget`] in stage "linear equations" / "polynomial product".
pub fn div_exact(p: &MPoly, d: &MPoly, budget: &Budget) -> Result<Option<MPoly>> {
    let Some((dm, dc)) = d.grlex_leading_term() else { return Ok(None) };
    let mut q = MPoly::zero();
    let mut r = p.clone();
    while let Some((rm, rc)) = r.grlex_leading_term() {
        budget.spend(STAGE, 1 + d.len() as u64)?;
        let mut pairs = Vec::new();
        for &(v, e) in rm.pairs() {
            let f = dm.pairs().iter().find(|&&(w, _)| w == v).map_or(0, |&(_, k)| k);
            if f > e {
                return Ok(None);
            }
            pairs.push((v, e - f));
        }
        if dm.pairs().iter().any(|&(v, _)| rm.pairs().iter().all(|&(w, _)| w != v)) {
            return Ok(None);
        }
        let t = MPoly::term(rc / dc, Monomial::from_pairs(&pairs));
        r = &r - &t.mul_budgeted(d, budget)?;
        q = &q + &t;
    }
    Ok(Some(q))
}

/// The determinant by Bareiss' fraction-free elimination (every division exact), rows swapped
/// to a non-zero pivot, preferring constant pivots.
///
/// # Errors
/// [`crate::Error::Budget`].
pub fn bareiss_det(mut m: Vec<Vec<MPoly>>, budget: &Budget) -> Result<MPoly> {
    let n = m.len();
    let mut negate = false;
    let mut prev = MPoly::one();
    for k in 0..n {
        // Pivot: a constant non-zero entry of column k if any, else any non-zero one.
        let pick = (k..n)
            .find(|&r| m[r][k].as_constant().is_some_and(|c| !c.is_zero()))
            .or_else(|| (k..n).find(|&r| !m[r][k].is_zero()));
        let Some(r) = pick else { return Ok(MPoly::zero()) };
        if r != k {
            m.swap(r, k);
            negate = !negate;
        }
        if k + 1 == n {
            break;
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let num = &m[i][j].mul_budgeted(&m[k][k], budget)? - &m[i][k].mul_budgeted(&m[k][j], budget)?;
                m[i][j] = div_exact(&num, &prev, budget)?.ok_or_else(|| {
                    Error::unsupported("internal: a Bareiss division was not exact (a bug; please report it)", None)
                })?;
            }
            m[i][k] = MPoly::zero();
        }
        prev = m[k][k].clone();
    }
    let d = m[n - 1][n - 1].clone();
    Ok(if negate { -d } else { d })
}
