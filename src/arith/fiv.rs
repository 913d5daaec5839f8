//! Outward-rounded intervals of `f64`: a fast filter in front of exact interval arithmetic.
//!
//! Every operation rounds to nearest and then steps one unit in the last place outward
//! (`next_down` of a rounded-to-nearest result is at most the exact value, `next_up` at
//! least), so the interval always contains the exact result of the same operations on the
//! exact operands. Rationals enter rounded outward and checked exactly (the `f64` is turned
//! back into a dyadic rational and compared), so no conversion error is assumed away. An
//! overflow or a NaN makes the interval unusable ([`FIv::sign`] then says nothing); callers
//! fall back to exact arithmetic. Only a sign the interval certifies (it excludes 0) is ever
//! used, which is the house rule: floats may skip exact work when a sign is certain.

use super::{Int, Rat, Sign};

/// The next `f64` above `x` (for finite `x`; infinities and NaN are returned unchanged).
fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    if x == 0.0 {
        return f64::from_bits(1);
    }
    let b = x.to_bits();
    f64::from_bits(if x > 0.0 { b + 1 } else { b - 1 })
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// The exact rational value of a finite `f64`.
pub fn rat_of(x: f64) -> Rat {
    let bits = x.to_bits();
    let neg = bits >> 63 == 1;
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if exp == 0 { (frac, -1074) } else { (frac | (1u64 << 52), exp - 1075) };
    let r = Rat::from_int(Int::from(m)).mul_pow2(e);
    if neg {
        -r
    } else {
        r
    }
}

/// `f <= n / d` for a finite `f` and `d > 0`, exactly, in integers: with `f = m 2^e`,
/// `m 2^e d <= n` (no rational is normalised, so no gcd is taken).
fn f64_le_frac(f: f64, n: &Int, d: &Int) -> bool {
    let bits = f.to_bits();
    let neg = bits >> 63 == 1;
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1u64 << 52) - 1);
    let (m, e) = if exp == 0 { (frac, -1074) } else { (frac | (1u64 << 52), exp - 1075) };
    let mut lhs = &Int::from(m) * d;
    if neg {
        lhs = -lhs;
    }
    if e >= 0 {
        lhs.shl(e as usize) <= *n
    } else {
        lhs <= n.shl((-e) as usize)
    }
}

/// The largest `f64` found at most `x` (within a few units of it), or `None` when `x` is out
/// of `f64`'s range.
pub fn rat_down(x: &Rat) -> Option<f64> {
    let (n, d) = (x.numer(), x.denom());
    // Numerator and denominator exact in f64: IEEE division rounds the quotient to nearest, so
    // one step down is below x (no library rounding is trusted, no exact check needed).
    if let (Some(a), Some(b)) = (n.to_i64(), d.to_i64()) {
        const EXACT: i64 = 1 << 53;
        if a.unsigned_abs() <= EXACT as u64 && b <= EXACT {
            let q = a as f64 / b as f64;
            return Some(if b == 1 { q } else { next_down(q) });
        }
    }
    let mut f = x.to_f64_approx();
    for _ in 0..4 {
        if !f.is_finite() {
            return None;
        }
        if f64_le_frac(f, &n, &d) {
            return Some(f);
        }
        f = next_down(f);
    }
    None
}

/// The smallest `f64` found at least `x`, or `None` out of range.
pub fn rat_up(x: &Rat) -> Option<f64> {
    rat_down(&-x).map(|f| -f)
}

/// A closed interval `[lo, hi]` of `f64`, outward rounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FIv {
    pub lo: f64,
    pub hi: f64,
}

impl FIv {
    /// The point interval `[x, x]` of an exact `f64`.
    pub fn exact(x: f64) -> FIv {
        FIv { lo: x, hi: x }
    }
    /// An enclosure of the rational `[lo, hi]`; `None` out of range.
    pub fn of(lo: &Rat, hi: &Rat) -> Option<FIv> {
        Some(FIv { lo: rat_down(lo)?, hi: rat_up(hi)? })
    }
    /// An enclosure of the rational `x`.
    pub fn of_rat(x: &Rat) -> Option<FIv> {
        FIv::of(x, x)
    }
}

impl std::ops::Add for FIv {
    type Output = FIv;
    fn add(self, o: FIv) -> FIv {
        FIv { lo: next_down(self.lo + o.lo), hi: next_up(self.hi + o.hi) }
    }
}

impl std::ops::Mul for FIv {
    type Output = FIv;
    fn mul(self, o: FIv) -> FIv {
        let c = [self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi];
        if c.iter().any(|x| x.is_nan()) {
            return FIv { lo: f64::NAN, hi: f64::NAN };
        }
        // No NaN is left, so plain comparisons are min and max (`f64::min` / `max` carry NaN
        // rules that wasm32 pays for with a libm call each).
        let lo = c.iter().copied().fold(f64::INFINITY, |a, b| if b < a { b } else { a });
        let hi = c.iter().copied().fold(f64::NEG_INFINITY, |a, b| if b > a { b } else { a });
        // Always widened, zeros too: a product that underflowed to 0 may be a tiny nonzero.
        FIv { lo: next_down(lo), hi: next_up(hi) }
    }
}

impl FIv {
    /// An enclosure of `a / b` for integers exactly representable (`a, b < 2^53`, `b > 0`):
    /// the quotient rounded to nearest, one unit outward each way.
    pub fn ratio(a: u64, b: u64) -> FIv {
        debug_assert!(a < 1 << 53 && b < 1 << 53 && b > 0);
        let q = a as f64 / b as f64;
        if a % b == 0 {
            FIv::exact(q)
        } else {
            FIv { lo: next_down(q), hi: next_up(q) }
        }
    }
    /// `self * k` for an `f64` `k >= 1` that is exact (an integer below `2^53`, say): two
    /// products rounded outward instead of four; `k = 1` is exact.
    pub fn scale_exact(self, k: f64) -> FIv {
        debug_assert!(k >= 1.0);
        if k == 1.0 {
            return self;
        }
        FIv { lo: next_down(self.lo * k), hi: next_up(self.hi * k) }
    }
    /// Whether both ends are finite numbers.
    pub fn is_finite(self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }
    /// `self^e` by repeated multiplication (an even power of an interval around 0 starts at 0).
    pub fn pow(self, e: u32) -> FIv {
        let mut acc = FIv::exact(1.0);
        for _ in 0..e {
            acc = acc * self;
        }
        if e % 2 == 0 && acc.lo < 0.0 {
            acc.lo = 0.0;
        }
        acc
    }
    /// The sign of every point of the interval, when it has one and is not 0 (`None` for an
    /// interval containing 0, or one spoiled by an overflow).
    pub fn sign(self) -> Option<Sign> {
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return None;
        }
        if self.lo > 0.0 {
            Some(Sign::Positive)
        } else if self.hi < 0.0 {
            Some(Sign::Negative)
        } else {
            None
        }
    }
    /// Whether the interval is wide compared with what rounding can have added to it, for a
    /// sum of terms of magnitudes summing to `mag` (so an exact rational evaluation over the
    /// same enclosures would not be much narrower). A speed heuristic only.
    pub fn is_wide_against(self, mag: f64) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && mag.is_finite() && (self.hi - self.lo) > 1e-9 * mag
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_outward_and_exact_checked() {
        for (n, d) in [(1, 3), (-1, 3), (2, 7), (-5, 11), (1, 1 << 40), (123456789, 1000), (0, 1), (7, 1)] {
            let x = Rat::frac(n, d);
            let lo = rat_down(&x).expect("in range");
            let hi = rat_up(&x).expect("in range");
            assert!(rat_of(lo) <= x && x <= rat_of(hi), "{x}: [{lo}, {hi}]");
            assert!(hi - lo <= 4.0 * f64::EPSILON * x.to_f64_approx().abs().max(f64::MIN_POSITIVE));
        }
        // The integer comparison against the rational one.
        for (n, d) in [(1, 3), (-1, 3), (0, 5), (-7, 1), (1, 1 << 50), (3, 1 << 62)] {
            let x = Rat::frac(n, d);
            for f in [x.to_f64_approx(), next_up(x.to_f64_approx()), next_down(x.to_f64_approx()), 0.0, -0.0, f64::from_bits(1)] {
                assert_eq!(f64_le_frac(f, &x.numer(), &x.denom()), rat_of(f) <= x, "{f} <= {x}");
            }
        }
        // Out of range: none.
        let huge = Rat::from_int(Int::from(2u32).pow(2000));
        assert!(rat_down(&huge).is_none());
        // Tiny: 0 below, the smallest subnormal above.
        let tiny = Rat::from_int(Int::one()).mul_pow2(-2000);
        assert_eq!(rat_down(&tiny), Some(0.0));
        assert_eq!(rat_up(&tiny), Some(f64::from_bits(1)));
    }

    #[test]
    fn operations_enclose_the_exact_results() {
        // (1/3 + 1/7) * (2/3)^3 against the exact value.
        let a = FIv::of_rat(&Rat::frac(1, 3)).unwrap();
        let b = FIv::of_rat(&Rat::frac(1, 7)).unwrap();
        let c = FIv::of_rat(&Rat::frac(2, 3)).unwrap();
        let v = (a + b) * c.pow(3);
        let exact = (Rat::frac(1, 3) + Rat::frac(1, 7)) * Rat::frac(8, 27);
        assert!(rat_of(v.lo) <= exact && exact <= rat_of(v.hi));
        assert_eq!(v.sign(), Some(Sign::Positive));
        // Around 0: no sign.
        let z = FIv::of(&Rat::frac(-1, 1000), &Rat::frac(1, 1000)).unwrap();
        assert_eq!(z.sign(), None);
        assert!(z.pow(2).lo == 0.0);
        // An underflow to 0 is not an exact 0.
        let t = FIv::exact(1e-200) * FIv::exact(1e-200);
        assert!(t.lo < 0.0 && t.hi > 0.0 && t.sign().is_none());
        // An overflow spoils the interval.
        let big = FIv::exact(1e300);
        assert_eq!((big * big).sign(), None);
    }
}
