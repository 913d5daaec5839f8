//! Dense univariate polynomials over Q.
//!
//! Canonical form: coefficients lowest degree first, no trailing zero coefficient (the zero
//! polynomial is the empty vector). Every constructor normalises; [`UPoly::is_valid`] states the
//! invariant and tests check it after operations.

use crate::arith::{Int, Rat, Sign};
use crate::budget::{cost, Budget, BudgetExceeded};
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use super::ZPoly;

/// A univariate polynomial with rational coefficients, `c[0] + c[1] x + ... + c[n] x^n`.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct UPoly {
    c: Vec<Rat>,
}

impl UPoly {
    /// From coefficients, lowest degree first (trailing zeros are dropped).
    pub fn new(mut c: Vec<Rat>) -> UPoly {
        while c.last().is_some_and(|x| x.is_zero()) {
            c.pop();
        }
        UPoly { c }
    }
    /// From machine-integer coefficients, lowest degree first.
    pub fn from_i64s(c: &[i64]) -> UPoly {
        UPoly::new(c.iter().map(|&v| Rat::from_i64(v)).collect())
    }
    pub fn zero() -> UPoly {
        UPoly { c: Vec::new() }
    }
    pub fn one() -> UPoly {
        UPoly::constant(Rat::one())
    }
    pub fn constant(v: Rat) -> UPoly {
        UPoly::new(vec![v])
    }
    /// The polynomial `x`.
    pub fn x() -> UPoly {
        UPoly::new(vec![Rat::zero(), Rat::one()])
    }
    /// `v * x^k`.
    pub fn monomial(v: Rat, k: usize) -> UPoly {
        let mut c = vec![Rat::zero(); k + 1];
        c[k] = v;
        UPoly::new(c)
    }
    pub fn is_valid(&self) -> bool {
        self.c.last().is_none_or(|x| !x.is_zero())
    }
    pub fn coeffs(&self) -> &[Rat] {
        &self.c
    }
    pub fn into_coeffs(self) -> Vec<Rat> {
        self.c
    }
    /// The coefficient of `x^k` (zero past the degree).
    pub fn coeff(&self, k: usize) -> Rat {
        self.c.get(k).cloned().unwrap_or_else(Rat::zero)
    }
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }
    /// `None` for the zero polynomial.
    pub fn degree(&self) -> Option<usize> {
        self.c.len().checked_sub(1)
    }
    /// The constant value if the degree is at most 0.
    pub fn as_constant(&self) -> Option<Rat> {
        match self.c.len() {
            0 => Some(Rat::zero()),
            1 => Some(self.c[0].clone()),
            _ => None,
        }
    }
    /// Leading coefficient (zero for the zero polynomial).
    pub fn lc(&self) -> Rat {
        self.c.last().cloned().unwrap_or_else(Rat::zero)
    }
    /// Value at a rational point (Horner).
    pub fn eval(&self, x: &Rat) -> Rat {
        let mut acc = Rat::zero();
        for a in self.c.iter().rev() {
            acc = acc * x + a;
        }
        acc
    }
    /// Sign at a rational point.
    pub fn sign_at(&self, x: &Rat) -> Sign {
        self.eval(x).sign()
    }
    pub fn scale(&self, k: &Rat) -> UPoly {
        if k.is_zero() {
            return UPoly::zero();
        }
        UPoly { c: self.c.iter().map(|a| a * k).collect() }
    }
    /// The monic associate (zero stays zero).
    pub fn monic(&self) -> UPoly {
        match self.lc().recip() {
            Some(r) => self.scale(&r),
            None => UPoly::zero(),
        }
    }
    pub fn derivative(&self) -> UPoly {
        UPoly::new(
            self.c.iter().enumerate().skip(1).map(|(k, a)| a * &Rat::from_i64(k as i64)).collect(),
        )
    }
    /// The antiderivative with constant term zero.
    pub fn integral(&self) -> UPoly {
        let mut c = Vec::with_capacity(self.c.len() + 1);
        c.push(Rat::zero());
        for (k, a) in self.c.iter().enumerate() {
            c.push(a / &Rat::from_i64(k as i64 + 1));
        }
        UPoly::new(c)
    }
    pub fn pow(&self, e: u32) -> UPoly {
        let mut result = UPoly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                result = &result * &base;
            }
            e >>= 1;
            if e > 0 {
                base = &base * &base;
            }
        }
        result
    }
    /// Euclidean division over Q: `self = q * d + r` with `deg r < deg d`. `d` must be non-zero.
    pub fn div_rem(&self, d: &UPoly) -> (UPoly, UPoly) {
        let dd = d.degree().expect("invariant: division by the zero polynomial");
        let mut r = self.c.clone();
        if r.len() <= dd {
            return (UPoly::zero(), self.clone());
        }
        let inv = d.lc().recip().expect("non-zero leading coefficient");
        let mut q = vec![Rat::zero(); r.len() - dd];
        for k in (dd..r.len()).rev() {
            if r[k].is_zero() {
                continue;
            }
            let f = &r[k] * &inv;
            for (j, dj) in d.c.iter().enumerate() {
                let t = &f * dj;
                r[k - dd + j] -= t;
            }
            q[k - dd] = f;
        }
        r.truncate(dd);
        (UPoly::new(q), UPoly::new(r))
    }
    /// The remainder of [`UPoly::div_rem`].
    pub fn rem(&self, d: &UPoly) -> UPoly {
        self.div_rem(d).1
    }
    /// Exact quotient `self / d` when `d` divides `self`; `None` otherwise.
    pub fn div_exact(&self, d: &UPoly) -> Option<UPoly> {
        let (q, r) = self.div_rem(d);
        if r.is_zero() {
            Some(q)
        } else {
            None
        }
    }
    /// `self(g(x))` (composition), by Horner in `g`.
    pub fn compose(&self, g: &UPoly) -> UPoly {
        let mut acc = UPoly::zero();
        for a in self.c.iter().rev() {
            acc = &(&acc * g) + &UPoly::constant(a.clone());
        }
        acc
    }
    /// `self(x + a)` (Taylor shift).
    pub fn shift(&self, a: &Rat) -> UPoly {
        let mut c = self.c.clone();
        let n = c.len();
        for i in 0..n {
            for k in (i..n.saturating_sub(1)).rev() {
                let t = &c[k + 1] * a;
                c[k] += t;
            }
        }
        UPoly::new(c)
    }
    /// `self(k x)`: the time change `t = T s` is `p.scale_var(T)`.
    pub fn scale_var(&self, k: &Rat) -> UPoly {
        let mut p = Rat::one();
        let mut c = Vec::with_capacity(self.c.len());
        for a in &self.c {
            c.push(a * &p);
            p *= k;
        }
        UPoly::new(c)
    }
    /// `x^n self(1/x)` with `n = deg self`: the reversed coefficient list.
    pub fn reverse(&self) -> UPoly {
        let mut c = self.c.clone();
        c.reverse();
        UPoly::new(c)
    }
    /// Split into `content * primitive` with an integer primitive part of positive leading
    /// coefficient; `content` is rational and carries the sign. Zero gives `(0, 0)`.
    pub fn to_primitive_z(&self) -> (Rat, ZPoly) {
        if self.is_zero() {
            return (Rat::zero(), ZPoly::zero());
        }
        let mut den = Int::one();
        for a in self.c.iter().filter(|a| !a.is_integer()) {
            den = den.lcm(&a.denom());
        }
        // Integer coefficients (the usual input) need no scaling at all.
        let ints: Vec<Int> = if den.is_one() {
            self.c.iter().map(Rat::numer).collect()
        } else {
            self.c.iter().map(|a| (a.numer() * den.clone()).div_exact(&a.denom())).collect()
        };
        let z = ZPoly::new(ints);
        let (cont, prim) = z.content_primitive();
        (Rat::new(cont, den), prim)
    }
}

/// Words of one stored rational of at most `bits` bits (numerator and denominator).
fn rat_words(bits: u64) -> u128 {
    4 + 2 * u128::from(cost::limbs(bits))
}

/// Word operations of one rational product or sum of numbers of `a` and `b` bits: the limb
/// products of numerators and denominators and the gcd that normalises the result (quadratic
/// in limbs), about four integer products.
fn rat_op(a: u64, b: u64) -> u128 {
    4 * cost::mul(a, b) + 2 * cost::mul(a.saturating_add(b), a.saturating_add(b)) / 2
}

/// Budgeted dense arithmetic over Q: each charges its estimated word operations (by degree and
/// coefficient bit lengths, [`cost::mul`] with Karatsuba above 32 limbs, four-fold for the
/// normalising gcds of rationals) and the result's memory ([`Budget::alloc`]) *before* it
/// computes; degrees are checked against [`crate::budget::MAX_DEGREE`].
impl UPoly {
    /// Largest coefficient bit length ([`Rat::bit_len`]).
    pub fn max_bits(&self) -> u64 {
        self.c.iter().map(|a| a.bit_len() as u64).max().unwrap_or(0)
    }
    /// Word operations of `self * o`.
    pub fn mul_words(&self, o: &UPoly) -> u128 {
        let (na, nb) = (self.c.len() as u128, o.c.len() as u128);
        na * nb * rat_op(self.max_bits(), o.max_bits())
    }
    /// `self * o`, charged first.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn mul_budgeted(&self, o: &UPoly, stage: &'static str, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        if self.is_zero() || o.is_zero() {
            return Ok(UPoly::zero());
        }
        let n = budget.degree(stage, (self.c.len() + o.c.len() - 2) as u128)? as u64 + 1;
        let bits = self.max_bits().saturating_add(o.max_bits()).saturating_add(64);
        budget.alloc(stage, u128::from(n) * rat_words(bits))?;
        budget.charge_words(stage, self.mul_words(o))?;
        Ok(self * o)
    }
    /// `self + o`, charged first (a rational sum per coefficient).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn add_budgeted(&self, o: &UPoly, stage: &'static str, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        let n = self.c.len().max(o.c.len()) as u64;
        let bits = self.max_bits().max(o.max_bits());
        budget.alloc(stage, u128::from(n) * rat_words(bits.saturating_mul(2)))?;
        budget.charge_words(stage, u128::from(n) * rat_op(bits, bits))?;
        Ok(self + o)
    }
    /// `self^e` by repeated squaring, each product charged first ([`UPoly::mul_budgeted`]).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn pow_budgeted(&self, e: u32, stage: &'static str, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        if e == 0 {
            return Ok(UPoly::one());
        }
        budget.degree(stage, self.degree().unwrap_or(0) as u128 * u128::from(e))?;
        let mut result = UPoly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                result = result.mul_budgeted(&base, stage, budget)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.mul_budgeted(&base, stage, budget)?;
            }
        }
        Ok(result)
    }
    /// `self(g(x))` by Horner in `g`, each product and sum charged first.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn compose_budgeted(&self, g: &UPoly, stage: &'static str, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        budget.degree(stage, self.degree().unwrap_or(0) as u128 * g.degree().unwrap_or(0) as u128)?;
        let mut acc = UPoly::zero();
        for a in self.c.iter().rev() {
            acc = acc.mul_budgeted(g, stage, budget)?.add_budgeted(&UPoly::constant(a.clone()), stage, budget)?;
        }
        Ok(acc)
    }
    /// Word operations of the Taylor shift `self(x + a)`: `n^2 / 2` rational products by `a`
    /// and sums, on coefficients that grow to `b + n bits(a)` bits.
    pub fn shift_words(&self, a: &Rat) -> u128 {
        let n = self.c.len() as u64;
        let ab = a.bit_len() as u64 + 1;
        let grown = self.max_bits().saturating_add(n.saturating_mul(ab));
        u128::from(n) * u128::from(n) / 2 * (rat_op(grown, ab) + rat_op(grown, grown))
    }
    /// `self(x + a)`, charged first ([`UPoly::shift_words`]).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn shift_budgeted(&self, a: &Rat, stage: &'static str, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        let n = self.c.len() as u64;
        let grown = self.max_bits().saturating_add(n.saturating_mul(a.bit_len() as u64 + 1));
        budget.alloc(stage, u128::from(n) * rat_words(grown))?;
        budget.charge_words(stage, self.shift_words(a))?;
        Ok(self.shift(a))
    }
    /// [`UPoly::div_rem`], charged first: `(deg self - deg d + 1) (deg d + 1)` rational
    /// products and sums on coefficients that grow by about `bits(d)` bits per quotient term.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    ///
    /// # Panics
    /// If `d` is zero (a caller bug).
    pub fn div_rem_budgeted(&self, d: &UPoly, stage: &'static str, budget: &Budget) -> Result<(UPoly, UPoly), BudgetExceeded> {
        let dd = d.degree().expect("invariant: division by the zero polynomial") as u64;
        let n = self.c.len() as u64;
        if n <= dd {
            return Ok((UPoly::zero(), self.clone()));
        }
        let m = n - dd;
        let bd = d.max_bits().saturating_mul(2).saturating_add(1);
        let grown = self.max_bits().saturating_add(m.saturating_mul(bd));
        budget.alloc(stage, u128::from(n) * rat_words(grown))?;
        budget.charge_words(stage, u128::from(m) * u128::from(dd + 1) * 2 * rat_op(grown, bd))?;
        Ok(self.div_rem(d))
    }
    /// [`UPoly::to_primitive_z`], charged first: the lcm of the denominators (growing), a
    /// product and exact division per coefficient, then the content of the integer polynomial.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn to_primitive_z_budgeted(&self, stage: &'static str, budget: &Budget) -> Result<(Rat, ZPoly), BudgetExceeded> {
        if self.is_zero() {
            return Ok((Rat::zero(), ZPoly::zero()));
        }
        // The common denominator has at most the sum of the bits of the denominators above 1.
        let den_bits: u64 = self.c.iter().filter(|a| !a.is_integer()).map(|a| a.denom().bit_len() as u64).fold(0, u64::saturating_add);
        let bits = self.max_bits();
        let n = self.c.len() as u64;
        let ib = bits.saturating_add(den_bits);
        budget.alloc(stage, super::zpoly::int_vec_words(n, ib))?;
        budget.charge_words(stage, u128::from(n) * (3 * cost::mul(den_bits, bits) + 2 * cost::mul(ib, ib)))?;
        Ok(self.to_primitive_z())
    }
}

impl From<&ZPoly> for UPoly {
    fn from(z: &ZPoly) -> UPoly {
        UPoly::new(z.coeffs().iter().map(|a| Rat::from_int(a.clone())).collect())
    }
}

fn add_vecs(a: &[Rat], b: &[Rat], neg_b: bool) -> UPoly {
    let n = a.len().max(b.len());
    let mut c = Vec::with_capacity(n);
    for k in 0..n {
        let x = a.get(k);
        let y = b.get(k);
        c.push(match (x, y) {
            (Some(x), Some(y)) => {
                if neg_b {
                    x - y
                } else {
                    x + y
                }
            }
            (Some(x), None) => x.clone(),
            (None, Some(y)) => {
                if neg_b {
                    -y
                } else {
                    y.clone()
                }
            }
            (None, None) => Rat::zero(),
        });
    }
    UPoly::new(c)
}

impl Add for &UPoly {
    type Output = UPoly;
    fn add(self, o: &UPoly) -> UPoly {
        add_vecs(&self.c, &o.c, false)
    }
}
impl Sub for &UPoly {
    type Output = UPoly;
    fn sub(self, o: &UPoly) -> UPoly {
        add_vecs(&self.c, &o.c, true)
    }
}
impl Mul for &UPoly {
    type Output = UPoly;
    fn mul(self, o: &UPoly) -> UPoly {
        if self.is_zero() || o.is_zero() {
            return UPoly::zero();
        }
        let mut c = vec![Rat::zero(); self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            if a.is_zero() {
                continue;
            }
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        UPoly::new(c)
    }
}
impl Neg for &UPoly {
    type Output = UPoly;
    fn neg(self) -> UPoly {
        UPoly { c: self.c.iter().map(|a| -a).collect() }
    }
}
macro_rules! owned_ops {
    ($t:ty) => {
        impl Add for $t { type Output = $t; fn add(self, o: $t) -> $t { &self + &o } }
        impl Sub for $t { type Output = $t; fn sub(self, o: $t) -> $t { &self - &o } }
        impl Mul for $t { type Output = $t; fn mul(self, o: $t) -> $t { &self * &o } }
        impl Neg for $t { type Output = $t; fn neg(self) -> $t { -&self } }
    };
}
owned_ops!(UPoly);

impl UPoly {
    /// Print with variable name `v`, highest degree first, e.g. `x^2 - 3/4 x + 1`.
    pub fn to_string_in(&self, v: &str) -> String {
        super::print::format_univariate(&self.c, v)
    }
}

impl fmt::Display for UPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_string_in("x"))
    }
}
impl fmt::Debug for UPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "UPoly({})", self)
    }
}
