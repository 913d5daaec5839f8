//! Arbitrary-precision rationals in lowest terms with a positive denominator.

use dashu_int::{IBig, UBig};
use dashu_ratio::RBig;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::{Int, Sign};

/// A rational number, always in canonical form (`gcd(num, den) = 1`, `den > 0`).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Rat(pub(crate) RBig);

/// Why a string is not an exact number.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RatParseError {
    Empty,
    Malformed,
    ZeroDenominator,
    TooLong { digits: usize, limit: usize },
}

impl fmt::Display for RatParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RatParseError::Empty => write!(f, "empty number"),
            RatParseError::Malformed => {
                write!(f, "not an exact number (write an integer, a decimal like 0.75, or a fraction like 51/16)")
            }
            RatParseError::ZeroDenominator => write!(f, "fraction with zero denominator"),
            RatParseError::TooLong { digits, limit } => {
                write!(f, "number has {digits} digits, more than the limit of {limit}")
            }
        }
    }
}

impl Rat {
    /// Longest number accepted from user text, in digits.
    pub const MAX_DIGITS: usize = 10_000;

    pub fn zero() -> Rat {
        Rat(RBig::ZERO)
    }
    pub fn one() -> Rat {
        Rat(RBig::ONE)
    }
    /// `n / d`; `None` when `d = 0`.
    pub fn try_new(n: Int, d: Int) -> Option<Rat> {
        if d.is_zero() {
            None
        } else {
            Some(Rat(RBig::from_parts_signed(n.0, d.0)))
        }
    }
    /// `n / d` for `d != 0` (a zero `d` is a caller bug).
    pub fn new(n: Int, d: Int) -> Rat {
        Rat::try_new(n, d).expect("invariant: rational with zero denominator")
    }
    pub fn from_int(n: Int) -> Rat {
        Rat(RBig::from(n.0))
    }
    pub fn from_i64(n: i64) -> Rat {
        Rat(RBig::from(n))
    }
    /// `n / d` from machine integers, `d != 0`.
    pub fn frac(n: i64, d: i64) -> Rat {
        Rat::new(Int::from(n), Int::from(d))
    }
    pub fn numer(&self) -> Int {
        Int(self.0.numerator().clone())
    }
    pub fn denom(&self) -> Int {
        Int(IBig::from(self.0.denominator().clone()))
    }
    pub fn is_zero(&self) -> bool {
        self.0 == RBig::ZERO
    }
    pub fn is_one(&self) -> bool {
        self.0 == RBig::ONE
    }
    pub fn is_integer(&self) -> bool {
        self.0.denominator().is_one()
    }
    pub fn is_negative(&self) -> bool {
        self.0 < RBig::ZERO
    }
    pub fn is_positive(&self) -> bool {
        self.0 > RBig::ZERO
    }
    pub fn sign(&self) -> Sign {
        match self.0.cmp(&RBig::ZERO) {
            Ordering::Less => Sign::Negative,
            Ordering::Equal => Sign::Zero,
            Ordering::Greater => Sign::Positive,
        }
    }
    pub fn abs(&self) -> Rat {
        if self.is_negative() {
            -self
        } else {
            self.clone()
        }
    }
    /// `1 / self`, `None` for 0.
    pub fn recip(&self) -> Option<Rat> {
        if self.is_zero() {
            None
        } else {
            Some(Rat::one() / self)
        }
    }
    /// `self^e` for any integer `e` (`None` for `0^e`, `e < 0`).
    pub fn pow(&self, e: i32) -> Option<Rat> {
        if e >= 0 {
            Some(self.pow_u(e as u32))
        } else {
            self.recip().map(|r| r.pow_u(e.unsigned_abs()))
        }
    }
    /// `self^e`.
    pub fn pow_u(&self, e: u32) -> Rat {
        let (n, d) = (self.0.numerator(), self.0.denominator());
        Rat(RBig::from_parts(n.pow(e as usize), d.pow(e as usize)))
    }
    pub fn floor(&self) -> Int {
        Int(self.0.floor())
    }
    pub fn ceil(&self) -> Int {
        Int(self.0.ceil())
    }
    /// `self * 2^k` (k may be negative).
    pub fn mul_pow2(&self, k: i64) -> Rat {
        let (n, d) = (self.0.numerator().clone(), self.0.denominator().clone());
        if k >= 0 {
            Rat(RBig::from_parts(n << (k as usize), d))
        } else {
            Rat(RBig::from_parts(n, d << (k.unsigned_abs() as usize)))
        }
    }
    /// Whether the denominator is a power of two (integers included).
    pub fn is_dyadic(&self) -> bool {
        use dashu_int::ops::PowerOfTwo;
        self.0.denominator().is_power_of_two()
    }
    /// `max(bits(numerator), bits(denominator))`: a size measure for cost accounting.
    pub fn bit_len(&self) -> usize {
        use dashu_int::ops::BitTest;
        super::int::ibig_bits(self.0.numerator()).max(self.0.denominator().bit_len())
    }
    /// `floor(log2 |self|)` for non-zero `self` (`None` for 0): `2^k <= |self| < 2^(k+1)`.
    pub fn floor_log2_abs(&self) -> Option<i64> {
        use dashu_int::ops::BitTest;
        if self.is_zero() {
            return None;
        }
        let nb = super::int::ibig_bits(self.0.numerator()) as i64;
        let db = self.0.denominator().bit_len() as i64;
        // 2^(nb-1) <= |n| < 2^nb and 2^(db-1) <= d < 2^db, so k is nb-db or nb-db-1.
        let k = nb - db;
        let a = self.abs();
        Some(if a >= Rat::one().mul_pow2(k) { k } else { k - 1 })
    }
    /// The midpoint `(a + b) / 2`.
    pub fn midpoint(a: &Rat, b: &Rat) -> Rat {
        (a + b).mul_pow2(-1)
    }
    /// The simplest rational (smallest denominator, then smallest absolute numerator) in the
    /// open interval `(lo, hi)`; requires `lo < hi`.
    pub fn simplest_between(lo: &Rat, hi: &Rat) -> Rat {
        debug_assert!(lo < hi);
        // dashu 0.6 answers 0 for (lo, 0) with lo < 0, although 0 is outside the open interval;
        // reflect that case onto (0, -lo), which it handles.
        if hi.is_zero() {
            return -Rat(RBig::simplest_in(RBig::ZERO, -lo.0.clone()));
        }
        Rat(RBig::simplest_in(lo.0.clone(), hi.0.clone()))
    }
    /// The simplest rational in the closed interval `[lo, hi]`.
    pub fn simplest_in_closed(lo: &Rat, hi: &Rat) -> Rat {
        if lo == hi {
            return lo.clone();
        }
        // An integer endpoint may be simpler than anything strictly inside.
        let inner = Rat::simplest_between(lo, hi);
        let mut best = inner;
        for e in [lo, hi] {
            if e.is_integer() && (!best.is_integer() || e.abs() < best.abs()) {
                best = e.clone();
            }
        }
        best
    }
    /// Parse an exact number: `3`, `-2`, `+7`, `0.75`, `-.5`, `51/16`, `-3/4`, `1.5/2`.
    ///
    /// # Errors
    /// Malformed text, a zero denominator, or more than [`Rat::MAX_DIGITS`] digits.
    pub fn parse(s: &str) -> Result<Rat, RatParseError> {
        Rat::parse_with_limit(s, Rat::MAX_DIGITS)
    }

    /// [`Rat::parse`] with at most `limit` digits instead of [`Rat::MAX_DIGITS`] (numbers that
    /// a computation built from user numbers, read back: a trajectory's coefficients).
    ///
    /// # Errors
    /// As [`Rat::parse`], with `limit`.
    pub fn parse_with_limit(s: &str, limit: usize) -> Result<Rat, RatParseError> {
        let s = s.trim();
        if s.is_empty() {
            return Err(RatParseError::Empty);
        }
        let digits = s.bytes().filter(|b| b.is_ascii_digit()).count();
        if digits > limit {
            return Err(RatParseError::TooLong { digits, limit });
        }
        if let Some((a, b)) = s.split_once('/') {
            let n = Rat::parse_decimal(a.trim())?;
            let d = Rat::parse_decimal(b.trim())?;
            if b.trim().starts_with(['-', '+']) {
                return Err(RatParseError::Malformed);
            }
            if d.is_zero() {
                return Err(RatParseError::ZeroDenominator);
            }
            Ok(n / d)
        } else {
            Rat::parse_decimal(s)
        }
    }

    fn parse_decimal(s: &str) -> Result<Rat, RatParseError> {
        let (neg, body) = match s.as_bytes().first() {
            Some(b'-') => (true, &s[1..]),
            Some(b'+') => (false, &s[1..]),
            _ => (false, s),
        };
        let (ip, fp) = match body.split_once('.') {
            Some((i, f)) => (i, f),
            None => (body, ""),
        };
        if ip.is_empty() && fp.is_empty() {
            return Err(RatParseError::Malformed);
        }
        if !ip.bytes().all(|b| b.is_ascii_digit()) || !fp.bytes().all(|b| b.is_ascii_digit()) {
            return Err(RatParseError::Malformed);
        }
        // Most literals are short integers: read them in a machine word (18 digits < 2^63).
        if fp.is_empty() && ip.len() <= 18 {
            let v = ip.bytes().fold(0i64, |v, b| v * 10 + i64::from(b - b'0'));
            return Ok(Rat::from_int(Int::from(if neg { -v } else { v })));
        }
        let mut all = String::with_capacity(ip.len() + fp.len());
        all.push_str(ip);
        all.push_str(fp);
        let n = if all.is_empty() { IBig::ZERO } else { IBig::from_str_radix(&all, 10).map_err(|_| RatParseError::Malformed)? };
        let d = UBig::from(10u8).pow(fp.len());
        let r = Rat(RBig::from_parts(n, d));
        Ok(if neg { -r } else { r })
    }
    /// A display-only approximation.
    pub fn to_f64_approx(&self) -> f64 {
        self.0.to_f64().value()
    }
    /// The decimal expansion rounded to `digits` digits after the point (half away from zero),
    /// without trailing zeros. Exact when the expansion terminates within `digits`.
    pub fn to_decimal(&self, digits: usize) -> String {
        if self.is_integer() {
            // Exact, with no point: nothing to round.
            return self.numer().to_string();
        }
        let scale = Int::from(10u32).pow(digits as u32);
        let x = self * &Rat::from_int(scale.clone());
        // round half away from zero
        let half = Rat::frac(1, 2);
        let r = if x.is_negative() { -((-&x) + &half).floor() } else { (&x + &half).floor() };
        let neg = r.is_negative();
        let mut s = r.abs().to_string();
        if digits > 0 {
            if s.len() <= digits {
                s = format!("{}{}", "0".repeat(digits + 1 - s.len()), s);
            }
            let (i, f) = s.split_at(s.len() - digits);
            let f = f.trim_end_matches('0');
            s = if f.is_empty() { i.to_string() } else { format!("{i}.{f}") };
        }
        if neg && s.chars().any(|c| c != '0' && c != '.') {
            format!("-{s}")
        } else {
            s
        }
    }
}

impl From<Int> for Rat {
    fn from(n: Int) -> Rat {
        Rat::from_int(n)
    }
}
impl From<i64> for Rat {
    fn from(n: i64) -> Rat {
        Rat::from_i64(n)
    }
}
impl From<i32> for Rat {
    fn from(n: i32) -> Rat {
        Rat::from_i64(n as i64)
    }
}

/// A natural number in decimal, through a machine word when it fits (the common case, and
/// several times cheaper than the general radix conversion).
fn write_ubig(f: &mut impl fmt::Write, n: &UBig) -> fmt::Result {
    match u64::try_from(n) {
        Ok(v) => write!(f, "{v}"),
        Err(_) => write!(f, "{n}"),
    }
}

impl Rat {
    /// `|self|` in the grammar's notation (`3/4`, `7`), written to `out` without a copy.
    pub(crate) fn write_abs(&self, out: &mut impl fmt::Write) -> fmt::Result {
        let n = self.0.numerator();
        match i64::try_from(n) {
            Ok(v) => write!(out, "{}", v.unsigned_abs())?,
            Err(_) => write!(out, "{}", dashu_int::ops::UnsignedAbs::unsigned_abs(n))?,
        }
        if !self.is_integer() {
            out.write_char('/')?;
            write_ubig(out, self.0.denominator())?;
        }
        Ok(())
    }
    /// Whether `|self| = 1`.
    pub(crate) fn abs_is_one(&self) -> bool {
        self.is_integer() && (*self.0.numerator() == IBig::ONE || *self.0.numerator() == IBig::NEG_ONE)
    }
}

impl fmt::Display for Rat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_negative() {
            f.write_str("-")?;
        }
        self.write_abs(f)
    }
}
impl fmt::Debug for Rat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}
impl std::str::FromStr for Rat {
    type Err = RatParseError;
    fn from_str(s: &str) -> Result<Rat, RatParseError> {
        Rat::parse(s)
    }
}

macro_rules! rat_binop {
    ($tr:ident, $m:ident, $atr:ident, $am:ident) => {
        impl $tr<Rat> for Rat { type Output = Rat; fn $m(self, o: Rat) -> Rat { Rat(self.0.$m(o.0)) } }
        impl $tr<&Rat> for Rat { type Output = Rat; fn $m(self, o: &Rat) -> Rat { Rat(self.0.$m(&o.0)) } }
        impl $tr<Rat> for &Rat { type Output = Rat; fn $m(self, o: Rat) -> Rat { Rat((&self.0).$m(o.0)) } }
        impl $tr<&Rat> for &Rat { type Output = Rat; fn $m(self, o: &Rat) -> Rat { Rat((&self.0).$m(&o.0)) } }
        impl $atr<&Rat> for Rat { fn $am(&mut self, o: &Rat) { self.0.$am(&o.0) } }
        impl $atr<Rat> for Rat { fn $am(&mut self, o: Rat) { self.0.$am(o.0) } }
    };
}
rat_binop!(Add, add, AddAssign, add_assign);
rat_binop!(Sub, sub, SubAssign, sub_assign);
rat_binop!(Mul, mul, MulAssign, mul_assign);
// Division by zero is a caller bug (checked by the callers that take user input).
rat_binop!(Div, div, DivAssign, div_assign);

impl Neg for Rat {
    type Output = Rat;
    fn neg(self) -> Rat {
        Rat(-self.0)
    }
}
impl Neg for &Rat {
    type Output = Rat;
    fn neg(self) -> Rat {
        Rat(-&self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The machine-word path for short integer literals and the integer path of `to_decimal`
    /// agree with the general ones (big-number parsing, rounding of `x 10^digits`).
    #[test]
    fn short_integers_take_the_word_path_exactly() {
        for s in ["0", "-0", "7", "-7", "007", "+42", "999999999999999999", "-999999999999999999", "1000000000000000000", "-9223372036854775808", "123456789012345678901234567890"] {
            let fast = Rat::parse(s).unwrap();
            let body = s.trim_start_matches(['+', '-']);
            let slow = Rat(RBig::from_parts(IBig::from_str_radix(body, 10).unwrap(), UBig::ONE));
            let slow = if s.starts_with('-') { -slow } else { slow };
            assert_eq!(fast, slow, "{s}");
            // The general path rounds a point 10^-7 away to the same digits.
            let near = &fast + &Rat::new(Int::one(), Int::from(10u32).pow(7));
            assert_eq!(fast.to_decimal(5), near.to_decimal(5), "{s}");
            assert_eq!(fast.to_decimal(0), near.to_decimal(0), "{s}");
        }
        assert_eq!(Rat::parse("-12.50").unwrap().to_decimal(3), "-12.5");
        assert_eq!(Rat::parse("1/3").unwrap().to_decimal(4), "0.3333");
    }

    /// Printing through a machine word (`Display`, `write_abs`) writes what the big-number
    /// radix conversion writes, at the word boundaries too.
    #[test]
    fn word_printing_agrees_with_the_big_number_printing() {
        let edges = ["0", "1", "9223372036854775807", "9223372036854775808", "18446744073709551615", "18446744073709551616", "123456789012345678901234567890"];
        for n in edges {
            for d in edges.iter().skip(1) {
                for neg in [false, true] {
                    let (nb, db) = (IBig::from_str_radix(n, 10).unwrap(), UBig::from_str_radix(d, 10).unwrap());
                    let nb = if neg { -nb } else { nb };
                    let r = Rat(RBig::from_parts(nb, db));
                    let (num, den) = (r.0.numerator().clone(), r.0.denominator().clone());
                    let slow = if r.is_integer() { format!("{num}") } else { format!("{num}/{den}") };
                    assert_eq!(r.to_string(), slow, "{n}/{d}");
                    let mut abs = String::new();
                    r.write_abs(&mut abs).unwrap();
                    assert_eq!(abs, slow.trim_start_matches('-'), "{n}/{d}");
                }
            }
        }
        assert_eq!((-Rat::from_i64(i64::MIN)).to_string(), "9223372036854775808");
        assert_eq!(Rat::from_i64(i64::MIN).to_string(), "-9223372036854775808");
    }
}
