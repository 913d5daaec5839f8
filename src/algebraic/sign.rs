//! The exact sign of a rational polynomial at a real algebraic number.
//!
//! For an irrational `a` with defining polynomial `q` on `(lo, hi)` and a query `p`:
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
use crate::roots::refine::{charge_eval, sign_at, split_point};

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
        let cs = c.sign();
        if let Some(r) = self.as_rat() {
            charge_eval(&pz, r, STAGE, budget)?;
            return Ok(cs * sign_at(&pz, r));
        }
        let mut rounds = 0u32;
        loop {
            if let Some(r) = self.as_rat() {
                charge_eval(&pz, r, STAGE, budget)?;
                return Ok(cs * sign_at(&pz, r));
            }
            let (lo, hi) = self.enclosure();
            // Step 1: no root of p on the interval (the transform charged by bit sizes).
            if descartes_in(&pz, &lo, &hi, STAGE, budget)? == 0 {
                let m = split_point(&lo, &hi);
                charge_eval(&pz, &m, STAGE, budget)?;
                let s = sign_at(&pz, &m);
                debug_assert!(s != Sign::Zero);
                return Ok(cs * s);
            }
            // Step 2 (once): a common factor with the defining polynomial.
            if rounds == 0 {
                let q = self.defining_poly().expect("irrational numbers have a defining polynomial");
                let g = q.gcd_budgeted(&pz, budget)?;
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
