//! Certified range enclosures of a polynomial over an interval, from its Bernstein
//! coefficients in outward-rounded `f64` intervals ([`FIv`]).
//!
//! On `[lo, hi]`, write `p(lo + (hi - lo) y) = sum_i b_i C(n, i) y^i (1 - y)^(n - i)` for
//! `y` in `[0, 1]`; the basis polynomials are non-negative and sum to 1, so every value of `p`
//! on the closed interval lies in `[min b_i, max b_i]`. The `b_i` come from the monomial
//! coefficients by a Taylor shift by `lo`, a scaling by powers of `hi - lo`, and
//! `b_i = sum_{j <= i} C(i, j) / C(n, j) a_j`, each step in [`FIv`] (every operation rounded
//! outward, every rational entering checked exactly), so the enclosure holds for the exact
//! polynomial. This is a filter: callers use a sign it certifies (the enclosure excludes 0)
//! and fall back to exact arithmetic otherwise; `None` says nothing (degree above
//! [`MAX_DEGREE`], a number out of `f64`'s range, or an overflow).

use crate::arith::{FIv, Rat, Sign};
use crate::poly::UPoly;

/// The largest degree handled: the binomials `C(n, j)` stay exact in `f64` (below `2^53`).
pub const MAX_DEGREE: usize = 50;

/// An enclosure of `{ p(t) : lo <= t <= hi }`, given `lo <= hi`; see the module comment.
///
/// About `n^2` interval operations for degree `n`, no allocation beyond one vector of `n + 1`
/// intervals.
///
/// ```
/// use qeplan::arith::Rat;
/// use qeplan::poly::UPoly;
/// use qeplan::roots::bernstein::range_enclosure;
/// // (t - 2)^2 + 1 on [0, 1] takes values in [2, 5].
/// let p = UPoly::from_i64s(&[5, -4, 1]);
/// let r = range_enclosure(&p, &Rat::from_i64(0), &Rat::from_i64(1)).unwrap();
/// assert!(r.lo <= 2.0 && r.hi >= 5.0 && r.lo > 1.0);
/// ```
pub fn range_enclosure(p: &UPoly, lo: &Rat, hi: &Rat) -> Option<FIv> {
    let c = p.coeffs();
    if c.is_empty() {
        return Some(FIv::exact(0.0));
    }
    let n = c.len() - 1;
    if n > MAX_DEGREE {
        return None;
    }
    let mut a: Vec<FIv> = c.iter().map(FIv::of_rat).collect::<Option<_>>()?;
    let l = FIv::of_rat(lo)?;
    let w = FIv::of_rat(&(hi - lo))?;
    // p(lo + x): the Taylor shift by lo.
    if !lo.is_zero() {
        for i in 0..n {
            for k in (i..n).rev() {
                a[k] = a[k] + l * a[k + 1];
            }
        }
    }
    // p(lo + w y): coefficient j times w^j.
    let mut wp = FIv::exact(1.0);
    for aj in a.iter_mut() {
        *aj = *aj * wp;
        wp = wp * w;
    }
    // Binomials C(n, j), exact in u64 (and in f64) for n <= 50.
    let mut cn = vec![1u64; n + 1];
    for j in 1..=n {
        cn[j] = cn[j - 1] * (n - j + 1) as u64 / j as u64;
    }
    // a_j / C(n, j) once each; then b_i = sum_j C(i, j) (a_j / C(n, j)), the integers C(i, j)
    // exact in f64, so each term is one scaling rounded outward.
    for (aj, &c) in a.iter_mut().zip(&cn) {
        if c != 1 {
            *aj = *aj * FIv::ratio(1, c);
        }
    }
    let (mut min, mut max) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=n {
        let mut b = FIv::exact(0.0);
        let mut cij = 1u64; // C(i, j)
        for (j, aj) in a.iter().enumerate().take(i + 1) {
            b = b + aj.scale_exact(cij as f64);
            cij = cij * (i - j) as u64 / (j + 1) as u64;
        }
        if !b.is_finite() {
            return None;
        }
        min = min.min(b.lo);
        max = max.max(b.hi);
    }
    Some(FIv { lo: min, hi: max })
}

/// Word operations of [`range_enclosure`] (or [`value_enclosure`]) on `p`, for the budget:
/// about `n^2` interval operations, and the exact check of each rational entering (an integer
/// product and a shift of up to 1074 bits per coefficient and end).
pub fn range_enclosure_words(p: &UPoly, lo: &Rat, hi: &Rat) -> u128 {
    let n = p.coeffs().len() as u128;
    let bits = p.max_bits().max(lo.bit_len() as u64).max(hi.bit_len() as u64);
    4 * n * n + 8 * (n + 2) * (u128::from(crate::budget::cost::limbs(bits)) + 20)
}

/// An enclosure of `p(x)` for every `x` in the interval `x`, by Horner's rule in [`FIv`]
/// (not finite when a coefficient is out of `f64`'s range or the evaluation overflows).
pub fn value_enclosure(p: &UPoly, x: FIv) -> FIv {
    let mut acc = FIv::exact(0.0);
    for c in p.coeffs().iter().rev() {
        let Some(ci) = FIv::of_rat(c) else { return FIv { lo: f64::NAN, hi: f64::NAN } };
        acc = acc * x + ci;
    }
    acc
}

/// The sign of `p` at every point of the closed `[lo, hi]`, when the enclosure certifies one
/// (never `Sign::Zero`: a polynomial vanishing on the interval gets `None`).
pub fn sign_on(p: &UPoly, lo: &Rat, hi: &Rat) -> Option<Sign> {
    range_enclosure(p, lo, hi)?.sign()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encloses_sampled_values_and_binomials_are_exact() {
        // Degree 50 with alternating coefficients on a few intervals: every sampled exact value
        // lies inside the enclosure.
        let p = UPoly::new((0..=50).map(|i| Rat::frac(if i % 3 == 0 { -(i as i64) - 1 } else { i as i64 + 2 }, 7)).collect());
        for (lo, hi) in [(Rat::frac(-1, 2), Rat::frac(1, 3)), (Rat::zero(), Rat::frac(1, 1000)), (Rat::frac(9, 10), Rat::from_i64(1))] {
            let r = range_enclosure(&p, &lo, &hi).expect("in range");
            for k in 0..=20 {
                let t = &lo + &((&hi - &lo) * Rat::frac(k, 20));
                let v = p.eval(&t);
                assert!(crate::arith::rat_of(r.lo) <= v && v <= crate::arith::rat_of(r.hi), "p({t}) = {v} outside [{}, {}]", r.lo, r.hi);
            }
        }
        // Degree 51: not handled.
        assert!(range_enclosure(&UPoly::from_i64s(&[1; 52]), &Rat::zero(), &Rat::one()).is_none());
        // A root at an end: no sign.
        assert_eq!(sign_on(&UPoly::from_i64s(&[-1, 1]), &Rat::zero(), &Rat::one()), None);
        assert_eq!(sign_on(&UPoly::from_i64s(&[-1, 1]), &Rat::frac(11, 10), &Rat::from_i64(2)), Some(Sign::Positive));
    }
}
