//! Exact order on real algebraic numbers, and the simplest rational between two of them.
//!
//! Two irrational numbers whose intervals overlap are equal exactly when the gcd `g` of their
//! defining polynomials changes sign over the intersection of the intervals (neither end of
//! it is a root of `g`, and `g` has at most one root there); otherwise bisection separates them.
//!
//! Every comparison takes a [`Budget`]: separating two close numbers may need many bisections
//! at a growing precision, each charged by the bit size of its evaluation. `Real` therefore
//! implements neither `Ord` nor `PartialEq` (a trait method cannot return the budget error);
//! sorting and deduplication go through [`Real::sort_dedup_budgeted`].

use super::{Kind, Real};
use crate::arith::{Bound, Interval, Rat};
use crate::budget::{Budget, BudgetExceeded};
use crate::roots::refine::{charge_eval, sign_at};
use std::cmp::Ordering;

const STAGE: &str = "algebraic number";

impl Real {
    /// Exact comparison with a rational (refines the interval when `r` lies inside it).
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use std::cmp::Ordering;
    /// let s = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// assert_eq!(s.cmp_rat(&Rat::frac(141421, 100000)), Ordering::Greater);
    /// assert_eq!(s.cmp_rat(&Rat::frac(141422, 100000)), Ordering::Less);
    /// ```
    ///
    /// With no budget: one exact evaluation at most (no refinement loop), so its cost is that
    /// of evaluating the defining polynomial at `r`; stages with a budget use
    /// [`Real::cmp_rat_budgeted`].
    pub fn cmp_rat(&self, r: &Rat) -> Ordering {
        self.cmp_rat_budgeted(r, &Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Real::cmp_rat`] under a budget (the evaluation is charged by its bit size).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`.
    pub fn cmp_rat_budgeted(&self, r: &Rat, budget: &Budget) -> Result<Ordering, BudgetExceeded> {
        match &self.kind {
            Kind::Rat(x) => Ok(x.cmp(r)),
            Kind::Root(root) => {
                if let Some(x) = root.exact.get() {
                    return Ok(x.cmp(r));
                }
                let o = root.bracket.borrow_mut().locate(&root.poly, r, STAGE, budget)?;
                if o == Ordering::Equal {
                    let _ = root.exact.set(r.clone());
                }
                Ok(o)
            }
        }
    }

    /// Exact comparison under a budget.
    ///
    /// Given two real algebraic numbers. Returns their order, exactly. Such that every
    /// bisection is charged by the bit size of its evaluation (close numbers cost more).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"` or `"polynomial gcd"`.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use qeplan::budget::Budget;
    /// use std::cmp::Ordering;
    /// let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// let s3 = Real::sqrt_of_rat(&Rat::from_i64(3)).unwrap();
    /// assert_eq!(s2.cmp_budgeted(&s3, &Budget::new(10_000)), Ok(Ordering::Less));
    /// ```
    pub fn cmp_budgeted(&self, o: &Real, budget: &Budget) -> Result<Ordering, BudgetExceeded> {
        if std::ptr::eq(self, o) {
            return Ok(Ordering::Equal);
        }
        let mut equality_checked = false;
        loop {
            match (self.as_rat(), o.as_rat()) {
                (Some(a), Some(b)) => return Ok(a.cmp(b)),
                (Some(a), None) => return Ok(o.cmp_rat_budgeted(a, budget)?.reverse()),
                (None, Some(b)) => return self.cmp_rat_budgeted(b, budget),
                (None, None) => {}
            }
            let (la, ha) = self.enclosure();
            let (lb, hb) = o.enclosure();
            if ha <= lb {
                return Ok(Ordering::Less);
            }
            if hb <= la {
                return Ok(Ordering::Greater);
            }
            // Step 1 (once): equal iff the common factor has its root in the intersection.
            if !equality_checked {
                equality_checked = true;
                let (pa, pb) = match (self.defining_poly(), o.defining_poly()) {
                    (Some(pa), Some(pb)) => (pa, pb),
                    _ => continue,
                };
                let g = if pa == pb { pa.clone() } else { pa.gcd_budgeted(pb, budget)? };
                if g.degree().unwrap_or(0) > 0 {
                    let lo = if la > lb { &la } else { &lb };
                    let hi = if ha < hb { &ha } else { &hb };
                    charge_eval(&g, lo, STAGE, budget)?;
                    charge_eval(&g, hi, STAGE, budget)?;
                    if sign_at(&g, lo) != sign_at(&g, hi) {
                        return Ok(Ordering::Equal);
                    }
                }
            }
            // Step 2: distinct numbers; bisect the wider interval until they separate.
            let wider = if &ha - &la >= &hb - &lb { self } else { o };
            wider.bisect_once(budget)?;
        }
    }

    /// Whether the two numbers are equal, exactly, under a budget.
    ///
    /// # Errors
    /// As [`Real::cmp_budgeted`].
    pub fn eq_budgeted(&self, o: &Real, budget: &Budget) -> Result<bool, BudgetExceeded> {
        Ok(self.cmp_budgeted(o, budget)? == Ordering::Equal)
    }

    /// The numbers in increasing order without repeats, by budgeted exact comparisons.
    ///
    /// Given any list. Returns it sorted, each value once (of equal numbers, the first one in
    /// the input is kept, so its representation is). Such that `O(n log n)` comparisons are
    /// made (binary insertion), each charged as [`Real::cmp_budgeted`].
    ///
    /// # Errors
    /// As [`Real::cmp_budgeted`].
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// use qeplan::budget::Budget;
    /// let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// let v = vec![s2.clone(), Real::from_i64(1), s2, Real::from_i64(-3)];
    /// let v = Real::sort_dedup_budgeted(v, &Budget::new(100_000)).unwrap();
    /// let shown: Vec<String> = v.iter().map(|x| x.to_decimal(2)).collect();
    /// assert_eq!(shown, ["-3", "1", "1.41"]);
    /// ```
    pub fn sort_dedup_budgeted(v: Vec<Real>, budget: &Budget) -> Result<Vec<Real>, BudgetExceeded> {
        let mut out: Vec<Real> = Vec::with_capacity(v.len());
        for x in v {
            // Binary search for the first element >= x.
            let (mut lo, mut hi) = (0usize, out.len());
            let mut equal = false;
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                budget.spend(STAGE, 1)?;
                match out[mid].cmp_budgeted(&x, budget)? {
                    Ordering::Less => lo = mid + 1,
                    Ordering::Greater => hi = mid,
                    Ordering::Equal => {
                        equal = true;
                        break;
                    }
                }
            }
            if !equal {
                budget.spend(STAGE, 1 + (out.len() - lo) as u64 / 8)?;
                out.insert(lo, x);
            }
        }
        Ok(out)
    }

    /// Whether the interval has no points, by budgeted comparisons of its ends.
    ///
    /// # Errors
    /// As [`Real::cmp_budgeted`].
    pub fn interval_is_empty(iv: &Interval<Real>, budget: &Budget) -> Result<bool, BudgetExceeded> {
        Ok(match (&iv.lo, &iv.hi) {
            (Bound::Closed(a), Bound::Closed(b)) => a.cmp_budgeted(b, budget)? == Ordering::Greater,
            (Bound::Closed(a) | Bound::Open(a), Bound::Closed(b) | Bound::Open(b)) => a.cmp_budgeted(b, budget)? != Ordering::Less,
            _ => false,
        })
    }

    /// Whether `x` lies in the interval, by budgeted comparisons with its ends.
    ///
    /// # Errors
    /// As [`Real::cmp_budgeted`].
    pub fn interval_contains(iv: &Interval<Real>, x: &Real, budget: &Budget) -> Result<bool, BudgetExceeded> {
        let lo_ok = match &iv.lo {
            Bound::Unbounded => true,
            Bound::Closed(a) => a.cmp_budgeted(x, budget)?.is_le(),
            Bound::Open(a) => a.cmp_budgeted(x, budget)?.is_lt(),
        };
        Ok(lo_ok
            && match &iv.hi {
                Bound::Unbounded => true,
                Bound::Closed(b) => x.cmp_budgeted(b, budget)?.is_le(),
                Bound::Open(b) => x.cmp_budgeted(b, budget)?.is_lt(),
            })
    }

    /// The largest of a non-empty list, by budgeted exact comparisons (`None` when empty).
    ///
    /// # Errors
    /// As [`Real::cmp_budgeted`].
    pub fn max_budgeted(v: Vec<Real>, budget: &Budget) -> Result<Option<Real>, BudgetExceeded> {
        let mut best: Option<Real> = None;
        for x in v {
            let better = match &best {
                None => true,
                Some(b) => x.cmp_budgeted(b, budget)? == Ordering::Greater,
            };
            if better {
                best = Some(x);
            }
        }
        Ok(best)
    }

    /// The simplest rational strictly between `a` and `b` (smallest denominator, then
    /// smallest absolute numerator; see [`Rat::simplest_between`]).
    ///
    /// Given `a < b`. Returns the simplest rational of the open interval `(a, b)`, exactly: the
    /// Stern–Brocot descent towards `(a, b)`, in which runs of moves in one direction are
    /// taken at once by exponential and binary search, so the number of exact comparisons is
    /// `O(log)` of the answer's denominator (Graham, Knuth, Patashnik, *Concrete Mathematics*,
    /// §4.5; continued fractions).
    ///
    /// # Panics
    /// If `a >= b`.
    ///
    /// ```
    /// use qeplan::algebraic::Real;
    /// use qeplan::arith::Rat;
    /// let s2 = Real::sqrt_of_rat(&Rat::from_i64(2)).unwrap();
    /// let s3 = Real::sqrt_of_rat(&Rat::from_i64(3)).unwrap();
    /// assert_eq!(Real::simplest_between(&s2, &s3), Rat::frac(3, 2));
    /// assert_eq!(Real::simplest_between(&Real::from_i64(-1), &s2), Rat::zero());
    /// assert_eq!(Real::simplest_between(&s2, &Real::from_rat(Rat::frac(3, 2))), Rat::frac(10, 7));
    /// ```
    pub fn simplest_between(a: &Real, b: &Real) -> Rat {
        // Unlimited: for callers without a budget (examples, tests); library stages call
        // `simplest_between_budgeted`.
        Real::simplest_between_budgeted(a, b, &Budget::unlimited()).expect("unlimited budget")
    }

    /// [`Real::simplest_between`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"algebraic number"`.
    ///
    /// # Panics
    /// If `a >= b`.
    pub fn simplest_between_budgeted(a: &Real, b: &Real, budget: &Budget) -> Result<Rat, BudgetExceeded> {
        assert!(a.cmp_budgeted(b, budget)? == Ordering::Less, "invariant: simplest_between needs a < b");
        let zero = Rat::zero();
        match (a.cmp_rat_budgeted(&zero, budget)?, b.cmp_rat_budgeted(&zero, budget)?) {
            (Ordering::Less, Ordering::Greater) => Ok(zero),
            (_, Ordering::Less | Ordering::Equal) => {
                let (na, nb) = (b.neg(), a.neg());
                Ok(-stern_brocot(&na, &nb, budget)?)
            }
            _ => stern_brocot(a, b, budget),
        }
    }
}

/// The simplest rational in `(x, y)` for `0 <= x < y`.
fn stern_brocot(x: &Real, y: &Real, budget: &Budget) -> Result<Rat, BudgetExceeded> {
    use crate::arith::Int;
    let step = |t: &Rat| -> Result<(), BudgetExceeded> { budget.spend(STAGE, 1 + t.bit_len() as u64 / 64) };
    // t <= x, and t < y, by exact comparison (each charged by its evaluation's bits).
    let le_x = |t: &Rat| -> Result<bool, BudgetExceeded> { Ok(x.cmp_rat_budgeted(t, budget)? != Ordering::Less) };
    let lt_y = |t: &Rat| -> Result<bool, BudgetExceeded> { Ok(y.cmp_rat_budgeted(t, budget)? == Ordering::Greater) };
    // Bounds L = a/b <= x and R = c/d >= y (R = 1/0 is +infinity).
    let (mut a, mut b, mut c, mut d) = (Int::zero(), Int::one(), Int::one(), Int::zero());
    let one = Int::one();
    loop {
        // Right run: L_j = (a + j c) / (b + j d); find the least j >= 1 with L_j > x.
        let l = |j: &Int| Rat::new(&a + &(j * &c), &b + &(j * &d));
        let m = l(&one);
        step(&m)?;
        if le_x(&m)? {
            let (mut lo, mut hi) = (one.clone(), Int::from(2));
            loop {
                let t = l(&hi);
                step(&t)?;
                if !le_x(&t)? {
                    break;
                }
                lo = hi.clone();
                hi = hi.shl(1);
            }
            while &hi - &lo > one {
                let mid = (&lo + &hi).shr_floor(1);
                let t = l(&mid);
                step(&t)?;
                if le_x(&t)? {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let cand = l(&hi);
            if lt_y(&cand)? {
                return Ok(cand);
            }
            // New bounds (L_(j-1), L_j).
            let (na, nb) = (&a + &(&lo * &c), &b + &(&lo * &d));
            let (nc, nd) = (&a + &(&hi * &c), &b + &(&hi * &d));
            (a, b, c, d) = (na, nb, nc, nd);
            continue;
        }
        // The mediant is past x: the answer if it is below y, else a left run.
        if lt_y(&m)? {
            return Ok(m);
        }
        // Left run: R_j = (j a + c) / (j b + d); find the least j >= 1 with R_j < y.
        let r = |j: &Int| Rat::new(&(j * &a) + &c, &(j * &b) + &d);
        let (mut lo, mut hi) = (one.clone(), Int::from(2));
        loop {
            let t = r(&hi);
            step(&t)?;
            if lt_y(&t)? {
                break;
            }
            lo = hi.clone();
            hi = hi.shl(1);
        }
        while &hi - &lo > one {
            let mid = (&lo + &hi).shr_floor(1);
            let t = r(&mid);
            step(&t)?;
            if lt_y(&t)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let cand = r(&hi);
        if !le_x(&cand)? {
            return Ok(cand);
        }
        // New bounds (R_j, R_(j-1)).
        let (na, nb) = (&(&hi * &a) + &c, &(&hi * &b) + &d);
        let (nc, nd) = (&(&lo * &a) + &c, &(&lo * &b) + &d);
        (a, b, c, d) = (na, nb, nc, nd);
    }
}
