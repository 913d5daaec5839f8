//! Dense univariate polynomials over Z: the representation root isolation and algebraic numbers
//! work in (no rational arithmetic in their inner loops).
//!
//! Canonical form: coefficients lowest degree first, no trailing zero.

use crate::arith::{Int, Rat, Sign};
use crate::budget::{cost, Budget, BudgetExceeded};
use std::fmt;

/// An integer polynomial `c[0] + c[1] x + ... + c[n] x^n`.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct ZPoly {
    c: Vec<Int>,
}

impl ZPoly {
    pub fn new(mut c: Vec<Int>) -> ZPoly {
        while c.last().is_some_and(|x| x.is_zero()) {
            c.pop();
        }
        ZPoly { c }
    }
    pub fn from_i64s(c: &[i64]) -> ZPoly {
        ZPoly::new(c.iter().map(|&v| Int::from(v)).collect())
    }
    pub fn zero() -> ZPoly {
        ZPoly { c: Vec::new() }
    }
    pub fn is_valid(&self) -> bool {
        self.c.last().is_none_or(|x| !x.is_zero())
    }
    pub fn coeffs(&self) -> &[Int] {
        &self.c
    }
    pub fn into_coeffs(self) -> Vec<Int> {
        self.c
    }
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }
    pub fn degree(&self) -> Option<usize> {
        self.c.len().checked_sub(1)
    }
    pub fn lc(&self) -> Int {
        self.c.last().cloned().unwrap_or_else(Int::zero)
    }
    /// gcd of the coefficients (non-negative).
    pub fn content(&self) -> Int {
        // Start from the shortest non-zero coefficient (often a monic leading one): the gcd is
        // then small from the first step, and 1 ends the loop at once.
        let Some(start) = self.c.iter().filter(|a| !a.is_zero()).min_by_key(|a| a.bit_len()) else { return Int::zero() };
        let mut g = start.abs();
        if g.is_one() {
            return g;
        }
        for a in &self.c {
            g = g.gcd(a);
            if g.is_one() {
                break;
            }
        }
        g
    }
    /// `(c, p)` with `self = c * p`, `p` primitive with positive leading coefficient
    /// (`c` carries the sign). Zero gives `(0, 0)`.
    pub fn content_primitive(&self) -> (Int, ZPoly) {
        if self.is_zero() {
            return (Int::zero(), ZPoly::zero());
        }
        let mut g = self.content();
        if self.lc().is_negative() {
            g = -g;
        }
        if g.is_one() {
            return (g, self.clone());
        }
        if (-&g).is_one() {
            return (g, self.neg_coeffs());
        }
        let c = self.c.iter().map(|a| a.div_exact(&g)).collect();
        (g, ZPoly { c })
    }
    fn neg_coeffs(&self) -> ZPoly {
        ZPoly { c: self.c.iter().map(|a| -a).collect() }
    }
    /// The primitive part with positive leading coefficient.
    pub fn primitive(&self) -> ZPoly {
        self.content_primitive().1
    }
    /// Exact value at an integer.
    pub fn eval_int(&self, x: &Int) -> Int {
        let mut acc = Int::zero();
        for a in self.c.iter().rev() {
            acc = acc * x + a;
        }
        acc
    }
    /// Exact sign at a rational point, using integer arithmetic only:
    /// the sign of `d^n p(n/d)` = `sum c_k n^k d^(n-k)` (d > 0).
    pub fn sign_at(&self, x: &Rat) -> Sign {
        self.eval_homogeneous(&x.numer(), &x.denom()).sign()
    }
    /// `d^deg * p(n / d)`, exact, for `d > 0`.
    pub fn eval_homogeneous(&self, n: &Int, d: &Int) -> Int {
        if self.c.is_empty() {
            return Int::zero();
        }
        // Horner: acc = c_m; acc = acc * n + c_k * d^(m-k)
        let mut acc = Int::zero();
        let mut dpow = Int::one();
        let m = self.c.len() - 1;
        let mut terms = Vec::with_capacity(self.c.len());
        for _ in 0..=m {
            terms.push(dpow.clone());
            dpow = dpow * d;
        }
        for (k, a) in self.c.iter().enumerate().rev() {
            acc = acc * n + a * &terms[m - k];
        }
        acc
    }
    /// Exact value at a rational point.
    pub fn eval(&self, x: &Rat) -> Rat {
        let m = self.c.len().saturating_sub(1) as u32;
        Rat::new(self.eval_homogeneous(&x.numer(), &x.denom()), x.denom().pow(m))
    }
    pub fn derivative(&self) -> ZPoly {
        ZPoly::new(self.c.iter().enumerate().skip(1).map(|(k, a)| a * &Int::from(k)).collect())
    }
    pub fn neg(&self) -> ZPoly {
        ZPoly { c: self.c.iter().map(|a| -a).collect() }
    }
    pub fn mul(&self, o: &ZPoly) -> ZPoly {
        if self.is_zero() || o.is_zero() {
            return ZPoly::zero();
        }
        if self.kronecker_cost_words(o).is_some_and(|k| k < self.schoolbook_cost_words(o)) {
            return self.mul_kronecker(o);
        }
        let mut c = vec![Int::zero(); self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        ZPoly::new(c)
    }
    /// Word operations of [`ZPoly::mul`] (see [`crate::budget::cost`]): the cheaper of the
    /// schoolbook product ([`ZPoly::schoolbook_cost_words`]) and Kronecker's substitution (one
    /// product of the packed integers, and the packing), which is the one `mul` runs.
    pub fn mul_cost_words(&self, o: &ZPoly) -> u128 {
        let school = self.schoolbook_cost_words(o);
        match self.kronecker_cost_words(o) {
            Some(k) if k < school => k,
            _ => school,
        }
    }
    /// Word operations of the coefficient-by-coefficient product (or exact quotient): every
    /// pair of non-zero coefficients by its limb counts (products below Karatsuba's size cost
    /// the product of the limb counts, so the sum over pairs is the product of the sums), and
    /// a few words per pair for the dispatch.
    pub fn schoolbook_cost_words(&self, o: &ZPoly) -> u128 {
        let limbs = |p: &ZPoly| -> (u128, u128) {
            p.c.iter().filter(|a| !a.is_zero()).fold((0, 0), |(n, l), a| (n + 1, l + u128::from(cost::limbs(a.bit_len() as u64))))
        };
        let ((na, la), (nb, lb)) = (limbs(self), limbs(o));
        8 + 8 * na * nb + la * lb
    }
    fn kronecker_cost_words(&self, o: &ZPoly) -> Option<u128> {
        let (n, m) = (self.c.len() as u64, o.c.len() as u64);
        if n.min(m) < KRONECKER_MIN_LEN as u64 {
            return None;
        }
        let k = kronecker_slot(self.max_bits(), o.max_bits(), n.min(m) as usize) as u64;
        let words = u128::from(cost::limbs(k)) * u128::from(n + m);
        let depth = u128::from(64 - (n + m).leading_zeros());
        Some(8 + cost::mul(n * k, m * k) + 4 * words * depth)
    }
    /// Kronecker's substitution: both polynomials evaluated at `2^k` (packed into one integer
    /// each), one big-integer product (Karatsuba and beyond in the integer crate), the product's
    /// coefficients read back as balanced digits in base `2^k`. The slot `k` leaves two bits
    /// above the largest possible coefficient (`min(n, m) 2^(bits a + bits b)`), so every
    /// digit is exact.
    fn mul_kronecker(&self, o: &ZPoly) -> ZPoly {
        let len = self.c.len() + o.c.len() - 1;
        let k = kronecker_slot(self.max_bits(), o.max_bits(), self.c.len().min(o.c.len()));
        let prod = &pack(&self.c, k) * &pack(&o.c, k);
        let mut out = Vec::with_capacity(len);
        unpack(prod, k, len, &mut out);
        ZPoly::new(out)
    }
    /// `p(x + 1)`, the Taylor shift by one (additions only).
    pub fn shift_one(&self) -> ZPoly {
        let mut c = self.c.clone();
        let n = c.len();
        for i in 0..n {
            for k in (i..n.saturating_sub(1)).rev() {
                let t = c[k + 1].clone();
                c[k] += t;
            }
        }
        ZPoly::new(c)
    }
    /// `x^n p(1/x)`.
    pub fn reverse(&self) -> ZPoly {
        let mut c = self.c.clone();
        c.reverse();
        ZPoly::new(c)
    }
    /// `p(-x)`.
    pub fn negate_var(&self) -> ZPoly {
        ZPoly::new(
            self.c.iter().enumerate().map(|(k, a)| if k % 2 == 1 { -a } else { a.clone() }).collect(),
        )
    }
    /// `2^(k n) p(x / 2^k)`: coefficients `c_i 2^(k (n - i))`.
    pub fn scale_down_pow2(&self, k: usize) -> ZPoly {
        let n = self.c.len().saturating_sub(1);
        ZPoly::new(self.c.iter().enumerate().map(|(i, a)| a.shl(k * (n - i))).collect())
    }
    /// `p(2^k x)`: coefficients `c_i 2^(k i)`.
    pub fn scale_up_pow2(&self, k: usize) -> ZPoly {
        ZPoly::new(self.c.iter().enumerate().map(|(i, a)| a.shl(k * i)).collect())
    }
    /// Number of sign changes in the coefficient sequence (zeros skipped).
    pub fn sign_variations(&self) -> usize {
        let mut last = Sign::Zero;
        let mut v = 0;
        for a in &self.c {
            let s = a.sign();
            if s == Sign::Zero {
                continue;
            }
            if last != Sign::Zero && s != last {
                v += 1;
            }
            last = s;
        }
        v
    }
    /// Largest coefficient bit length.
    pub fn max_bits(&self) -> usize {
        self.c.iter().map(|a| a.bit_len()).max().unwrap_or(0)
    }
}

/// Shorter factors are multiplied coefficient by coefficient.
const KRONECKER_MIN_LEN: usize = 16;

/// The slot width of Kronecker's substitution: `|coefficient of the product| < 2^(k - 2)`.
fn kronecker_slot(bits_a: usize, bits_b: usize, min_len: usize) -> usize {
    bits_a + bits_b + (usize::BITS - min_len.leading_zeros()) as usize + 2
}

/// `sum c[i] 2^(k i)`, halving (each coefficient is shifted `log len` times, not `len`).
fn pack(c: &[Int], k: usize) -> Int {
    if c.len() == 1 {
        return c[0].clone();
    }
    let h = c.len() / 2;
    pack(&c[..h], k) + pack(&c[h..], k).shl(k * h)
}

/// The `len` balanced base-`2^k` digits of `x` (each of absolute value below `2^(k - 2)`),
/// lowest first: the low half's value is below `2^(k h - 1)` in absolute value, so rounding
/// `x / 2^(k h)` to the nearest integer gives the high half exactly.
fn unpack(x: Int, k: usize, len: usize, out: &mut Vec<Int>) {
    if len == 1 {
        out.push(x);
        return;
    }
    let h = len / 2;
    let hi = (&x + &Int::one().shl(k * h - 1)).shr_floor(k * h);
    let lo = x - hi.shl(k * h);
    unpack(lo, k, h, out);
    unpack(hi, k, len - h, out);
}

/// Words of `n` stored integers of at most `bits` bits (the vector and the limbs).
pub(crate) fn int_vec_words(n: u64, bits: u64) -> u128 {
    u128::from(n) * (2 + u128::from(cost::limbs(bits)))
}

/// Budgeted dense arithmetic: each charges its estimated word operations (by degree and
/// coefficient limbs, [`cost::mul`]) and the result's memory ([`Budget::alloc`]) *before*
/// computing it.
impl ZPoly {
    /// Word operations of the content of `self`: a gcd per coefficient (quadratic in limbs),
    /// then an exact division per coefficient for the primitive part.
    pub fn content_words(&self) -> u128 {
        let bits = self.max_bits() as u64;
        2 * u128::from(self.c.len() as u64) * cost::mul(bits, bits)
    }
    /// [`ZPoly::content_primitive`] charged first: a gcd and an exact division per coefficient.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn content_primitive_budgeted(&self, stage: &'static str, budget: &Budget) -> Result<(Int, ZPoly), BudgetExceeded> {
        budget.alloc(stage, int_vec_words(self.c.len() as u64, self.max_bits() as u64))?;
        budget.charge_words(stage, self.content_words())?;
        Ok(self.content_primitive())
    }
    /// [`ZPoly::primitive`] charged first (see [`ZPoly::content_primitive_budgeted`]).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn primitive_budgeted(&self, stage: &'static str, budget: &Budget) -> Result<ZPoly, BudgetExceeded> {
        Ok(self.content_primitive_budgeted(stage, budget)?.1)
    }
    /// Word operations of `self * o` (schoolbook, a coefficient product and sum per pair).
    pub fn mul_words(&self, o: &ZPoly) -> u128 {
        let (ba, bb) = (self.max_bits() as u64, o.max_bits() as u64);
        let (na, nb) = (self.c.len() as u64, o.c.len() as u64);
        cost::poly_mul(na, ba, nb, bb) + u128::from(na) * u128::from(nb) * u128::from(cost::limbs(ba + bb))
    }
    /// `self * o`, charged first.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn mul_budgeted(&self, o: &ZPoly, stage: &'static str, budget: &Budget) -> Result<ZPoly, BudgetExceeded> {
        if self.is_zero() || o.is_zero() {
            return Ok(ZPoly::zero());
        }
        let n = (self.c.len() + o.c.len()) as u64;
        let bits = (self.max_bits() + o.max_bits()) as u64 + 64;
        budget.alloc(stage, int_vec_words(n, bits))?;
        budget.charge_words(stage, self.mul_words(o))?;
        Ok(self.mul(o))
    }
    /// `p(x + 1)`, charged first: `n^2 / 2` additions on coefficients that grow by up to `n`
    /// bits.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn shift_one_budgeted(&self, stage: &'static str, budget: &Budget) -> Result<ZPoly, BudgetExceeded> {
        let n = self.c.len() as u64;
        let grown = (self.max_bits() as u64).saturating_add(n);
        budget.alloc(stage, int_vec_words(n, grown))?;
        budget.charge_words(stage, u128::from(n) * u128::from(n) / 2 * u128::from(cost::limbs(grown)) + u128::from(n))?;
        Ok(self.shift_one())
    }
}

impl fmt::Display for ZPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let r: Vec<Rat> = self.c.iter().map(|a| Rat::from_int(a.clone())).collect();
        f.write_str(&super::print::format_univariate(&r, "x"))
    }
}
impl fmt::Debug for ZPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ZPoly({})", self)
    }
}
