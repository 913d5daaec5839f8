//! Arbitrary-precision integers.
//!
//! `Int` is a thin newtype over the big-integer crate's signed integer, so that no module
//! outside `arith` names that crate. Small values are stored inline (no allocation).

use dashu_int::ops::{DivRem, Gcd, SquareRootRem};
use dashu_int::IBig;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::Sign;

/// An arbitrary-precision signed integer.
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Int(pub(crate) IBig);

impl Int {
    pub fn zero() -> Int {
        Int(IBig::ZERO)
    }
    pub fn one() -> Int {
        Int(IBig::ONE)
    }
    pub fn is_zero(&self) -> bool {
        self.0 == IBig::ZERO
    }
    pub fn is_one(&self) -> bool {
        self.0 == IBig::ONE
    }
    pub fn is_negative(&self) -> bool {
        self.0 < IBig::ZERO
    }
    pub fn is_positive(&self) -> bool {
        self.0 > IBig::ZERO
    }
    pub fn sign(&self) -> Sign {
        match self.0.cmp(&IBig::ZERO) {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }
    pub fn abs(&self) -> Int {
        if self.is_negative() {
            Int(-&self.0)
        } else {
            self.clone()
        }
    }
    /// `self^e`.
    pub fn pow(&self, e: u32) -> Int {
        Int(self.0.pow(e as usize))
    }
    /// The non-negative greatest common divisor (`gcd(0, 0) = 0`).
    pub fn gcd(&self, other: &Int) -> Int {
        // dashu panics on gcd(0, 0); the contract here is gcd(0, b) = |b|.
        if self.is_zero() {
            return other.abs();
        }
        if other.is_zero() {
            return self.abs();
        }
        Int(IBig::from((&self.0).gcd(&other.0)))
    }
    /// The non-negative least common multiple.
    pub fn lcm(&self, other: &Int) -> Int {
        if self.is_zero() || other.is_zero() {
            return Int::zero();
        }
        let g = self.gcd(other);
        (self.abs().div_exact(&g)) * other.abs()
    }
    /// Exact division: `self / d` where `d` divides `self` (checked in debug builds).
    pub fn div_exact(&self, d: &Int) -> Int {
        let (q, r) = (&self.0).div_rem(&d.0);
        debug_assert!(r == IBig::ZERO, "invariant: div_exact with a non-divisor");
        Int(q)
    }
    /// Truncating division with remainder (`r` has the sign of `self`). `d` must be non-zero.
    pub fn div_rem(&self, d: &Int) -> (Int, Int) {
        let (q, r) = (&self.0).div_rem(&d.0);
        (Int(q), Int(r))
    }
    /// `floor(self / d)`, `d` non-zero.
    pub fn div_floor(&self, d: &Int) -> Int {
        let (q, r) = self.div_rem(d);
        if !r.is_zero() && (r.is_negative() != d.is_negative()) {
            q - Int::one()
        } else {
            q
        }
    }
    /// Whether `d` divides `self` (`d` non-zero).
    pub fn divisible_by(&self, d: &Int) -> bool {
        let (_, r) = (&self.0).div_rem(&d.0);
        r == IBig::ZERO
    }
    /// Number of bits of `|self|` (0 for 0).
    pub fn bit_len(&self) -> usize {
        ibig_bits(&self.0)
    }
    /// `self * 2^k`.
    pub fn shl(&self, k: usize) -> Int {
        Int(&self.0 << k)
    }
    /// `floor(self / 2^k)`.
    pub fn shr_floor(&self, k: usize) -> Int {
        Int(&self.0 >> k)
    }
    /// Number of trailing zero bits (`None` for 0).
    pub fn trailing_zeros(&self) -> Option<usize> {
        self.0.trailing_zeros()
    }
    pub fn is_even(&self) -> bool {
        use dashu_int::ops::BitTest;
        !self.0.unsigned_abs_ref().bit(0)
    }
    /// `floor(sqrt(self))` for `self >= 0`; `None` for negative input.
    pub fn sqrt_floor(&self) -> Option<Int> {
        if self.is_negative() {
            return None;
        }
        let (s, _) = self.0.unsigned_abs_ref().sqrt_rem();
        Some(Int(IBig::from(s)))
    }
    /// The exact square root if `self` is a perfect square.
    pub fn exact_sqrt(&self) -> Option<Int> {
        if self.is_negative() {
            return None;
        }
        let (s, r) = self.0.unsigned_abs_ref().sqrt_rem();
        if r.is_zero() {
            Some(Int(IBig::from(s)))
        } else {
            None
        }
    }
    /// The residue of `self` modulo `m`, in `0..m`.
    ///
    /// Given `m > 0`. Reads the magnitude's words directly (no allocation); used by modular
    /// algorithms (gcd over small primes).
    pub fn rem_u64(&self, m: u64) -> u64 {
        debug_assert!(m > 0, "invariant: rem_u64 by zero");
        let (sign, words) = self.0.as_sign_words();
        let bits = 8 * std::mem::size_of::<dashu_int::Word>() as u32;
        let m128 = m as u128;
        let mut r: u128 = 0;
        for &w in words.iter().rev() {
            r = ((r << bits) | w as u128) % m128;
        }
        let r = r as u64;
        if sign == dashu_int::Sign::Negative && r != 0 {
            m - r
        } else {
            r
        }
    }
    /// Whether `|self|` is a power of two (`1, 2, 4, ...`; false for 0).
    pub fn is_power_of_two_abs(&self) -> bool {
        match self.trailing_zeros() {
            Some(tz) => tz + 1 == self.bit_len(),
            None => false,
        }
    }
    pub fn to_i64(&self) -> Option<i64> {
        i64::try_from(&self.0).ok()
    }
    /// An approximation for display only (may be infinite for huge values).
    pub fn to_f64_approx(&self) -> f64 {
        self.0.to_f64().value()
    }
    /// Parse an optionally signed decimal integer (`"-123"`). Returns `None` on anything else.
    pub fn parse_decimal(s: &str) -> Option<Int> {
        let t = s.strip_prefix('+').unwrap_or(s);
        let digits = t.strip_prefix('-').unwrap_or(t);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        IBig::from_str_radix(t, 10).ok().map(Int)
    }
    /// `n!` style helper: the product `lo * (lo+1) * ... * hi` (1 when `lo > hi`).
    pub fn range_product(lo: u64, hi: u64) -> Int {
        let mut p = Int::one();
        let mut k = lo;
        while k <= hi {
            p *= &Int::from(k);
            k += 1;
        }
        p
    }
}

/// Number of bits of `|x|` (0 for 0), read from the magnitude's words (no copy: this is on
/// the path of every cost estimate).
pub(crate) fn ibig_bits(x: &IBig) -> usize {
    let (_, words) = x.as_sign_words();
    match words.last() {
        None => 0,
        Some(&top) => {
            let bits = 8 * std::mem::size_of::<dashu_int::Word>();
            (words.len() - 1) * bits + (bits - top.leading_zeros() as usize)
        }
    }
}

trait UnsignedAbsRef {
    fn unsigned_abs_ref(&self) -> dashu_int::UBig;
}
impl UnsignedAbsRef for IBig {
    fn unsigned_abs_ref(&self) -> dashu_int::UBig {
        use dashu_int::ops::UnsignedAbs;
        self.clone().unsigned_abs()
    }
}

macro_rules! int_from {
    ($($t:ty),*) => {$(
        impl From<$t> for Int { fn from(v: $t) -> Int { Int(IBig::from(v)) } }
    )*};
}
int_from!(i8, i16, i32, i64, i128, u8, u16, u32, u64, u128, usize, isize);

impl fmt::Display for Int {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}
impl fmt::Debug for Int {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.0, f)
    }
}

macro_rules! int_binop {
    ($tr:ident, $m:ident, $atr:ident, $am:ident) => {
        impl $tr<Int> for Int { type Output = Int; fn $m(self, o: Int) -> Int { Int(self.0.$m(o.0)) } }
        impl $tr<&Int> for Int { type Output = Int; fn $m(self, o: &Int) -> Int { Int(self.0.$m(&o.0)) } }
        impl $tr<Int> for &Int { type Output = Int; fn $m(self, o: Int) -> Int { Int((&self.0).$m(o.0)) } }
        impl $tr<&Int> for &Int { type Output = Int; fn $m(self, o: &Int) -> Int { Int((&self.0).$m(&o.0)) } }
        impl $atr<&Int> for Int { fn $am(&mut self, o: &Int) { self.0.$am(&o.0) } }
        impl $atr<Int> for Int { fn $am(&mut self, o: Int) { self.0.$am(o.0) } }
    };
}
int_binop!(Add, add, AddAssign, add_assign);
int_binop!(Sub, sub, SubAssign, sub_assign);
int_binop!(Mul, mul, MulAssign, mul_assign);

impl Neg for Int {
    type Output = Int;
    fn neg(self) -> Int {
        Int(-self.0)
    }
}
impl Neg for &Int {
    type Output = Int;
    fn neg(self) -> Int {
        Int(-&self.0)
    }
}
