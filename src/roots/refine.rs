//! Exact refinement of isolating intervals, and exact detection of rational roots.
//!
//! A [`Bracket`] is an open interval `(lo, hi)` holding exactly one root of a square-free
//! integer polynomial `p`, together with the sign of `p` just right of `lo` (the sign at `lo`,
//! or when `lo` is itself a root of `p`, the sign of `p'` there). Bisection needs only that sign
//! and the sign at the split point, so an end may be a root (of `p` or of another factor) and
//! the bracket still shrinks correctly.
//!
//! Rational roots: a rational root `a/b` of a primitive `p` has `b | lc(p)` (the rational root
//! theorem), so it lies on the lattice `Z / lc(p)`; a bracket containing at most one lattice
//! point decides rationality with one evaluation. A root-free image modulo a small prime shows
//! there is no rational root at all, which skips the search for most polynomials.

use crate::arith::{Int, Rat, Sign};
use crate::budget::{cost, Budget, BudgetExceeded};
use crate::poly::ZPoly;

use super::descartes::STAGE;
use super::RootInterval;

/// Word operations of one product of numbers of `a_bits` and `b_bits` bits as the big-number
/// library does it: schoolbook below 32 limbs, and for a longer smaller operand of `s` limbs,
/// `l / s` balanced products of Karatsuba cost `K(s) = 3 K(s / 2)`, `K(32) = 32^2`. At the
/// precisions of refinement (thousands of limbs) the schoolbook [`cost::mul`] overstates the
/// work tenfold and more, so a budget error came long before its nominal time.
pub(crate) fn mul_words(a_bits: u64, b_bits: u64) -> u128 {
    let (a, b) = (cost::limbs(a_bits), cost::limbs(b_bits));
    let (s, l) = (a.min(b), a.max(b));
    if s <= 32 {
        return u128::from(s) * u128::from(l);
    }
    let mut k: u128 = 32 * 32;
    let mut m = 32u64;
    while m < s {
        m *= 2;
        k *= 3;
    }
    // K at the power of two m >= s, scaled down linearly to s (an upper bound, since K grows
    // faster than linearly), for l / s (at least one) products of that size.
    k * u128::from(s) / u128::from(m) * u128::from(l.div_ceil(s))
}

/// Word operations of one exact evaluation of `p` at `x` (the cost model of [`crate::budget`]).
///
/// Horner's rule over the integers on `x = m / d`: `n` products of an accumulator that grows
/// to `b + n k` bits (`b + n k / 2` on average) by a `k`-bit number (`b` the coefficients' bits, `k` the bits of `m` and
/// `d`), plus `n` additions of that size; a non-dyadic `x` also builds the powers of `d`
/// and multiplies each coefficient by one, about as much again. So one bisection step of an
/// isolating interval at precision `k` bits costs `degree × (coefficient bits + degree × k) × k`
/// bit operations, in word units: refinement is charged by bits, not by coefficients.
pub(crate) fn eval_words(p: &ZPoly, x: &Rat) -> u128 {
    let n = p.coeffs().len() as u64;
    let b = p.max_bits() as u64;
    let k = x.bit_len() as u64;
    // The accumulator has b + i k bits at step i: on average b + n k / 2.
    let acc = b.saturating_add(n.saturating_mul(k) / 2);
    let per = mul_words(acc, k) + 2 * u128::from(cost::limbs(acc));
    let w = u128::from(n) * per;
    if x.is_dyadic() {
        w
    } else {
        2 * w
    }
}

/// Charge one exact evaluation of `p` at `x` in `stage`, before it is done.
pub(crate) fn charge_eval(p: &ZPoly, x: &Rat, stage: &'static str, budget: &Budget) -> Result<(), BudgetExceeded> {
    budget.charge_words(stage, eval_words(p, x))
}

/// The exact sign of `p` at `x`, with fast paths for integers and dyadic rationals.
pub(crate) fn sign_at(p: &ZPoly, x: &Rat) -> Sign {
    if x.is_integer() {
        return p.eval_int(&x.numer()).sign();
    }
    if x.is_dyadic() {
        // sign of sum c_i m^i 2^(e (n - i)), by Horner with shifts.
        let m = x.numer();
        let e = x.denom().trailing_zeros().unwrap_or(0);
        let c = p.coeffs();
        let Some(n) = c.len().checked_sub(1) else { return Sign::Zero };
        let mut acc = c[n].clone();
        for i in (0..n).rev() {
            acc *= &m;
            if !c[i].is_zero() {
                acc += c[i].shl(e * (n - i));
            }
        }
        return acc.sign();
    }
    p.sign_at(x)
}

/// The sign of `p` on `(x, x + eps)` for small `eps`: the sign of the first non-vanishing
/// derivative at `x`. Zero only for the zero polynomial.
pub(crate) fn sign_right_of(p: &ZPoly, x: &Rat, stage: &'static str, budget: &Budget) -> Result<Sign, BudgetExceeded> {
    let mut q = p.clone();
    while !q.is_zero() {
        charge_eval(&q, x, stage, budget)?;
        let s = sign_at(&q, x);
        if s != Sign::Zero {
            return Ok(s);
        }
        q = q.derivative();
    }
    Ok(Sign::Zero)
}

/// A dyadic point in the middle half of `(lo, hi)` (the midpoint when both ends are dyadic),
/// so that repeated splitting keeps denominators small.
pub(crate) fn split_point(lo: &Rat, hi: &Rat) -> Rat {
    if lo.is_dyadic() && hi.is_dyadic() {
        return Rat::midpoint(lo, hi);
    }
    let w = hi - lo;
    // 2^-k <= w / 4
    let k = 2 - w.floor_log2_abs().expect("non-empty interval");
    let t = (lo + &w.mul_pow2(-2)).mul_pow2(k);
    let m = Rat::from_int(t.ceil()).mul_pow2(-k);
    debug_assert!(lo < &m && &m < hi);
    m
}

/// An open interval with exactly one root of a square-free `p`, and the sign of `p` just right
/// of `lo`.
///
/// Every operation that evaluates `p` takes the budget and the stage to charge, and charges
/// the evaluation's cost ([`eval_words`]) before doing it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Bracket {
    pub lo: Rat,
    pub hi: Rat,
    pub s_lo: Sign,
}

impl Bracket {
    pub(crate) fn new(p: &ZPoly, lo: Rat, hi: Rat, stage: &'static str, budget: &Budget) -> Result<Bracket, BudgetExceeded> {
        let s_lo = sign_right_of(p, &lo, stage, budget)?;
        Ok(Bracket { lo, hi, s_lo })
    }
    pub(crate) fn width(&self) -> Rat {
        &self.hi - &self.lo
    }
    /// Cut at `x` in `(lo, hi)`: `Some(x)` if `x` is the root, else keeps the half holding it.
    pub(crate) fn cut(&mut self, p: &ZPoly, x: Rat, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        debug_assert!(self.lo < x && x < self.hi);
        charge_eval(p, &x, stage, budget)?;
        let s = sign_at(p, &x);
        if s == Sign::Zero {
            return Ok(Some(x));
        }
        if s == self.s_lo {
            self.lo = x;
        } else {
            self.hi = x;
        }
        Ok(None)
    }
    /// One bisection step.
    pub(crate) fn bisect(&mut self, p: &ZPoly, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        let m = split_point(&self.lo, &self.hi);
        self.cut(p, m, stage, budget)
    }
    /// Where the root lies relative to `x`: `Less` if the root is below `x`. Narrows the
    /// bracket when `x` is inside it; `Equal` means `x` is the root.
    pub(crate) fn locate(&mut self, p: &ZPoly, x: &Rat, stage: &'static str, budget: &Budget) -> Result<std::cmp::Ordering, BudgetExceeded> {
        use std::cmp::Ordering::*;
        if x <= &self.lo {
            return Ok(Greater);
        }
        if x >= &self.hi {
            return Ok(Less);
        }
        charge_eval(p, x, stage, budget)?;
        let s = sign_at(p, x);
        if s == Sign::Zero {
            return Ok(Equal);
        }
        Ok(if s == self.s_lo {
            self.lo = x.clone();
            Greater
        } else {
            self.hi = x.clone();
            Less
        })
    }
}

/// Refine an isolating interval by exact bisection.
///
/// Given a square-free `p` (any non-zero multiple of the root's minimal polynomial that is
/// square-free will do) and `iv` isolating one of its roots in the sense of [`RootInterval`],
/// and `width > 0`. Returns an interval for the same root of width at most `width`, with the
/// same multiplicity; `lo == hi` when a bisection point hits the root exactly. An exact `iv`
/// is returned unchanged.
///
/// # Errors
/// [`BudgetExceeded`] in stage `"root isolation"`.
///
/// # Panics
/// If `width <= 0`.
///
/// ```
/// use qeplan::arith::Rat;
/// use qeplan::budget::Budget;
/// use qeplan::poly::ZPoly;
/// use qeplan::roots::{refine, RootInterval};
/// let p = ZPoly::from_i64s(&[-2, 0, 1]);
/// let iv = RootInterval { lo: Rat::from_i64(1), hi: Rat::from_i64(2), multiplicity: 1 };
/// let r = refine(&p, &iv, &Rat::frac(1, 1000), &Budget::unlimited()).unwrap();
/// assert!(&r.hi - &r.lo <= Rat::frac(1, 1000));
/// assert!(r.lo < Rat::frac(1415, 1000) && Rat::frac(1414, 1000) < r.hi);
/// ```
pub fn refine(p: &ZPoly, iv: &RootInterval, width: &Rat, budget: &Budget) -> Result<RootInterval, BudgetExceeded> {
    assert!(width.is_positive(), "invariant: refinement width must be positive");
    if iv.lo == iv.hi {
        return Ok(iv.clone());
    }
    let mut b = Bracket::new(p, iv.lo.clone(), iv.hi.clone(), STAGE, budget)?;
    while &b.width() > width {
        if let Some(r) = b.bisect(p, STAGE, budget)? {
            return Ok(RootInterval { lo: r.clone(), hi: r, multiplicity: iv.multiplicity });
        }
    }
    Ok(RootInterval { lo: b.lo, hi: b.hi, multiplicity: iv.multiplicity })
}

const FILTER_PRIMES: [u64; 8] = [101, 103, 107, 109, 113, 127, 131, 137];

/// Whether the primitive `p` may have a rational root: `false` proves it has none (some prime
/// not dividing `lc(p)` leaves `p` without roots modulo that prime).
pub(crate) fn may_have_rational_root(p: &ZPoly, budget: &Budget) -> Result<bool, BudgetExceeded> {
    let lc = p.lc();
    for q in FILTER_PRIMES {
        if lc.rem_u64(q) == 0 {
            continue;
        }
        // One remainder per coefficient (its limbs), then q evaluations of n word operations.
        let n = p.coeffs().len() as u128;
        budget.charge_words(STAGE, n * u128::from(cost::limbs(p.max_bits() as u64)) + n * u128::from(q))?;
        let c: Vec<u64> = p.coeffs().iter().map(|a| a.rem_u64(q)).collect();
        let has_root = (0..q).any(|x| c.iter().rev().fold(0u64, |acc, &a| (acc * x + a) % q) == 0);
        if !has_root {
            return Ok(false);
        }
    }
    Ok(true)
}

/// If the root in `b` is rational, return it exactly (narrowing `b` on the way).
///
/// Given a primitive square-free `p` and its bracket `b`. The search cuts at lattice points
/// `k / lc(p)` only, halving the number of candidates each step.
pub(crate) fn rational_root_in(p: &ZPoly, b: &mut Bracket, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
    let den = p.lc().abs();
    let dr = Rat::from_int(den.clone());
    loop {
        budget.charge_words(STAGE, 4 * cost::mul(b.lo.bit_len() as u64 + b.hi.bit_len() as u64, den.bit_len() as u64))?;
        let kmin = (&b.lo * &dr).floor() + Int::one();
        let kmax = (&b.hi * &dr).ceil() - Int::one();
        if kmin > kmax {
            return Ok(None);
        }
        let k = (&kmin + &kmax).shr_floor(1);
        let x = Rat::new(k, den.clone());
        if let Some(r) = b.cut(p, x, STAGE, budget)? {
            return Ok(Some(r));
        }
        if kmin == kmax {
            return Ok(None);
        }
    }
}
