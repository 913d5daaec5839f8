//! Bounds on the absolute values of roots, and on positive roots.
//!
//! Power-of-two bounds are computed from bit lengths alone (no division, no root extraction):
//! if `2^(b-1) <= |a| < 2^b` then `|a_(n-i) / a_n| < 2^(b_(n-i) - b_n + 1)`, and so
//! `|a_(n-i) / a_n|^(1/i) < 2^ceil((b_(n-i) - b_n + 1) / i)`.
//!
//! References: Fujiwara (1916); Kioustelidis, "Bounds for positive roots of polynomials",
//! J. Comput. Appl. Math. 16 (1986); Akritas, Strzeboński, Vigklas (2008) compare them.

use crate::arith::{Int, Rat, Sign};
use crate::poly::ZPoly;

/// Cauchy's bound.
///
/// Given `p` of degree `n >= 1`. Returns `B = 1 + max_i |a_i / a_n|`, such that every complex
/// root `z` of `p` has `|z| < B`. Returns 0 for constants (which have no roots) and for zero.
///
/// ```
/// use qeplan::poly::ZPoly;
/// use qeplan::arith::Rat;
/// use qeplan::roots::bounds::cauchy_bound;
/// assert_eq!(cauchy_bound(&ZPoly::from_i64s(&[-6, 1, 2])), Rat::from_i64(4)); // 1 + 6/2
/// ```
pub fn cauchy_bound(p: &ZPoly) -> Rat {
    let Some(n) = p.degree() else { return Rat::zero() };
    if n == 0 {
        return Rat::zero();
    }
    let c = p.coeffs();
    let lc = c[n].abs();
    let max = c[..n].iter().map(Int::abs).max().unwrap_or_else(Int::zero);
    Rat::one() + Rat::new(max, lc)
}

/// `ceil(a / b)` for `b > 0`.
pub(crate) fn ceil_div(a: i64, b: i64) -> i64 {
    -((-a).div_euclid(b))
}

fn log2_bound(c: &[Int], n: usize, pick: impl Fn(&Int) -> bool) -> Option<i64> {
    let bn = c[n].bit_len() as i64;
    let mut best: Option<i64> = None;
    for i in 1..=n {
        let a = &c[n - i];
        if a.is_zero() || !pick(a) {
            continue;
        }
        let e = ceil_div(a.bit_len() as i64 - bn + 1, i as i64);
        best = Some(best.map_or(e, |b| b.max(e)));
    }
    best.map(|e| e + 1)
}

/// Fujiwara's bound as a power of two.
///
/// Given `p`. Returns `Some(k)` such that every complex root `z` of `p` has `|z| < 2^k`
/// (`2 max_i |a_(n-i)/a_n|^(1/i)` rounded up to a power of two), `None` when `p` has no non-zero
/// root (zero, constants, and `c x^n`).
pub fn fujiwara_bound_log2(p: &ZPoly) -> Option<i64> {
    let n = p.degree()?;
    if n == 0 {
        return None;
    }
    log2_bound(p.coeffs(), n, |_| true)
}

/// A bound on the positive roots as a power of two (Kioustelidis: only the coefficients of
/// sign opposite to the leading one count).
///
/// Given `p`. Returns `Some(k)` such that every positive real root of `p` is `< 2^k`, or `None`
/// when `p` has no positive root by Descartes' rule (no coefficient of sign opposite to the
/// leading coefficient), including zero and constants.
///
/// ```
/// use qeplan::poly::ZPoly;
/// use qeplan::roots::bounds::positive_root_bound_log2;
/// // x^2 - 3: the positive root 1.73 < 2^k
/// let k = positive_root_bound_log2(&ZPoly::from_i64s(&[-3, 0, 1])).unwrap();
/// assert!(k >= 1 && k <= 3);
/// assert_eq!(positive_root_bound_log2(&ZPoly::from_i64s(&[3, 0, 1])), None);
/// ```
pub fn positive_root_bound_log2(p: &ZPoly) -> Option<i64> {
    let n = p.degree()?;
    if n == 0 {
        return None;
    }
    let s = p.coeffs()[n].sign();
    log2_bound(p.coeffs(), n, |a| a.sign() != s && a.sign() != Sign::Zero)
}
