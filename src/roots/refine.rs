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
    let w = dyadic_eval_words(p, x.bit_len() as u64);
    if x.is_dyadic() {
        w
    } else {
        2 * w
    }
}

/// [`eval_words`] for a dyadic point of `k` bits (numerator and denominator together).
pub(crate) fn dyadic_eval_words(p: &ZPoly, k: u64) -> u128 {
    let n = p.coeffs().len() as u64;
    let b = p.max_bits() as u64;
    // The accumulator has b + i k bits at step i: on average b + n k / 2.
    let acc = b.saturating_add(n.saturating_mul(k) / 2);
    let per = mul_words(acc, k) + 2 * u128::from(cost::limbs(acc));
    u128::from(n) * per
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

/// `2^(e n) p(m / 2^e)` (`n` the degree), an integer: Horner's rule with shifts.
pub(crate) fn scaled_value(p: &ZPoly, m: &Int, e: usize) -> Int {
    let c = p.coeffs();
    let Some(n) = c.len().checked_sub(1) else { return Int::zero() };
    let mut acc = c[n].clone();
    for i in (0..n).rev() {
        acc *= m;
        if !c[i].is_zero() {
            acc += c[i].shl(e * (n - i));
        }
    }
    acc
}

/// The dyadic number `m / 2^e`.
fn dyadic(m: &Int, e: usize) -> Rat {
    Rat::from_int(m.clone()).mul_pow2(-(e as i64))
}

/// `2^e` times the dyadic `x` (an integer when `e` is large enough), or `None` when `x` is not
/// dyadic.
fn dyadic_exponent(x: &Rat) -> Option<usize> {
    if !x.is_dyadic() {
        return None;
    }
    Some(x.denom().trailing_zeros().unwrap_or(0))
}

/// `ceil(v / 2^e)`.
fn shr_ceil(v: &Int, e: usize) -> Int {
    -((-v).shr_floor(e))
}

/// An enclosure `[lo, hi]` of `2^f p(X)` for the interval `X = [ml / 2^e, mh / 2^e]`
/// (`ml <= mh`): Horner's rule in fixed point with `f` fractional bits, every product rounded
/// outward (floor for the lower end, ceiling for the upper), so the true range of `p` over `X`,
/// times `2^f`, lies within. Integer arithmetic only: the rounding is exact and directed, so the
/// enclosure is rigorous (no floating point).
///
/// The accumulator keeps about `f` bits below the point and the bits of `p(X)` above it,
/// instead of the `n e` bits an exact evaluation grows to.
pub(crate) fn horner_enclosure(p: &ZPoly, ml: &Int, mh: &Int, e: usize, f: usize) -> (Int, Int) {
    let c = p.coeffs();
    let Some(n) = c.len().checked_sub(1) else { return (Int::zero(), Int::zero()) };
    let top = c[n].shl(f);
    let (mut lo, mut hi) = (top.clone(), top);
    let point = ml == mh;
    for i in (0..n).rev() {
        let (a, b) = if point {
            let (x, y) = (&lo * ml, &hi * ml);
            if ml.is_negative() {
                (y, x)
            } else {
                (x, y)
            }
        } else {
            let ps = [&lo * ml, &lo * mh, &hi * ml, &hi * mh];
            let mut mn = ps[0].clone();
            let mut mx = ps[0].clone();
            for q in &ps[1..] {
                if q < &mn {
                    mn = q.clone();
                }
                if q > &mx {
                    mx = q.clone();
                }
            }
            (mn, mx)
        };
        lo = a.shr_floor(e);
        hi = shr_ceil(&b, e);
        if !c[i].is_zero() {
            let ci = c[i].shl(f);
            lo += &ci;
            hi += &ci;
        }
    }
    (lo, hi)
}

/// For `x = m / 2^e` and `cf` the coefficients of `p` times `2^f`: `v` with
/// `|2^f p(x) - v| <= err`, by Horner's rule in fixed point rounding every product down. With
/// `t_i` the exact and `a_i` the computed accumulator, `t_i - a_i = (t_(i+1) - a_(i+1)) x + r`
/// with `0 <= r < 1`, so `|t_0 - a_0| <= sum_(j < n) |x|^j`: at most `n` when `|x| < 1`, and below
/// `2^(t n)` when `|x| < 2^t` (one product per step instead of the two of [`horner_enclosure`]).
pub(crate) fn horner_floor(cf: &[Int], m: &Int, e: usize) -> (Int, Int) {
    let Some(n) = cf.len().checked_sub(1) else { return (Int::zero(), Int::zero()) };
    let mut acc = cf[n].clone();
    for i in (0..n).rev() {
        acc *= m;
        acc = acc.shr_floor(e);
        if !cf[i].is_zero() {
            acc += &cf[i];
        }
    }
    (acc, floor_error(n, m, e))
}

/// The error bound of [`horner_floor`]: `n` for `|x| < 1`, else `2^(t n)` for `|x| < 2^t`.
fn floor_error(n: usize, m: &Int, e: usize) -> Int {
    let t = m.bit_len().saturating_sub(e);
    if t == 0 {
        Int::from(n as u64)
    } else {
        Int::one().shl(t.saturating_mul(n))
    }
}

/// Word operations of one [`horner_enclosure`]: `n` steps of two (four for an interval)
/// products of the accumulator (`p`'s bits, plus `n` times the bits of the point's integer
/// part, plus `f`) by the point's `k` bits, and the shifts and additions of that size.
pub(crate) fn enclosure_words(p: &ZPoly, k: u64, int_bits: u64, f: u64, point: bool) -> u128 {
    enclosure_words_sized(p.coeffs().len() as u64, p.max_bits() as u64, k, int_bits, f, point)
}

/// [`enclosure_words`] from `p`'s number of coefficients `n` and bits `b`.
pub(crate) fn enclosure_words_sized(n: u64, b: u64, k: u64, int_bits: u64, f: u64, point: bool) -> u128 {
    let acc = b.saturating_add(n.saturating_mul(int_bits)).saturating_add(f).saturating_add(64);
    let per = (if point { 2 } else { 4 }) * mul_words(acc, k) + 6 * u128::from(cost::limbs(acc));
    u128::from(n) * per
}

/// `p`'s coefficients times `2^f`, kept between evaluations at the same working precision.
pub(crate) struct Shifted {
    f: usize,
    c: Vec<Int>,
    /// The same in fixed width, with room for the Horner sums (`None` until first needed).
    fx: Option<super::fixed::Fx>,
    /// The least precision to build at (the caller's target, so one build serves a whole run).
    floor: usize,
    /// `p`'s bits (for the charges).
    bits: u64,
    /// The largest integer-part bits of the points to evaluate at (room in `fx` for the growth
    /// of the accumulator by `|x|^n`).
    int_room: usize,
}

impl Shifted {
    pub(crate) fn new(p: &ZPoly) -> Shifted {
        Shifted { f: 0, c: Vec::new(), fx: None, floor: 0, bits: p.max_bits() as u64, int_room: 0 }
    }
    /// Make the coefficients `c_i 2^f` for some `f >= want` (charged first).
    fn ensure(&mut self, p: &ZPoly, want: usize, stage: &'static str, budget: &Budget) -> Result<(), BudgetExceeded> {
        if !self.c.is_empty() && self.f >= want {
            return Ok(());
        }
        let f = want.max(self.f.saturating_mul(2)).max(self.floor);
        let n = p.coeffs().len() as u128;
        let grown = (self.int_room as u64).saturating_mul(n as u64);
        budget.alloc(stage, 2 * n * u128::from(cost::limbs(self.bits.saturating_add(f as u64).saturating_add(64).saturating_add(grown))))?;
        self.c = p.coeffs().iter().map(|x| x.shl(f)).collect();
        let room = 3 + u64::from(usize::BITS - p.coeffs().len().leading_zeros()) + (p.coeffs().len() as u64).saturating_mul(self.int_room as u64);
        self.fx = Some(super::fixed::Fx::from_ints(&self.c, room));
        self.f = f;
        Ok(())
    }
}

/// An approximation `v / 2^f` of `p(x)` whose sign is the exact sign of `p(x)`, at the dyadic
/// `x = m / 2^e`.
///
/// Fixed-point enclosures at `f = e + 64` bits below the point (plus the bits the error can
/// grow by when `|x| > 1`), then twice and four times that, decide the sign when they exclude 0
/// ([`horner_floor`] for `|x| < 1`, [`horner_enclosure`] otherwise); after that (or once `f`
/// would reach the `n e` bits of the exact value) the exact value `2^(e n) p(x)` decides, and is
/// returned with `f = e n`. Each attempt is charged first. `sh` caches `p`'s shifted
/// coefficients between calls.
pub(crate) fn approx_value_at(p: &ZPoly, m: &Int, e: usize, sh: &mut Shifted, stage: &'static str, budget: &Budget) -> Result<(Int, usize), BudgetExceeded> {
    #[cfg(test)]
    EVALS.with(|c| c.set(c.get() + 1));
    let n = p.coeffs().len().saturating_sub(1);
    let k = (m.bit_len() + e) as u64;
    let int_bits = m.bit_len().saturating_sub(e);
    let exact_bits = e.saturating_mul(n);
    // Saturating: absurd sizes go to the exact path, whose charge refuses them.
    let mut f = e.saturating_add(64).saturating_add(n.saturating_mul(int_bits)).saturating_add((usize::BITS - n.leading_zeros()) as usize);
    for _ in 0..3 {
        if f >= exact_bits {
            break;
        }
        if int_bits <= sh.int_room {
            // One-sided fixed point with an a-priori error bound (see `horner_floor`).
            sh.ensure(p, f, stage, budget)?;
            budget.charge_words(stage, enclosure_words_sized(n as u64 + 1, sh.bits, k, int_bits as u64, sh.f as u64, true) / 2)?;
            let (v, err) = match sh.fx.as_ref().and_then(|fx| super::fixed::horner_floor_fixed(fx, m, e)) {
                Some(v) => (v, floor_error(n, m, e)),
                None => horner_floor(&sh.c, m, e),
            };
            #[cfg(test)]
            assert_eq!(v, horner_floor(&sh.c, m, e).0);
            if v.abs() > err {
                return Ok((v, sh.f));
            }
            f = sh.f.saturating_mul(2);
            continue;
        }
        budget.charge_words(stage, enclosure_words_sized(n as u64 + 1, sh.bits, k, int_bits as u64, f as u64, true))?;
        let (lo, hi) = horner_enclosure(p, m, m, e, f);
        if lo.is_positive() || hi.is_negative() {
            return Ok(((&lo + &hi).shr_floor(1), f));
        }
        f = f.saturating_mul(2);
    }
    budget.charge_words(stage, dyadic_eval_words(p, k))?;
    Ok((scaled_value(p, m, e), exact_bits))
}

/// `v1 / 2^f1 - v2 / 2^f2` as `(v, f)`, aligned to the larger `f`.
fn sub_scaled(v1: &Int, f1: usize, v2: &Int, f2: usize) -> (Int, usize) {
    let f = f1.max(f2);
    (v1.shl(f - f1) - v2.shl(f - f2), f)
}

/// Quadratic interval refinement (Abbott, "Quadratic Interval Refinement for Real Roots",
/// 2006; Kerber & Sagraloff 2011) of a bracket with dyadic ends where `p` is non-zero with
/// opposite signs.
///
/// The interval `(A / 2^E, (A + W) / 2^E)` is cut into `N = 2^lg` equal parts; the secant
/// through approximate values at the ends predicts the part holding the root, and the signs at
/// that part's ends check it. On success the interval shrinks by `N` and `N` is squared (the
/// secant's error is quadratic in the width once the interval is small, so the number of steps
/// grows like `log log` of the precision); on failure the signs still keep a smaller interval
/// and `lg` is halved, down to plain bisection (`N = 2`). Every decision is an exact sign (a
/// rigorous fixed-point enclosure that excludes 0, or the exact value); the approximate values
/// only choose where to look.
struct Qir {
    a: Int,
    w: Int,
    e: usize,
    /// `p` at the ends, approximately (exact signs), as `value / 2^f`.
    va: (Int, usize),
    vb: (Int, usize),
    lg: usize,
    sh: Shifted,
}

/// Outcome of [`qir`]: the root exactly, or a narrower bracket `(lo, hi)`.
pub(crate) enum Refined {
    Exact(Rat),
    /// `(lo, hi, sign of p at lo)`.
    Open(Rat, Rat, Sign),
}

/// QIR from `(lo, hi)` (dyadic, `p` non-zero of opposite signs at the ends) down to a width of at
/// most `width`; `None` when the preconditions fail (the caller bisects instead). Each
/// evaluation is charged first.
pub(crate) fn qir(p: &ZPoly, lo: &Rat, hi: &Rat, width: &Rat, stage: &'static str, budget: &Budget) -> Result<Option<Refined>, BudgetExceeded> {
    let (Some(el), Some(eh)) = (dyadic_exponent(lo), dyadic_exponent(hi)) else { return Ok(None) };
    let Some(n) = p.degree() else { return Ok(None) };
    if n == 0 || lo >= hi {
        return Ok(None);
    }
    let e = el.max(eh);
    let a = lo.mul_pow2(e as i64).numer();
    let w = hi.mul_pow2(e as i64).numer() - &a;
    // One working precision for the whole run: 64 bits below the target width.
    let mut sh = Shifted::new(p);
    sh.int_room = a.bit_len().max((&a + &w).bit_len()).saturating_sub(e);
    sh.floor = ((-width.floor_log2_abs().unwrap_or(0)).max(0) as usize).saturating_add(80).min(1 << 24);
    let va = approx_value_at(p, &a, e, &mut sh, stage, budget)?;
    let vb = approx_value_at(p, &(&a + &w), e, &mut sh, stage, budget)?;
    if va.0.is_zero() || vb.0.is_zero() || va.0.sign() == vb.0.sign() {
        return Ok(None);
    }
    let mut q = Qir { a, w, e, va, vb, lg: 2, sh };
    loop {
        let cur = Rat::new(q.w.clone(), Int::one().shl(q.e));
        if &cur <= width {
            let lo = dyadic(&q.a, q.e);
            let hi = dyadic(&(&q.a + &q.w), q.e);
            return Ok(Some(Refined::Open(lo, hi, q.va.0.sign())));
        }
        // No more parts than the target needs: digits are computed only when asked for.
        let need = (&cur / width).floor_log2_abs().unwrap_or(0).max(0) as usize + 1;
        q.lg = q.lg.min(need);
        if let Some(r) = q.step(p, stage, budget)? {
            return Ok(Some(Refined::Exact(r)));
        }
    }
}

impl Qir {
    /// One step; `Some(x)` when `x` turns out to be the root.
    fn step(&mut self, p: &ZPoly, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        let lg = self.lg;
        let big_n = Int::one().shl(lg);
        // The part k in 0..N the secant points into: floor(N va / (va - vb)), in [0, N).
        let (den, fd) = sub_scaled(&self.va.0, self.va.1, &self.vb.0, self.vb.1);
        let num = self.va.0.shl(fd - self.va.1 + lg);
        budget.charge_words(stage, 4 * cost::mul(num.bit_len() as u64, den.bit_len() as u64))?;
        let k = num.div_floor(&den);
        let k = if k.is_negative() { Int::zero() } else if k >= big_n { &big_n - &Int::one() } else { k };
        // Grid at exponent e + lg: x_j = (a N + j w) / 2^(e + lg).
        let e2 = self.e + lg;
        let a2 = self.a.shl(lg);
        let (ka, kb) = (k.clone(), &k + &Int::one());
        let at = |j: &Int| &a2 + &(j * &self.w);
        let v1 = if ka.is_zero() { self.va.clone() } else { approx_value_at(p, &at(&ka), e2, &mut self.sh, stage, budget)? };
        if v1.0.is_zero() {
            return Ok(Some(dyadic(&at(&ka), e2)));
        }
        let v2 = if kb == big_n { self.vb.clone() } else { approx_value_at(p, &at(&kb), e2, &mut self.sh, stage, budget)? };
        if v2.0.is_zero() {
            return Ok(Some(dyadic(&at(&kb), e2)));
        }
        let sa = self.va.0.sign();
        if v1.0.sign() != v2.0.sign() {
            // Success: the root is in part k.
            self.a = at(&ka);
            self.va = v1;
            self.vb = v2;
            self.lg = (2 * lg).min(1 << 20);
        } else if v1.0.sign() == sa {
            // The root is right of part k.
            self.a = at(&kb);
            self.w = &(&big_n - &kb) * &self.w;
            self.va = v2;
            self.lg = (lg / 2).max(1);
        } else {
            // The root is left of part k.
            self.a = a2;
            self.w = &ka * &self.w;
            self.vb = v1;
            self.lg = (lg / 2).max(1);
        }
        self.e = e2;
        // Keep the representation small: common powers of two of a and w out of the exponent.
        let tz = [&self.a, &self.w].iter().filter_map(|x| x.trailing_zeros()).min().unwrap_or(0).min(self.e);
        if tz > 0 {
            self.a = self.a.shr_floor(tz);
            self.w = self.w.shr_floor(tz);
            self.e -= tz;
        }
        Ok(None)
    }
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
        Ok(self.keep_side(x, s))
    }
    /// The half of `(lo, hi)` holding the root, given the sign `s` of `p` at the cut `x`:
    /// `Some(x)` when `s` is zero (`x` is the root).
    fn keep_side(&mut self, x: Rat, s: Sign) -> Option<Rat> {
        if s == Sign::Zero {
            return Some(x);
        }
        if s == self.s_lo {
            self.lo = x;
        } else {
            self.hi = x;
        }
        None
    }
    /// [`Bracket::cut`] at a dyadic `x`, its exact sign from [`approx_value_at`] (charged there).
    fn cut_dyadic(&mut self, p: &ZPoly, x: Rat, sh: &mut Shifted, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        debug_assert!(self.lo < x && x < self.hi);
        let e = dyadic_exponent(&x).expect("a dyadic cut point");
        let (v, _) = approx_value_at(p, &x.numer(), e, sh, stage, budget)?;
        Ok(self.keep_side(x, v.sign()))
    }
    /// Make both ends dyadic by cuts at dyadic points (ends from continued fractions are not):
    /// for a non-dyadic `lo`, cut at a dyadic point in `(lo, lo + w / 2^j]` for `j = 1, 2, 4, ...`
    /// (the width `w` shrinking with each cut that keeps the root left of the point) until the
    /// point lies left of the root, and then likewise for `hi`. A root `eps` right of `lo` costs
    /// about `log2 log2 (w / eps)` evaluations instead of the `log2 (w / eps)` of bisection.
    /// `Some(x)` when a cut point is the root.
    ///
    /// The cut points are dyadic, so their signs come from fixed-point enclosures first
    /// ([`approx_value_at`]: the sign is exact, the exact value is computed only when the
    /// enclosures do not exclude 0), with `p`'s shifted coefficients shared by every cut.
    pub(crate) fn make_dyadic(&mut self, p: &ZPoly, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        if self.lo.is_dyadic() && self.hi.is_dyadic() {
            return Ok(None);
        }
        let mut sh = Shifted::new(p);
        sh.int_room = self.lo.abs().ceil().bit_len().max(self.hi.abs().ceil().bit_len());
        // Both loops end: each cut shrinks the gap to the root's side doubly exponentially, and
        // a point beyond the root (or on it) ends the loop; every cut is charged.
        let mut j: i64 = 1;
        while !self.lo.is_dyadic() {
            let gap = self.width().mul_pow2(-j - 1);
            let k = 1 - gap.floor_log2_abs().expect("non-empty interval");
            let m = Rat::from_int((&self.lo + &gap).mul_pow2(k).ceil()).mul_pow2(-k);
            debug_assert!(self.lo < m && m < self.hi);
            if let Some(r) = self.cut_dyadic(p, m, &mut sh, stage, budget)? {
                return Ok(Some(r));
            }
            j = j.saturating_mul(2).min(1 << 30);
        }
        let mut j: i64 = 1;
        while !self.hi.is_dyadic() {
            let gap = self.width().mul_pow2(-j - 1);
            let k = 1 - gap.floor_log2_abs().expect("non-empty interval");
            let m = Rat::from_int((&self.hi - &gap).mul_pow2(k).floor()).mul_pow2(-k);
            debug_assert!(self.lo < m && m < self.hi);
            if let Some(r) = self.cut_dyadic(p, m, &mut sh, stage, budget)? {
                return Ok(Some(r));
            }
            j = j.saturating_mul(2).min(1 << 30);
        }
        Ok(None)
    }

    /// One bisection step.
    pub(crate) fn bisect(&mut self, p: &ZPoly, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        let m = split_point(&self.lo, &self.hi);
        self.cut(p, m, stage, budget)
    }
    /// Narrow to a width of at most `width`: quadratic interval refinement ([`qir`]) when the
    /// ends are dyadic and not roots, bisection otherwise (a first bisection makes one end
    /// dyadic, and then QIR is tried again). `Some(x)` when `x` turns out to be the root.
    pub(crate) fn refine_to(&mut self, p: &ZPoly, width: &Rat, stage: &'static str, budget: &Budget) -> Result<Option<Rat>, BudgetExceeded> {
        let mut tried = 0;
        while &self.width() > width {
            if tried < 3 {
                tried += 1;
                match qir(p, &self.lo, &self.hi, width, stage, budget)? {
                    Some(Refined::Exact(r)) => return Ok(Some(r)),
                    Some(Refined::Open(lo, hi, s)) => {
                        debug_assert!(s == self.s_lo);
                        self.lo = lo;
                        self.hi = hi;
                        self.s_lo = s;
                        return Ok(None);
                    }
                    None => {}
                }
            }
            if let Some(r) = self.bisect(p, stage, budget)? {
                return Ok(Some(r));
            }
        }
        Ok(None)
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

/// Refine an isolating interval: quadratic interval refinement ([`qir`]) when its ends are
/// dyadic, else exact bisection.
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
    if &iv.width() <= width {
        return Ok(iv.clone());
    }
    // Quadratic interval refinement when the ends are dyadic (as isolation gives them).
    match qir(p, &iv.lo, &iv.hi, width, STAGE, budget)? {
        Some(Refined::Exact(r)) => return Ok(RootInterval { lo: r.clone(), hi: r, multiplicity: iv.multiplicity }),
        Some(Refined::Open(lo, hi, _)) => return Ok(RootInterval { lo, hi, multiplicity: iv.multiplicity }),
        None => {}
    }
    let mut b = Bracket::new(p, iv.lo.clone(), iv.hi.clone(), STAGE, budget)?;
    if let Some(r) = b.refine_to(p, width, STAGE, budget)? {
        return Ok(RootInterval { lo: r.clone(), hi: r, multiplicity: iv.multiplicity });
    }
    Ok(RootInterval { lo: b.lo, hi: b.hi, multiplicity: iv.multiplicity })
}

const FILTER_PRIMES: [u64; 8] = [101, 103, 107, 109, 113, 127, 131, 137];

/// The product of [`FILTER_PRIMES`] (about 2^54.8): one remainder of each coefficient by it
/// serves every prime.
const FILTER_PRODUCT: u64 = {
    let mut m = 1u64;
    let mut i = 0;
    while i < FILTER_PRIMES.len() {
        m *= FILTER_PRIMES[i];
        i += 1;
    }
    m
};

/// Whether `c` (coefficients modulo `Q`, lowest first) has a root modulo `Q`: Horner at every
/// residue at once, one lane per residue (`acc x + a < Q^2 + Q < 2^16` for `Q < 256`, so the
/// lanes are 16-bit and the constant remainder compiles to a vector multiply), instead of
/// `Q` dependent chains of 64-bit remainders (thirty to fifty times slower at degree 50).
fn has_root_mod<const Q: usize>(c: &[u16]) -> bool {
    const { assert!(Q < 256) };
    let mut acc = [0u16; Q];
    let xs: [u16; Q] = std::array::from_fn(|i| i as u16);
    for &a in c.iter().rev() {
        for (v, &x) in acc.iter_mut().zip(xs.iter()) {
            *v = (*v * x + a) % (Q as u16);
        }
    }
    acc.contains(&0)
}

/// Whether the primitive `p` may have a rational root: `false` proves it has none (some prime
/// not dividing `lc(p)` leaves `p` without roots modulo that prime).
pub(crate) fn may_have_rational_root(p: &ZPoly, budget: &Budget) -> Result<bool, BudgetExceeded> {
    // One remainder per coefficient (its limbs), then per prime q evaluations of n operations.
    let n = p.coeffs().len() as u128;
    budget.charge_words(STAGE, n * u128::from(cost::limbs(p.max_bits() as u64)))?;
    let residues: Vec<u64> = p.coeffs().iter().map(|a| a.rem_u64(FILTER_PRODUCT)).collect();
    let lc = p.lc().rem_u64(FILTER_PRODUCT);
    let mut c: Vec<u16> = Vec::with_capacity(residues.len());
    for q in FILTER_PRIMES {
        if lc % q == 0 {
            continue;
        }
        budget.charge_words(STAGE, n + n * u128::from(q))?;
        c.clear();
        c.extend(residues.iter().map(|&r| (r % q) as u16));
        let has_root = match q {
            101 => has_root_mod::<101>(&c),
            103 => has_root_mod::<103>(&c),
            107 => has_root_mod::<107>(&c),
            109 => has_root_mod::<109>(&c),
            113 => has_root_mod::<113>(&c),
            127 => has_root_mod::<127>(&c),
            131 => has_root_mod::<131>(&c),
            _ => has_root_mod::<137>(&c),
        };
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

#[cfg(test)]
thread_local! {
    static EVALS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random stream (a 64-bit LCG, its low bits dropped).
    fn lcg(mut st: u64) -> impl FnMut() -> u64 {
        move || {
            st = st.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            st >> 7
        }
    }

    /// The machine-word Horner of `fixed` computes exactly the integer of [`horner_floor`].
    #[test]
    fn fixed_horner_matches() {
        let mut next = lcg(99u64);
        for case in 0..300 {
            let n = 1 + (next() % 30) as usize;
            let c: Vec<Int> = (0..=n).map(|_| Int::from((next() % 2001) as i64 - 1000).shl((next() % 100) as usize)).collect();
            let p = ZPoly::new(c);
            if p.degree().is_none() {
                continue;
            }
            let e = 1 + (next() % 300) as usize;
            let mut m = Int::from(next() as i64).shl(e).shr_floor(63);
            if next() % 2 == 0 {
                m = -m;
            }
            if next() % 3 == 0 {
                m = m.shl(1 + (next() % 3) as usize);
            }
            let mut sh = Shifted::new(&p);
            sh.int_room = 4;
            if m.bit_len() > e + sh.int_room {
                continue;
            }
            sh.ensure(&p, e + 64 + (next() % 200) as usize, STAGE, &Budget::unlimited()).unwrap();
            let want = horner_floor(&sh.c, &m, e).0;
            let got = crate::roots::fixed::horner_floor_fixed(sh.fx.as_ref().unwrap(), &m, e);
            assert!(got.is_none() || got == Some(want), "case {case}");
        }
    }

    /// The vectorised filter answers exactly as Horner over the integers modulo each prime
    /// (negative and huge coefficients, leading coefficients divisible by some primes), and
    /// never rules out a polynomial that has a rational root.
    #[test]
    fn rational_root_filter_matches_integer_evaluation() {
        let mut next = lcg(7u64);
        let naive = |p: &ZPoly| -> bool {
            FILTER_PRIMES.iter().all(|&q| p.lc().rem_u64(q) == 0 || (0..q).any(|x| p.coeffs().iter().rev().fold(Int::zero(), |acc, a| &acc * &Int::from(x) + a).rem_u64(q) == 0))
        };
        for case in 0..400 {
            let n = 1 + (next() % 12) as usize;
            let mut c: Vec<Int> = (0..=n).map(|_| Int::from((next() % 2001) as i64 - 1000).shl((next() % 90) as usize)).collect();
            if case % 5 == 0 {
                // lc divisible by some filter primes
                c[n] = Int::from(101 * 127) * Int::from(1 + (next() % 5) as i64);
            }
            if c[n].is_zero() {
                c[n] = Int::one();
            }
            let p = ZPoly::new(c);
            assert_eq!(may_have_rational_root(&p, &Budget::unlimited()).unwrap(), naive(&p), "case {case}: {p:?}");
        }
        // (3x - 2)(x^2 + 1) and (x + 5)(7x^3 - 2): a rational root is never ruled out
        for c in [vec![-2, 3, -2, 3], vec![-10, -2, 0, 35, 7]] {
            let p = ZPoly::new(c.into_iter().map(Int::from).collect());
            assert!(may_have_rational_root(&p, &Budget::unlimited()).unwrap());
        }
    }

    #[test]
    fn qir_counts() {
        // T_60
        let (mut a, mut b) = (vec![Int::one()], vec![Int::zero(), Int::one()]);
        for _ in 0..59 {
            let mut c = vec![Int::zero(); b.len() + 1];
            for (i, x) in b.iter().enumerate() {
                c[i + 1] += x.shl(1);
            }
            for (i, x) in a.iter().enumerate() {
                c[i] -= x;
            }
            a = b;
            b = c;
        }
        let p = ZPoly::new(b);
        let bud = Budget::unlimited();
        let iso = crate::roots::isolate_zpoly(&p, &bud).unwrap();
        let width = Rat::new(Int::one(), Int::from(10u32).pow(22));
        let t = std::time::Instant::now();
        let mut tot = 0;
        for r in &iso {
            EVALS.with(|c| c.set(0));
            let out = refine(&p, r, &width, &bud).unwrap();
            tot += EVALS.with(|c| c.get());
            assert!(out.width() <= width);
        }
        eprintln!("{:?} {tot} evals", t.elapsed());
    }
}
