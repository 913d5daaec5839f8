//! Greatest common divisors, exact and pseudo-division.
//!
//! * Over Z ([`ZPoly::gcd`]): the small-primes modular algorithm (Brown 1971; Collins' dense
//!   modular gcd, see von zur Gathen & Gerhard, *Modern Computer Algebra*, §6.7): gcds modulo
//!   31-bit primes, combined by Chinese remaindering, certified by trial division. A single prime
//!   certifies coprimality, the common case. Results are primitive with positive leading
//!   coefficient.
//! * Over Q ([`UPoly::gcd`]): the same after clearing denominators; results are monic.
//! * Multivariate ([`MPoly::gcd`]): recursive, in a chosen main variable with coefficients in
//!   Q[other variables]: contents by recursion, primitive parts by the subresultant PRS
//!   (`super::resultant`). Results are in canonical associate form
//!   ([`MPoly::canonical_associate`]).

use crate::arith::{Int, Rat};
use crate::budget::{Budget, BudgetExceeded};
use std::cmp::Ordering;

use super::resultant::{pseudo_div, subresultant_prs};
use super::{MPoly, Monomial, UPoly, Var, ZPoly};

const STAGE: &str = "polynomial gcd";

// ---------------------------------------------------------------------------------------------
// Word-size modular arithmetic (primes below 2^31, so products fit in u64).

fn mul_mod(a: u64, b: u64, p: u64) -> u64 {
    a * b % p
}

fn pow_mod(mut a: u64, mut e: u64, p: u64) -> u64 {
    let mut r = 1 % p;
    while e > 0 {
        if e & 1 == 1 {
            r = mul_mod(r, a, p);
        }
        a = mul_mod(a, a, p);
        e >>= 1;
    }
    r
}

/// The inverse of `a` modulo the prime `p` (`a` not divisible by `p`), by the extended
/// Euclidean algorithm (about `log p` word divisions instead of Fermat's `2 log p` products).
fn inv_mod(a: u64, p: u64) -> u64 {
    debug_assert!(a % p != 0);
    let (mut r0, mut r1) = (p as i64, (a % p) as i64);
    let (mut t0, mut t1) = (0i64, 1i64);
    while r1 != 0 {
        let q = r0 / r1;
        (r0, r1) = (r1, r0 - q * r1);
        (t0, t1) = (t1, t0 - q * t1);
    }
    debug_assert_eq!(r0, 1, "invariant: p is prime and does not divide a");
    t0.rem_euclid(p as i64) as u64
}

/// The Mersenne prime `2^31 - 1`, the first prime [`primes`] yields: the modular gcd of
/// coprime inputs (the usual case) runs modulo it alone, with reductions by shifts and adds.
const M31: u64 = (1 << 31) - 1;

/// Reduction modulo a word prime: by `%` in general, by shifts and adds for [`M31`].
trait Modulus: Copy {
    fn p(self) -> u64;
    /// `x mod p` for `x < 2^62`.
    fn red(self, x: u64) -> u64;
    fn mul(self, a: u64, b: u64) -> u64 {
        self.red(a * b)
    }
}

#[derive(Clone, Copy)]
struct Mersenne31;

impl Modulus for Mersenne31 {
    fn p(self) -> u64 {
        M31
    }
    #[inline]
    fn red(self, x: u64) -> u64 {
        // 2^31 = 1 (mod M31): fold the high bits down twice, then one conditional subtraction.
        let r = (x & M31) + (x >> 31);
        let r = (r & M31) + (r >> 31);
        if r >= M31 {
            r - M31
        } else {
            r
        }
    }
}

#[derive(Clone, Copy)]
struct AnyPrime(u64);

impl Modulus for AnyPrime {
    fn p(self) -> u64 {
        self.0
    }
    #[inline]
    fn red(self, x: u64) -> u64 {
        x % self.0
    }
}

/// Deterministic Miller–Rabin for `n < 2^32` (bases 2, 7, 61 suffice below 4.7e9).
fn is_prime_u32(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    for q in [2u64, 3, 5, 7, 11, 13, 61] {
        if n % q == 0 {
            return n == q;
        }
    }
    let mut d = n - 1;
    let mut s = 0;
    while d % 2 == 0 {
        d /= 2;
        s += 1;
    }
    'bases: for a in [2u64, 7, 61] {
        let mut x = pow_mod(a, d, n);
        if x == 1 || x == n - 1 {
            continue;
        }
        for _ in 1..s {
            x = mul_mod(x, x, n);
            if x == n - 1 {
                continue 'bases;
            }
        }
        return false;
    }
    true
}

/// Primes below 2^31, descending (deterministic, so results and costs are reproducible).
/// The first 64 are found once per process and kept (a gcd of coprime inputs needs one, and
/// Miller–Rabin for it cost about as much as a small gcd itself).
pub(crate) fn primes() -> impl Iterator<Item = u64> {
    static FIRST: std::sync::OnceLock<Vec<u64>> = std::sync::OnceLock::new();
    let first = FIRST.get_or_init(|| {
        let mut v = Vec::with_capacity(64);
        let mut n: u64 = M31;
        while v.len() < 64 {
            if is_prime_u32(n) {
                v.push(n);
            }
            n -= 2;
        }
        v
    });
    let mut n: u64 = first.last().copied().unwrap_or(M31 + 2) - 2;
    first.iter().copied().chain(std::iter::from_fn(move || {
        while n > 2 {
            let c = n;
            n -= 2;
            if is_prime_u32(c) {
                return Some(c);
            }
        }
        None
    }))
}

fn reduce(c: &[Int], p: u64) -> Vec<u64> {
    let mut v: Vec<u64> = c.iter().map(|a| a.rem_u64(p)).collect();
    while v.last() == Some(&0) {
        v.pop();
    }
    v
}

/// `a mod b` in place over F_p (`b` non-zero, trimmed).
fn rem_mod_in_place<M: Modulus>(a: &mut Vec<u64>, b: &[u64], m: M) {
    let p = m.p();
    let db = b.len() - 1;
    let inv = inv_mod(b[db], p);
    while a.len() > db {
        let k = a.len() - 1;
        let f = m.mul(a[k], inv);
        if f != 0 {
            for j in 0..db {
                let t = m.mul(f, b[j]);
                let x = &mut a[k - db + j];
                let v = *x + p - t;
                *x = if v >= p { v - p } else { v };
            }
        }
        a.pop();
        while a.last() == Some(&0) {
            a.pop();
        }
    }
}

/// The monic gcd over F_p of trimmed vectors.
fn gcd_mod_in<M: Modulus>(mut a: Vec<u64>, mut b: Vec<u64>, m: M) -> Vec<u64> {
    while !b.is_empty() {
        rem_mod_in_place(&mut a, &b, m);
        std::mem::swap(&mut a, &mut b);
    }
    if let Some(&l) = a.last() {
        let inv = inv_mod(l, m.p());
        for x in a.iter_mut() {
            *x = m.mul(*x, inv);
        }
    }
    a
}

/// The monic gcd over F_p of trimmed vectors (the Mersenne prime's reduction when `p` is it).
fn gcd_mod(a: Vec<u64>, b: Vec<u64>, p: u64) -> Vec<u64> {
    if p == M31 {
        gcd_mod_in(a, b, Mersenne31)
    } else {
        gcd_mod_in(a, b, AnyPrime(p))
    }
}

/// Values in `[0, m)` to the symmetric range `(-m/2, m/2]`.
fn symmetric(h: &[Int], m: &Int) -> Vec<Int> {
    let half = m.shr_floor(1);
    h.iter().map(|x| if x > &half { x - m } else { x.clone() }).collect()
}

// ---------------------------------------------------------------------------------------------
// ZPoly

impl ZPoly {
    /// Pseudo-division: `lc(d)^(deg self - deg d + 1) self = q d + r` with `deg r < deg d`
    /// (`(0, self)` when `deg self < deg d`).
    ///
    /// # Panics
    /// If `d` is zero (a caller bug).
    pub fn pseudo_div(&self, d: &ZPoly) -> (ZPoly, ZPoly) {
        let (q, r) = pseudo_div(self.coeffs(), d.coeffs(), true, &Budget::unlimited(), STAGE)
            .expect("unlimited budget");
        (ZPoly::new(q), ZPoly::new(r))
    }
    /// The pseudo-remainder `r` of [`ZPoly::pseudo_div`].
    ///
    /// # Panics
    /// If `d` is zero.
    pub fn pseudo_rem(&self, d: &ZPoly) -> ZPoly {
        let (_, r) = pseudo_div(self.coeffs(), d.coeffs(), false, &Budget::unlimited(), STAGE)
            .expect("unlimited budget");
        ZPoly::new(r)
    }
    /// Exact division over Z: `Some(q)` with `self = q d` if `d` divides `self` in `Z[x]`, else
    /// `None` (always `None` for `d = 0`).
    ///
    /// ```
    /// use qeplan::poly::ZPoly;
    /// let p = ZPoly::from_i64s(&[-2, 0, 2]); // 2x^2 - 2
    /// assert_eq!(p.div_exact(&ZPoly::from_i64s(&[1, 1])), Some(ZPoly::from_i64s(&[-2, 2])));
    /// assert_eq!(p.div_exact(&ZPoly::from_i64s(&[1, 2])), None);
    /// ```
    pub fn div_exact(&self, d: &ZPoly) -> Option<ZPoly> {
        let dd = d.degree()?;
        if self.is_zero() {
            return Some(ZPoly::zero());
        }
        let n = self.degree()?;
        if n < dd {
            return None;
        }
        let b = d.coeffs();
        let lcb = &b[dd];
        let mut r: Vec<Int> = self.coeffs().to_vec();
        let mut q = vec![Int::zero(); n - dd + 1];
        for k in (dd..=n).rev() {
            if r[k].is_zero() {
                continue;
            }
            let (f, rem) = r[k].div_rem(lcb);
            if !rem.is_zero() {
                return None;
            }
            for j in 0..dd {
                if !b[j].is_zero() {
                    r[k - dd + j] -= &f * &b[j];
                }
            }
            r[k] = Int::zero();
            q[k - dd] = f;
        }
        if r.iter().take(dd).all(|c| c.is_zero()) {
            Some(ZPoly::new(q))
        } else {
            None
        }
    }
    /// The greatest common divisor in `Z[x]`, primitive with positive leading coefficient
    /// (contents are ignored: `gcd(6x, 4x) = x`); `gcd(p, 0)` is the primitive part of `p`,
    /// `gcd(0, 0) = 0`.
    ///
    /// ```
    /// use qeplan::poly::ZPoly;
    /// let a = ZPoly::from_i64s(&[-1, 0, 1]); // x^2 - 1
    /// let b = ZPoly::from_i64s(&[2, 2]);     // 2x + 2
    /// assert_eq!(a.gcd(&b), ZPoly::from_i64s(&[1, 1]));
    /// ```
    ///
    /// # Complexity
    /// One modular gcd (`O(n^2)` word operations) per prime; coprime inputs need one prime.
    pub fn gcd(&self, o: &ZPoly) -> ZPoly {
        self.gcd_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::gcd`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn gcd_budgeted(&self, o: &ZPoly, budget: &Budget) -> Result<ZPoly, BudgetExceeded> {
        // Contents (a gcd and an exact division per coefficient, quadratic in limbs) are
        // charged by bits before they are taken, as is every candidate's below.
        if self.is_zero() {
            return o.primitive_budgeted(STAGE, budget);
        }
        if o.is_zero() {
            return self.primitive_budgeted(STAGE, budget);
        }
        let one = ZPoly::from_i64s(&[1]);
        if self.degree() == Some(0) || o.degree() == Some(0) {
            return Ok(one);
        }
        let a = self.primitive_budgeted(STAGE, budget)?;
        let b = o.primitive_budgeted(STAGE, budget)?;
        if a == b {
            return Ok(a);
        }
        let (la, lb) = (a.lc(), b.lc());
        let g = la.gcd(&lb);
        // Per prime: finding it (trial division and Miller-Rabin, about 20 steps), reducing the
        // coefficients (a word operation per limb), the Euclidean remainders mod p (about a
        // sixteenth of a step per multiply-mod) with an inverse per remainder, and the
        // Chinese-remainder update; the trial divisions are charged when they happen.
        let (na, nb) = (a.coeffs().len() as u64, b.coeffs().len() as u64);
        let limbs = |z: &ZPoly| z.coeffs().iter().map(|c| crate::budget::cost::limbs(c.bit_len() as u64)).sum::<u64>();
        let cost = 20 + (na * nb) / 16 + 4 * na.min(nb) + (limbs(&a) + limbs(&b)) / 4 + na.min(nb);
        // CRT state: coefficients in [0, m), degree of the images combined so far.
        let mut acc: Option<(Vec<Int>, Int, usize)> = None;
        let mut previous: Option<ZPoly> = None;
        for p in primes() {
            budget.spend(STAGE, cost)?;
            if la.rem_u64(p) == 0 || lb.rem_u64(p) == 0 {
                continue;
            }
            let mut h = gcd_mod(reduce(a.coeffs(), p), reduce(b.coeffs(), p), p);
            let d = h.len() - 1;
            if d == 0 {
                return Ok(one);
            }
            // The true gcd, scaled to leading coefficient g, reduces to g * (monic image).
            let gp = g.rem_u64(p);
            for x in h.iter_mut() {
                *x = mul_mod(*x, gp, p);
            }
            let restart = match &acc {
                None => true,
                Some((_, _, d0)) => match d.cmp(d0) {
                    Ordering::Less => true,
                    Ordering::Greater => continue, // p is unlucky
                    Ordering::Equal => false,
                },
            };
            if restart {
                acc = Some((h.iter().map(|&x| Int::from(x)).collect(), Int::from(p), d));
                previous = None;
                continue;
            }
            let (hs, m, _) = acc.as_mut().expect("set above");
            budget.charge_words(STAGE, 4 * u128::from(hs.len() as u64) * u128::from(crate::budget::cost::limbs(m.bit_len() as u64)))?;
            // Step: x = H + m t with t = (h - H) / m mod p.
            let minv = inv_mod(m.rem_u64(p), p);
            for (hi, &ri) in hs.iter_mut().zip(h.iter()) {
                let t = mul_mod((ri + p - hi.rem_u64(p)) % p, minv, p);
                if t != 0 {
                    *hi += &*m * &Int::from(t);
                }
            }
            *m = &*m * &Int::from(p);
            let cand = ZPoly::new(symmetric(hs, m)).primitive_budgeted(STAGE, budget)?;
            if previous.as_ref() == Some(&cand) {
                // Two trial divisions: schoolbook, coefficient products of the operands' sizes.
                let cb = cand.max_bits() as u64;
                let (dn, db) = (cand.coeffs().len() as u64, a.max_bits().max(b.max_bits()) as u64);
                budget.charge_words(STAGE, crate::budget::cost::poly_mul(na + nb, db, dn, cb))?;
                if a.div_exact(&cand).is_some() && b.div_exact(&cand).is_some() {
                    return Ok(cand);
                }
            }
            previous = Some(cand);
        }
        unreachable!("invariant: there are more than enough 31-bit primes")
    }
}

// ---------------------------------------------------------------------------------------------
// UPoly

impl UPoly {
    /// The monic greatest common divisor over Q; `gcd(0, 0) = 0`.
    ///
    /// ```
    /// use qeplan::poly::UPoly;
    /// let a = UPoly::from_i64s(&[-1, 0, 1]);
    /// let b = UPoly::from_i64s(&[3, 3]);
    /// assert_eq!(a.gcd(&b), UPoly::from_i64s(&[1, 1]));
    /// ```
    pub fn gcd(&self, o: &UPoly) -> UPoly {
        self.gcd_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::gcd`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn gcd_budgeted(&self, o: &UPoly, budget: &Budget) -> Result<UPoly, BudgetExceeded> {
        // Clearing denominators: a product per coefficient by the common denominator.
        for p in [self, o] {
            let bits = p.coeffs().iter().map(|c| c.bit_len() as u64).max().unwrap_or(0);
            let n = p.coeffs().len() as u64;
            budget.alloc(STAGE, u128::from(n) * u128::from(crate::budget::cost::limbs(bits.saturating_mul(2))))?;
            budget.charge_words(STAGE, crate::budget::cost::poly_mul(n, bits, n, bits) / u128::from(n.max(1)) * 4)?;
        }
        let (_, a) = self.to_primitive_z();
        let (_, b) = o.to_primitive_z();
        Ok(UPoly::from(&a.gcd_budgeted(&b, budget)?).monic())
    }
    /// The extended Euclidean algorithm over Q.
    ///
    /// Given `self = a`, `o = b`. Returns `(g, s, t)` with `g = gcd(a, b)` monic and
    /// `s a + t b = g`; `(0, 0, 0)` when both are zero.
    ///
    /// # Complexity
    /// `O(n^2)` rational operations (coefficients can grow; prefer [`UPoly::gcd`] when the
    /// cofactors are not needed).
    pub fn gcd_ext(&self, o: &UPoly) -> (UPoly, UPoly, UPoly) {
        self.gcd_ext_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::gcd_ext`] under a budget: every division, product and difference of the
    /// Euclidean steps is charged by degree and coefficient bits before it is computed (the
    /// coefficients of the cofactors grow with each step, and so does the charge).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn gcd_ext_budgeted(&self, o: &UPoly, budget: &Budget) -> Result<(UPoly, UPoly, UPoly), BudgetExceeded> {
        if self.is_zero() && o.is_zero() {
            return Ok((UPoly::zero(), UPoly::zero(), UPoly::zero()));
        }
        let (mut r0, mut s0, mut t0) = (self.clone(), UPoly::one(), UPoly::zero());
        let (mut r1, mut s1, mut t1) = (o.clone(), UPoly::zero(), UPoly::one());
        while !r1.is_zero() {
            let (q, r) = r0.div_rem_budgeted(&r1, STAGE, budget)?;
            let s = s0.add_budgeted(&-q.mul_budgeted(&s1, STAGE, budget)?, STAGE, budget)?;
            let t = t0.add_budgeted(&-q.mul_budgeted(&t1, STAGE, budget)?, STAGE, budget)?;
            (r0, s0, t0) = (r1, s1, t1);
            (r1, s1, t1) = (r, s, t);
        }
        let inv = r0.lc().recip().expect("non-zero remainder");
        let one = UPoly::constant(inv);
        Ok((r0.mul_budgeted(&one, STAGE, budget)?, s0.mul_budgeted(&one, STAGE, budget)?, t0.mul_budgeted(&one, STAGE, budget)?))
    }
}

// ---------------------------------------------------------------------------------------------
// MPoly

/// `p v^k`.
fn mul_var_pow(p: &MPoly, v: Var, k: u32) -> MPoly {
    let vk = Monomial::var(v, k);
    MPoly::from_terms(p.terms().map(|(m, a)| (a.clone(), m.mul(&vk))))
}

/// `sum_k cs[k] v^k`.
fn from_coeffs_in(cs: &[MPoly], v: Var) -> MPoly {
    MPoly::from_terms(cs.iter().enumerate().flat_map(|(k, c)| {
        let vk = Monomial::var(v, k as u32);
        c.terms().map(move |(m, a)| (a.clone(), m.mul(&vk))).collect::<Vec<_>>()
    }))
}

impl MPoly {
    /// The canonical associate: the unique rational multiple with integer coefficients of gcd 1
    /// whose first term as printed (highest total degree, then by variable names) is positive.
    /// Zero stays zero.
    ///
    /// ```
    /// use qeplan::poly::{MPoly, Var};
    /// use qeplan::arith::Rat;
    /// let x = MPoly::var(Var::new("x"));
    /// let p = &x.scale(&Rat::frac(-2, 3)) + &MPoly::constant(Rat::frac(4, 9)); // -2/3 x + 4/9
    /// assert_eq!(p.canonical_associate().to_string(), "3*x - 2");
    /// ```
    pub fn canonical_associate(&self) -> MPoly {
        if self.is_zero() {
            return MPoly::zero();
        }
        let den = self.denominator_lcm();
        let mut num = Int::zero();
        for (_, c) in self.terms() {
            let n = if den.is_one() { c.numer() } else { (c.numer() * den.clone()).div_exact(&c.denom()) };
            num = num.gcd(&n);
            if num.is_one() {
                // The gcd of the rest is 1 too.
                break;
            }
        }
        let lead_negative = self.leading_term().is_some_and(|(_, c)| c.is_negative());
        // Already primitive with integer coefficients (the common case): no products.
        if den.is_one() && num.is_one() {
            return if lead_negative { -self } else { self.clone() };
        }
        let k = Rat::new(if lead_negative { -den } else { den }, num);
        self.scale(&k)
    }

    /// Pseudo-division in `v`: `lc_v(d)^e self = q d + r` with `deg_v r < deg_v d`, where
    /// `e = deg_v self - deg_v d + 1` (and `e = 0`, `q = 0`, `r = self` when
    /// `deg_v self < deg_v d`). Returns `(q, r, e)`.
    ///
    /// # Panics
    /// If `d` is zero.
    pub fn pseudo_div(&self, d: &MPoly, v: Var) -> (MPoly, MPoly, u32) {
        self.pseudo_div_budgeted(d, v, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::pseudo_div`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"pseudo-division"`.
    pub fn pseudo_div_budgeted(&self, d: &MPoly, v: Var, budget: &Budget) -> Result<(MPoly, MPoly, u32), BudgetExceeded> {
        assert!(!d.is_zero(), "invariant: pseudo-division by the zero polynomial");
        let a = self.coeffs_in(v);
        let b = d.coeffs_in(v);
        let e = if self.is_zero() || a.len() < b.len() { 0 } else { (a.len() - b.len() + 1) as u32 };
        let (q, r) = pseudo_div(&a, &b, true, budget, "pseudo-division")?;
        Ok((from_coeffs_in(&q, v), from_coeffs_in(&r, v), e))
    }

    /// Exact division: `Some(q)` with `self = q d` if `d` divides `self` in `Q[variables]`, else
    /// `None` (`None` for `d = 0`).
    ///
    /// ```
    /// use qeplan::poly::{MPoly, Var};
    /// let (x, y) = (MPoly::var(Var::new("x")), MPoly::var(Var::new("y")));
    /// let p = &(&x * &x) - &(&y * &y);
    /// assert_eq!(p.exact_div(&(&x + &y)), Some(&x - &y));
    /// assert_eq!(p.exact_div(&(&x + &MPoly::one())), None);
    /// ```
    pub fn exact_div(&self, d: &MPoly) -> Option<MPoly> {
        if d.is_zero() {
            return None;
        }
        if self.is_zero() {
            return Some(MPoly::zero());
        }
        if let Some(c) = d.as_constant() {
            return Some(self.scale(&c.recip()?));
        }
        // Recursive division in a variable of d: each step cancels the top v-coefficient.
        let dvars = d.vars();
        if dvars.iter().any(|&u| self.degree_in(u) < d.degree_in(u)) {
            return None;
        }
        let v = dvars[0];
        let dv = d.degree_in(v);
        let dc = d.coeffs_in(v);
        let lcd = &dc[dv as usize];
        let mut r = self.clone();
        let mut q = MPoly::zero();
        while !r.is_zero() {
            let k = r.degree_in(v);
            if k < dv {
                return None;
            }
            let lcr = r.coeffs_in(v).swap_remove(k as usize);
            let term = mul_var_pow(&lcr.exact_div(lcd)?, v, k - dv);
            r = &r - &(&term * d);
            q = &q + &term;
        }
        Some(q)
    }

    /// The content in `v`: the gcd of the coefficients of `self` as a polynomial in `v`, in
    /// canonical associate form (so it is free of `v`, and 1 when the coefficients are coprime).
    /// Zero for zero. `self = content_in(v) * primitive_in(v)`.
    pub fn content_in(&self, v: Var) -> MPoly {
        self.content_in_budgeted(v, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::content_in`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"`.
    pub fn content_in_budgeted(&self, v: Var, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        Ok(content_raw(self, v, budget)?.canonical_associate())
    }
    /// The primitive part in `v`: `self / content_in(v)` (zero for zero).
    pub fn primitive_in(&self, v: Var) -> MPoly {
        if self.is_zero() {
            return MPoly::zero();
        }
        let c = self.content_in(v);
        self.exact_div(&c).expect("invariant: the content divides")
    }

    /// The greatest common divisor in `Q[variables]`, in canonical associate form
    /// ([`MPoly::canonical_associate`]); `gcd(p, 0)` is `p`'s canonical associate, `gcd(0, 0) = 0`,
    /// and the gcd with a non-zero constant is 1.
    ///
    /// ```
    /// use qeplan::poly::{MPoly, Var};
    /// let (x, y) = (MPoly::var(Var::new("x")), MPoly::var(Var::new("y")));
    /// let a = &(&x * &x) - &(&y * &y);     // (x - y)(x + y)
    /// let b = &(&x * &y) + &(&y * &y);     // y (x + y)
    /// assert_eq!(a.gcd(&b), &x + &y);
    /// ```
    ///
    /// # Complexity
    /// Exponential in the number of variables in the worst case (recursive contents); fine for
    /// the few-variable, low-degree polynomials of projection.
    pub fn gcd(&self, o: &MPoly) -> MPoly {
        self.gcd_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::gcd`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial gcd"` (or a product with too many terms).
    pub fn gcd_budgeted(&self, o: &MPoly, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        Ok(mgcd(self, o, budget)?.canonical_associate())
    }
}

/// The gcd of the coefficients in `v`, up to a rational factor.
fn content_raw(p: &MPoly, v: Var, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
    let mut g = MPoly::zero();
    // Smallest coefficients first: a constant among them ends it at once, and small gcds
    // keep the later ones cheap.
    let mut cs: Vec<MPoly> = p.coeffs_in(v).into_iter().filter(|c| !c.is_zero()).collect();
    cs.sort_by_key(|c| (c.total_degree(), c.len()));
    for c in cs {
        g = mgcd(&g, &c, budget)?;
        if g.as_constant().is_some() {
            return Ok(MPoly::one());
        }
    }
    Ok(g)
}

/// A gcd up to a rational factor.
fn mgcd(a: &MPoly, b: &MPoly, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
    budget.spend(STAGE, (a.len() + b.len()) as u64)?;
    if a.is_zero() {
        return Ok(b.clone());
    }
    if b.is_zero() {
        return Ok(a.clone());
    }
    if a.as_constant().is_some() || b.as_constant().is_some() {
        return Ok(MPoly::one());
    }
    // A variable of only one side: the gcd divides that side's content in it.
    let (va, vb) = (a.vars(), b.vars());
    if let Some(&v) = va.iter().find(|&&v| !b.contains_var(v)) {
        return mgcd(&content_raw(a, v, budget)?, b, budget);
    }
    if let Some(&v) = vb.iter().find(|&&v| !a.contains_var(v)) {
        return mgcd(a, &content_raw(b, v, budget)?, budget);
    }
    // Same variables on both sides from here on.
    if va.len() == 1 {
        let v = va[0];
        let (ua, ub) = (a.to_upoly_budgeted(v, STAGE, budget)?, b.to_upoly_budgeted(v, STAGE, budget)?);
        if let (Some(ua), Some(ub)) = (ua, ub) {
            return Ok(MPoly::from_upoly(&ua.gcd_budgeted(&ub, budget)?, v));
        }
    }
    // Step 0: degree bounds from univariate images. A zero bound in v means the gcd is free
    // of v, so it is the gcd of the contents in v; all zero means the inputs are coprime.
    let mut bounds = Vec::with_capacity(va.len());
    for &v in &va {
        let d = image_gcd_degree(a, b, v, &va, budget)?;
        if d == Some(0) {
            return mgcd(&content_raw(a, v, budget)?, &content_raw(b, v, budget)?, budget);
        }
        bounds.push(d);
    }
    // Step 0': the heuristic gcd, accepted only with a certificate: it divides both inputs
    // and meets the degree bound in every variable (so the true gcd cannot be larger).
    if bounds.iter().all(Option::is_some) {
        let (ia, ib) = (a.canonical_associate(), b.canonical_associate());
        if let Some(h) = heu_gcd(&ia, &ib, &va, budget)? {
            if va.iter().zip(&bounds).all(|(&v, d)| Some(h.degree_in(v)) == *d) {
                return Ok(h);
            }
        }
    }
    prs_gcd(a, b, &va, budget)
}

/// The gcd by contents and the subresultant PRS in the variable of least degree (the
/// fallback of [`mgcd`]; slow when coefficients swell, but unconditional).
fn prs_gcd(a: &MPoly, b: &MPoly, va: &[Var], budget: &Budget) -> Result<MPoly, BudgetExceeded> {
    let v = *va
        .iter()
        .min_by_key(|&&v| a.degree_in(v).max(b.degree_in(v)))
        .expect("non-constant polynomials have variables");
    // Step 1: contents (recursion on fewer variables) and primitive parts.
    let ca = content_raw(a, v, budget)?;
    let cb = content_raw(b, v, budget)?;
    let pa = a.exact_div(&ca).expect("invariant: the content divides");
    let pb = b.exact_div(&cb).expect("invariant: the content divides");
    let gc = mgcd(&ca, &cb, budget)?;
    // Step 2: the last non-zero member of the subresultant PRS of the primitive parts is an
    // associate of their gcd over the fraction field; its primitive part is the gcd.
    let (fa, fb) = (pa.coeffs_in(v), pb.coeffs_in(v));
    let (f, g) = if fa.len() >= fb.len() { (fa, fb) } else { (fb, fa) };
    let (rs, _) = subresultant_prs(&f, &g, budget)?;
    let last = rs.last().expect("at least two members");
    let pg = if last.len() <= 1 {
        MPoly::one()
    } else {
        let r = from_coeffs_in(last, v);
        let c = content_raw(&r, v, budget)?;
        r.exact_div(&c).expect("invariant: the content divides")
    };
    gc.mul_budgeted(&pg, budget)
}

/// Evaluation points for the variables other than the main one: small, deterministic, and
/// varied between attempts.
fn point(attempt: u64, i: usize) -> Rat {
    let x = (attempt * 7919 + i as u64 * 104_729) % 97;
    Rat::from_i64(x as i64 - 48)
}

/// An upper bound on `deg_v gcd(a, b)`: the degree of the gcd of the univariate images at
/// points where `lc_v(a)` does not vanish (the gcd's leading coefficient divides it, so its
/// degree survives). The least of two such images; `None` if no good point was found.
fn image_gcd_degree(a: &MPoly, b: &MPoly, v: Var, vars: &[Var], budget: &Budget) -> Result<Option<u32>, BudgetExceeded> {
    let lc = a.coeffs_in(v).pop().expect("non-zero");
    let mut best: Option<u32> = None;
    let mut good = 0;
    for attempt in 0..8u64 {
        budget.spend(STAGE, (a.len() + b.len()) as u64)?;
        let pts: Vec<(Var, Rat)> = vars.iter().enumerate().filter(|&(_, &w)| w != v).map(|(i, &w)| (w, point(attempt, i))).collect();
        let at: Vec<(Var, &Rat)> = pts.iter().map(|(w, t)| (*w, t)).collect();
        let lc_at = lc.subst_rats_budgeted(&at, STAGE, budget)?;
        let ea = a.subst_rats_budgeted(&at, STAGE, budget)?;
        let eb = b.subst_rats_budgeted(&at, STAGE, budget)?;
        if lc_at.is_zero() {
            continue;
        }
        let (Some(ua), Some(ub)) = (ea.to_upoly_budgeted(v, STAGE, budget)?, eb.to_upoly_budgeted(v, STAGE, budget)?) else { continue };
        let d = ua.gcd_budgeted(&ub, budget)?.degree().unwrap_or(0) as u32;
        best = Some(best.map_or(d, |b: u32| b.min(d)));
        good += 1;
        if good == 2 || d == 0 {
            break;
        }
    }
    Ok(best)
}

fn max_norm(p: &MPoly) -> Int {
    p.terms().map(|(_, c)| c.numer().abs()).max().unwrap_or_else(Int::zero)
}

/// The integer gcd of the coefficients.
fn int_content(p: &MPoly) -> Int {
    p.terms().fold(Int::zero(), |g, (_, c)| g.gcd(&c.numer()))
}

/// The heuristic gcd (Char, Geddes & Gonnet 1989; Geddes, Czapor, Labahn, *Algorithms for
/// Computer Algebra*, §7.7): evaluate the first variable at a large integer `xi`, recurse, and
/// read the gcd back from the `xi`-adic digits of the result. Given integer polynomials in
/// `vars`. Returns the full gcd (integer content included) when a reconstruction divides
/// both inputs, `None` after a few failed `xi`.
fn heu_gcd(f: &MPoly, g: &MPoly, vars: &[Var], budget: &Budget) -> Result<Option<MPoly>, BudgetExceeded> {
    budget.spend(STAGE, (f.len() + g.len()) as u64)?;
    if f.is_zero() || g.is_zero() {
        return Ok(None);
    }
    let (cf, cg) = (int_content(f), int_content(g));
    let c = cf.gcd(&cg);
    // Images can lose variables; one occurring on one side only ends the attempt (the
    // caller tries another evaluation point, and the PRS remains as the fallback).
    if f.as_constant().is_some() || g.as_constant().is_some() {
        return Ok(Some(MPoly::constant(Rat::from_int(c))));
    }
    let used: Vec<Var> = vars.iter().copied().filter(|&w| f.contains_var(w) || g.contains_var(w)).collect();
    if used.iter().any(|&w| !(f.contains_var(w) && g.contains_var(w))) {
        return Ok(None);
    }
    let Some((&v, rest)) = used.split_first() else {
        return Ok(Some(MPoly::constant(Rat::from_int(c))));
    };
    let f = f.scale(&Rat::new(Int::one(), cf));
    let g = g.scale(&Rat::new(Int::one(), cg));
    let mut xi = max_norm(&f).min(max_norm(&g)).shl(1) + Int::from(29);
    for _ in 0..6 {
        let x = Rat::from_int(xi.clone());
        let (ff, gg) = (f.subst_rat_budgeted(v, &x, STAGE, budget)?, g.subst_rat_budgeted(v, &x, STAGE, budget)?);
        if let Some(h) = heu_gcd(&ff, &gg, rest, budget)? {
            let big = reconstruct(&h, &xi, v);
            let k = int_content(&big);
            if !k.is_zero() {
                let cand = big.scale(&Rat::new(Int::one(), k));
                budget.spend(STAGE, (f.len() * cand.len() + g.len() * cand.len()) as u64)?;
                if f.exact_div(&cand).is_some() && g.exact_div(&cand).is_some() {
                    return Ok(Some(cand.scale(&Rat::from_int(c))));
                }
            }
        }
        xi = xi * Int::from(3) + Int::from(7);
    }
    Ok(None)
}

/// `H` with `H(xi) = h` and coefficients in `(-xi/2, xi/2]` (symmetric `xi`-adic digits), as a
/// polynomial in `v` over the variables of `h`.
fn reconstruct(h: &MPoly, xi: &Int, v: Var) -> MPoly {
    let half = xi.shr_floor(1);
    let mut out = Vec::new();
    for (m, c) in h.terms() {
        let mut c = c.numer();
        let mut e = 0u32;
        while !c.is_zero() {
            let (_, mut d) = c.div_rem(xi);
            if d.is_negative() {
                d += xi;
            }
            if d > half {
                d -= xi;
            }
            if !d.is_zero() {
                out.push((Rat::from_int(d.clone()), m.mul(&Monomial::var(v, e))));
            }
            c = (c - d).div_exact(xi);
            e += 1;
        }
    }
    MPoly::from_terms(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Mersenne reduction equals `%` on the whole input range it is used on (products of
    /// two residues, below 2^62), the extended-Euclid inverse is an inverse, and the cached
    /// primes are the ones the search finds.
    #[test]
    fn word_arithmetic_modulo_primes() {
        let mut state = 99u64;
        let mut next = move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            state
        };
        let edges = [0, 1, M31 - 1, M31, M31 + 1, (M31 - 1) * (M31 - 1), (1 << 62) - 1, 1 << 61, 2 * M31, M31 * M31 - 1];
        for x in edges.into_iter().chain((0..20000).map(|_| next() >> 2)) {
            assert_eq!(Mersenne31.red(x), x % M31, "{x}");
        }
        for p in primes().take(70) {
            assert!(is_prime_u32(p) && p < 1 << 31);
            for a in [1, 2, p - 1, next() % (p - 1) + 1] {
                assert_eq!(a * inv_mod(a, p) % p, 1, "{a} mod {p}");
                assert_eq!(Mersenne31.mul(a, inv_mod(a, M31)), 1, "{a} mod M31");
            }
        }
        let listed: Vec<u64> = primes().take(70).collect();
        let searched: Vec<u64> = (3..=M31).rev().step_by(2).filter(|&n| is_prime_u32(n)).take(70).collect();
        assert_eq!(listed, searched);
        // The specialised and the general remainder sequences give the same gcd.
        let mut a: Vec<u64> = (0..30).map(|_| next() % M31).collect();
        let mut b: Vec<u64> = (0..20).map(|_| next() % M31).collect();
        while a.last() == Some(&0) {
            a.pop();
        }
        while b.last() == Some(&0) {
            b.pop();
        }
        assert_eq!(gcd_mod_in(a.clone(), b.clone(), Mersenne31), gcd_mod_in(a, b, AnyPrime(M31)));
    }

    /// The heuristic path (with its certificate) and the PRS fallback agree.
    #[test]
    fn heuristic_and_prs_gcds_agree() {
        let vars = [Var::new("x"), Var::new("y"), Var::new("z")];
        let mut state = 12345u64;
        let mut next = move |m: u64| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) % m
        };
        let mut poly = |terms: u64, deg: u64| {
            let ts: Vec<(Rat, Monomial)> = (0..terms)
                .map(|_| {
                    let pairs: Vec<(Var, u32)> = vars.iter().map(|&v| (v, next(deg + 1) as u32)).collect();
                    (Rat::from_i64(next(11) as i64 - 5), Monomial::from_pairs(&pairs))
                })
                .collect();
            MPoly::from_terms(ts)
        };
        let budget = Budget::unlimited();
        let mut compared = 0;
        for _ in 0..40 {
            let c = poly(3, 1);
            let a = &poly(4, 2) * &c;
            let b = &poly(4, 2) * &c;
            if a.as_constant().is_some() || b.as_constant().is_some() {
                continue;
            }
            let va: Vec<Var> = vars.iter().copied().filter(|&v| a.contains_var(v) && b.contains_var(v)).collect();
            if va.len() < vars.len() || vars.iter().any(|&v| a.contains_var(v) != b.contains_var(v)) {
                continue;
            }
            let fast = a.gcd(&b);
            let slow = prs_gcd(&a, &b, &va, &budget).expect("unlimited").canonical_associate();
            assert_eq!(fast, slow, "gcd({a}, {b})");
            compared += 1;
        }
        assert!(compared >= 10, "only {compared} cases compared");
    }
}
