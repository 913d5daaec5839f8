//! The exact sign of a rational polynomial at a real algebraic number.
//!
//! For an irrational `a` with defining polynomial `q` on `(lo, hi)` and a query `p`:
//! 0. a fixed-point interval evaluation of `p` over `[lo, hi]` (outward-rounded integer
//!    arithmetic, [`horner_enclosure`]) that excludes 0 gives the sign at once: the common case,
//!    at a cost of `n` products of numbers of about the interval's precision;
//! 1. if Descartes' rule shows `p` has no root in `(lo, hi)`, the sign at any interior point
//!    is the answer;
//! 2. otherwise `p(a) = 0` iff `g = gcd(p, q)` vanishes at `a`, i.e. changes sign over
//!    `(lo, hi)` (`g` divides `q`, so it has at most one root there and none at the ends);
//! 3. otherwise `p(a) != 0`, and bisection shrinks the interval until step 1 applies, which it
//!    must once the interval is small enough that no complex root of `p` is near it
//!    (Obreshkoff's one-circle theorem).

use super::Real;
use crate::arith::{Rat, Sign};
use crate::budget::{Budget, BudgetExceeded};
use crate::poly::UPoly;
use crate::roots::descartes::descartes_in;
use crate::roots::refine::{charge_eval, enclosure_words, horner_enclosure, sign_at, split_point};
use crate::poly::ZPoly;

/// The sign of `p` on all of `[lo, hi]` (`lo < hi`) when a fixed-point interval evaluation
/// proves it (the enclosure of `p([lo, hi])` excludes 0), else `None`. The ends are rounded
/// outward to dyadic numbers first (a wider interval, so still sound). Charged first.
fn sign_by_enclosure(p: &ZPoly, lo: &Rat, hi: &Rat, budget: &Budget) -> Result<Option<Sign>, BudgetExceeded> {
    let w = hi - lo;
    let Some(lw) = w.floor_log2_abs() else { return Ok(None) };
    // Dyadic ends keep their exponent; others are rounded at 2^-8 of the width.
    let exp = |x: &Rat| if x.is_dyadic() { Some(x.denom().trailing_zeros().unwrap_or(0) as i64) } else { None };
    let k = match (exp(lo), exp(hi)) {
        (Some(a), Some(b)) => a.max(b),
        _ => 8 - lw,
    }
    .max(0);
    if k > 1 << 24 {
        return Ok(None);
    }
    let k = k as usize;
    let ml = lo.mul_pow2(k as i64).floor();
    let mh = hi.mul_pow2(k as i64).ceil();
    let f = k + 64;
    let kb = (ml.bit_len().max(mh.bit_len()) + k) as u64;
    let int_bits = (ml.bit_len().max(mh.bit_len()) as u64).saturating_sub(k as u64);
    budget.charge_words(STAGE, enclosure_words(p, kb, int_bits, f as u64, false))?;
    let (l, h) = horner_enclosure(p, &ml, &mh, k, f);
    Ok(if l.is_positive() {
        Some(Sign::Positive)
    } else if h.is_negative() {
        Some(Sign::Negative)
    } else {
        None
    })
}

const STAGE: &str = "algebraic number";

impl Real {
    /// The exact sign of `p` at this number.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::{Rat, Sign};
    /// use qeplan::poly::UPoly;
    /// let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// assert_eq!(s2.sign_of(&UPoly::from_i64s(&[-2, 0, 1])), Sign::Zero);     // x^2 - 2
    /// assert_eq!(s2.sign_of(&UPoly::from_i64s(&[-3, 2])), Sign::Negative);    // 2x - 3
    /// assert_eq!(s2.sign_of(&UPoly::from_i64s(&[0, -4, 0, 2])), Sign::Zero);  // 2x^3 - 4x
    /// ```
    pub fn sign_of(&self, p: &UPoly) -> Sign {
        self.sign_of_budgeted(p, &Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Real::sign_of`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"` or `"polynomial gcd"`.
    pub fn sign_of_budgeted(&self, p: &UPoly, budget: &Budget) -> Result<Sign, BudgetExceeded> {
        if let Some(c) = p.as_constant() {
            return Ok(c.sign());
        }
        let (c, pz) = p.to_primitive_z_budgeted(STAGE, budget)?;
        Ok(c.sign() * self.sign_of_z_budgeted(&pz, budget)?)
    }

    /// The sign of a non-constant primitive integer polynomial `pz` at `self` (the work of
    /// [`Real::sign_of_budgeted`] after its conversion to the primitive form, for callers that
    /// keep that form across many points).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"` or `"polynomial gcd"`.
    pub fn sign_of_z_budgeted(&self, pz: &ZPoly, budget: &Budget) -> Result<Sign, BudgetExceeded> {
        if let Some(r) = self.as_rat() {
            charge_eval(pz, r, STAGE, budget)?;
            return Ok(sign_at(pz, r));
        }
        let mut rounds = 0u32;
        loop {
            if let Some(r) = self.as_rat() {
                charge_eval(pz, r, STAGE, budget)?;
                return Ok(sign_at(pz, r));
            }
            let (lo, hi) = self.enclosure();
            // Step 0: an interval evaluation that excludes 0.
            if let Some(s) = sign_by_enclosure(pz, &lo, &hi, budget)? {
                return Ok(s);
            }
            // Step 1: no root of p on the interval (the transform charged by bit sizes).
            if descartes_in(pz, &lo, &hi, STAGE, budget)? == 0 {
                let m = split_point(&lo, &hi);
                charge_eval(pz, &m, STAGE, budget)?;
                let s = sign_at(pz, &m);
                debug_assert!(s != Sign::Zero);
                return Ok(s);
            }
            // Step 2 (once): a common factor with the defining polynomial.
            if rounds == 0 {
                let q = self.defining_poly().expect("irrational numbers have a defining polynomial");
                let g = q.gcd_budgeted(pz, budget)?;
                if g.degree().unwrap_or(0) > 0 {
                    charge_eval(&g, &lo, STAGE, budget)?;
                    charge_eval(&g, &hi, STAGE, budget)?;
                    if sign_at(&g, &lo) != sign_at(&g, &hi) {
                        return Ok(Sign::Zero);
                    }
                }
            }
            // Step 3: p(a) != 0; shrink (more bisections per Descartes test as rounds go on).
            for _ in 0..(1u32 << rounds.min(4)) {
                self.bisect_once(budget)?;
            }
            rounds += 1;
        }
    }

    /// The sign of the number itself (one evaluation at 0 at most; see [`Real::cmp_rat`]).
    pub fn sign(&self) -> Sign {
        Sign::from_ordering(self.cmp_rat(&Rat::zero()))
    }
}
