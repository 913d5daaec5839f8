//! Resultants, discriminants and principal subresultant coefficients.
//!
//! One generic engine over an integral domain `D` with exact division (`Domain`) serves three
//! coefficient rings: `Z` ([`ZPoly`]), `Q` via `Z` ([`UPoly`]: contents are split off first, so
//! the engine never sees a fraction) and `Q[other variables]` ([`MPoly`] in a chosen variable).
//!
//! # Definitions
//! For `f` of degree `n` and `g` of degree `m`, the `j`-th Sylvester matrix has `m - j` rows
//! `x^(m-j-1) f, ..., f` above `n - j` rows `x^(n-j-1) g, ..., g`, written in the columns of
//! `x^(n+m-j-1), ..., x^0`. The principal subresultant coefficient `psc_j(f, g)` is the
//! determinant of its first `n + m - 2j` columns, for `0 <= j <= min(n, m)`. So
//! `psc_0 = res(f, g)` (the Sylvester determinant), `psc_m = lc(g)^(n-m)` when `m < n`, and
//! `psc_n = 1` when `n = m` (an empty determinant). `psc_j != 0` exactly when `j` is the degree of
//! a polynomial in the Euclidean remainder sequence of `f` and `g` (and `j <= min(n, m)`), so
//! `deg gcd(f, g)` is the least `j` with `psc_j != 0`.
//!
//! Conventions at the edges: the resultant with a zero polynomial is 0; two non-zero constants
//! have resultant 1; the discriminant of the zero polynomial is 0 and of a non-zero constant 1,
//! otherwise `disc(f) = (-1)^(n(n-1)/2) res(f, f') / lc(f)`.
//!
//! # Algorithm
//! The subresultant polynomial remainder sequence (Collins 1967, Brown–Traub 1971; the
//! formulation with the scalars `c` as in Brown, "The subresultant PRS algorithm", ACM TOMS
//! 1978, Theorem 3): pseudo-remainders divided exactly by known factors, so coefficient growth
//! stays linear in the degree. The scalars produced are exactly the non-zero `psc_j`.

use crate::arith::{Int, Rat};
use crate::budget::{Budget, BudgetExceeded};

use super::{MPoly, UPoly, Var, ZPoly};

const STAGE: &str = "resultant";

/// An integral domain with exact division: the coefficient ring of the subresultant engine.
pub(crate) trait Domain: Clone + PartialEq {
    fn zero() -> Self;
    fn one() -> Self;
    fn is_zero(&self) -> bool;
    fn sub(&self, o: &Self) -> Self;
    fn mul(&self, o: &Self) -> Self;
    fn neg(&self) -> Self;
    /// `self / o` where `o` divides `self` (a caller bug otherwise).
    fn div_exact(&self, o: &Self) -> Self;
    /// Word operations of the product (or exact quotient) of `self` and `o` (see
    /// [`crate::budget::cost`]).
    fn cost_words(&self, o: &Self) -> u128;
    /// Product, charged by [`Domain::cost_words`] in `stage` before it is computed.
    fn mul_b(&self, o: &Self, budget: &Budget, stage: &'static str) -> Result<Self, BudgetExceeded> {
        budget.charge_words(stage, self.cost_words(o))?;
        Ok(self.mul(o))
    }
    fn pow_b(&self, e: u32, budget: &Budget, stage: &'static str) -> Result<Self, BudgetExceeded> {
        let mut result = Self::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                result = result.mul_b(&base, budget, stage)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.mul_b(&base, budget, stage)?;
            }
        }
        Ok(result)
    }
}

impl Domain for Int {
    fn zero() -> Int {
        Int::zero()
    }
    fn one() -> Int {
        Int::one()
    }
    fn is_zero(&self) -> bool {
        Int::is_zero(self)
    }
    fn sub(&self, o: &Int) -> Int {
        self - o
    }
    fn mul(&self, o: &Int) -> Int {
        self * o
    }
    fn neg(&self) -> Int {
        -self
    }
    fn div_exact(&self, o: &Int) -> Int {
        Int::div_exact(self, o)
    }
    fn cost_words(&self, o: &Int) -> u128 {
        // A big-integer operation also pays for its allocation and dispatch.
        8 + crate::budget::cost::mul(self.bit_len() as u64, o.bit_len() as u64)
    }
}

impl Domain for MPoly {
    fn zero() -> MPoly {
        MPoly::zero()
    }
    fn one() -> MPoly {
        MPoly::one()
    }
    fn is_zero(&self) -> bool {
        MPoly::is_zero(self)
    }
    fn sub(&self, o: &MPoly) -> MPoly {
        self - o
    }
    fn mul(&self, o: &MPoly) -> MPoly {
        self * o
    }
    fn neg(&self) -> MPoly {
        -self
    }
    fn div_exact(&self, o: &MPoly) -> MPoly {
        self.exact_div(o).expect("invariant: exact division in the subresultant sequence")
    }
    fn cost_words(&self, o: &MPoly) -> u128 {
        self.mul_cost_words(o)
    }
    fn mul_b(&self, o: &MPoly, budget: &Budget, stage: &'static str) -> Result<MPoly, BudgetExceeded> {
        self.mul_budgeted_in(o, stage, budget)
    }
}

impl Domain for ZPoly {
    fn zero() -> ZPoly {
        ZPoly::zero()
    }
    fn one() -> ZPoly {
        ZPoly::new(vec![Int::one()])
    }
    fn is_zero(&self) -> bool {
        ZPoly::is_zero(self)
    }
    fn sub(&self, o: &ZPoly) -> ZPoly {
        let (a, b) = (self.coeffs(), o.coeffs());
        let n = a.len().max(b.len());
        let zero = Int::zero();
        ZPoly::new((0..n).map(|i| a.get(i).unwrap_or(&zero) - b.get(i).unwrap_or(&zero)).collect())
    }
    fn mul(&self, o: &ZPoly) -> ZPoly {
        ZPoly::mul(self, o)
    }
    fn neg(&self) -> ZPoly {
        ZPoly::neg(self)
    }
    fn div_exact(&self, o: &ZPoly) -> ZPoly {
        ZPoly::div_exact(self, o).expect("invariant: exact division in the subresultant sequence")
    }
    fn cost_words(&self, o: &ZPoly) -> u128 {
        // What exact division (schoolbook) costs; products are charged by `mul_b` below.
        self.schoolbook_cost_words(o)
    }
    fn mul_b(&self, o: &ZPoly, budget: &Budget, stage: &'static str) -> Result<ZPoly, BudgetExceeded> {
        budget.charge_words(stage, self.mul_cost_words(o))?;
        Ok(ZPoly::mul(self, o))
    }
}

// ---------------------------------------------------------------------------------------------
// Dense polynomials over a domain: coefficient vectors, lowest degree first, no trailing zero.

pub(crate) fn trim<D: Domain>(v: &mut Vec<D>) {
    while v.last().is_some_and(|c| c.is_zero()) {
        v.pop();
    }
}

/// `lc(b)^(deg a - deg b + 1) a = q b + r` with `deg r < deg b` (`q = 0`, `r = a` when
/// `deg a < deg b`). Given `b` non-zero.
pub(crate) fn pseudo_div<D: Domain>(
    a: &[D],
    b: &[D],
    want_q: bool,
    budget: &Budget,
    stage: &'static str,
) -> Result<(Vec<D>, Vec<D>), BudgetExceeded> {
    let db = b.len().checked_sub(1).expect("invariant: pseudo-division by the zero polynomial");
    if a.len() <= db {
        return Ok((Vec::new(), a.to_vec()));
    }
    let da = a.len() - 1;
    let lcb = &b[db];
    let mut r: Vec<D> = a.to_vec();
    let mut q: Vec<D> = if want_q { vec![D::zero(); da - db + 1] } else { Vec::new() };
    let mut steps = 0u32;
    let total = (da - db + 1) as u32;
    // Step k: cancel the top coefficient of r against x^(k-db) b after scaling r by lc(b).
    while r.len() > db && !r.is_empty() {
        let k = r.len() - 1;
        let lr = r[k].clone();
        for c in r.iter_mut().take(k) {
            *c = c.mul_b(lcb, budget, stage)?;
        }
        for (j, bj) in b.iter().enumerate().take(db) {
            let t = lr.mul_b(bj, budget, stage)?;
            r[k - db + j] = r[k - db + j].sub(&t);
        }
        r.truncate(k);
        trim(&mut r);
        if want_q {
            for c in q.iter_mut() {
                *c = c.mul_b(lcb, budget, stage)?;
            }
            q[k - db] = lr;
        }
        steps += 1;
    }
    // Steps skipped because the degree dropped by more than one still owe their factor lc(b).
    if steps < total {
        let f = lcb.pow_b(total - steps, budget, stage)?;
        for c in r.iter_mut() {
            *c = c.mul_b(&f, budget, stage)?;
        }
        if want_q {
            for c in q.iter_mut() {
                *c = c.mul_b(&f, budget, stage)?;
            }
        }
    }
    trim(&mut q);
    Ok((q, r))
}

fn div_scalar<D: Domain>(v: &[D], k: &D, budget: &Budget) -> Result<Vec<D>, BudgetExceeded> {
    budget.charge_words(STAGE, v.iter().map(|c| c.cost_words(k)).sum())?;
    Ok(v.iter().map(|c| c.div_exact(k)).collect())
}

/// The subresultant PRS of `f`, `g` with `deg f >= deg g`, both non-zero: returns `(R, S)` where
/// `R = [f, g, R_2, ...]` ends with the last non-zero member and `S[i]` (for `i >= 1`) is the
/// principal subresultant coefficient `psc_(deg R[i])(f, g)`; `S[0] = 1` by convention.
pub(crate) fn subresultant_prs<D: Domain>(
    f: &[D],
    g: &[D],
    budget: &Budget,
) -> Result<(Vec<Vec<D>>, Vec<D>), BudgetExceeded> {
    debug_assert!(!f.is_empty() && !g.is_empty() && f.len() >= g.len());
    let mut rs: Vec<Vec<D>> = vec![f.to_vec(), g.to_vec()];
    let mut m = g.len() - 1;
    let mut d = (f.len() - g.len()) as u32;
    // Step 1: the first pseudo-remainder carries the sign (-1)^(d+1).
    let (_, mut h) = pseudo_div(f, g, false, budget, STAGE)?;
    if d % 2 == 0 {
        h = h.iter().map(|c| c.neg()).collect();
    }
    let mut lc = g[g.len() - 1].clone();
    let mut c = lc.pow_b(d, budget, STAGE)?;
    let mut ss: Vec<D> = vec![D::one(), c.clone()];
    c = c.neg();
    // Step 2: each later pseudo-remainder is divided exactly by -lc * c^d (Brown, Thm. 3).
    while !h.is_empty() {
        let k = h.len() - 1;
        rs.push(h);
        let fi = &rs[rs.len() - 2];
        let gi = &rs[rs.len() - 1];
        d = (m - k) as u32;
        m = k;
        let b = lc.neg().mul_b(&c.pow_b(d, budget, STAGE)?, budget, STAGE)?;
        let (_, r) = pseudo_div(fi, gi, false, budget, STAGE)?;
        h = div_scalar(&r, &b, budget)?;
        lc = gi[gi.len() - 1].clone();
        if d > 1 {
            let q = c.pow_b(d - 1, budget, STAGE)?;
            c = lc.neg().pow_b(d, budget, STAGE)?.div_exact(&q);
        } else {
            c = lc.neg();
        }
        ss.push(c.neg());
    }
    Ok((rs, ss))
}

fn sign_pow(e: usize) -> bool {
    // true when (-1)^e = -1
    e % 2 == 1
}

/// `psc_0..=psc_min(deg f, deg g)` of non-zero `f`, `g` (any degrees).
pub(crate) fn psc<D: Domain>(f: &[D], g: &[D], budget: &Budget) -> Result<Vec<D>, BudgetExceeded> {
    if f.is_empty() || g.is_empty() {
        return Ok(Vec::new());
    }
    let (n, m) = (f.len() - 1, g.len() - 1);
    let swap = n < m;
    let (a, b) = if swap { (g, f) } else { (f, g) };
    let (rs, ss) = subresultant_prs(a, b, budget)?;
    let lo = n.min(m);
    let mut out = vec![D::zero(); lo + 1];
    for (r, s) in rs.iter().zip(ss.iter()).skip(1) {
        let j = r.len() - 1;
        // Exchanging f and g permutes m - j rows past n - j rows.
        out[j] = if swap && sign_pow((n - j) * (m - j)) { s.neg() } else { s.clone() };
    }
    Ok(out)
}

/// `res(f, g)`; zero if either is zero, 1 for two non-zero constants.
pub(crate) fn resultant<D: Domain>(f: &[D], g: &[D], budget: &Budget) -> Result<D, BudgetExceeded> {
    if f.is_empty() || g.is_empty() {
        return Ok(D::zero());
    }
    let (n, m) = (f.len() - 1, g.len() - 1);
    if m == 0 {
        return g[0].pow_b(n as u32, budget, STAGE);
    }
    if n == 0 {
        return f[0].pow_b(m as u32, budget, STAGE);
    }
    let swap = n < m;
    let (a, b) = if swap { (g, f) } else { (f, g) };
    let (rs, ss) = subresultant_prs(a, b, budget)?;
    let last = rs.last().expect("at least two members");
    if last.len() > 1 {
        return Ok(D::zero());
    }
    let s = ss.last().expect("aligned with rs").clone();
    Ok(if swap && sign_pow(n * m) { s.neg() } else { s })
}

fn derivative<D: Domain>(f: &[D], of_int: impl Fn(u64) -> D) -> Vec<D> {
    let mut d: Vec<D> = f.iter().enumerate().skip(1).map(|(k, c)| c.mul(&of_int(k as u64))).collect();
    trim(&mut d);
    d
}

/// `disc(f)`; zero for zero, one for a non-zero constant.
pub(crate) fn discriminant<D: Domain>(
    f: &[D],
    of_int: impl Fn(u64) -> D,
    budget: &Budget,
) -> Result<D, BudgetExceeded> {
    if f.is_empty() {
        return Ok(D::zero());
    }
    let n = f.len() - 1;
    if n == 0 {
        return Ok(D::one());
    }
    let df = derivative(f, of_int);
    let r = resultant(f, &df, budget)?;
    let q = r.div_exact(&f[n]);
    Ok(if sign_pow(n * (n - 1) / 2) { q.neg() } else { q })
}

// ---------------------------------------------------------------------------------------------
// ZPoly

impl ZPoly {
    /// The resultant over Z (the Sylvester determinant).
    ///
    /// Given `self`, `o`. Returns `res(self, o)`: 0 if either is zero, 1 if both are non-zero
    /// constants, `c^n` for a constant `c` against degree `n`.
    ///
    /// ```
    /// use qeplan::poly::ZPoly;
    /// use qeplan::arith::Int;
    /// // res(x^2 - 2, x - 1) = (1)^2 - 2 = -1
    /// let r = ZPoly::from_i64s(&[-2, 0, 1]).resultant(&ZPoly::from_i64s(&[-1, 1]));
    /// assert_eq!(r, Int::from(-1));
    /// ```
    ///
    /// # Complexity
    /// `O(n^2)` coefficient operations on numbers of `O(n (bits + log n))` bits (subresultant PRS).
    pub fn resultant(&self, o: &ZPoly) -> Int {
        self.resultant_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::resultant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn resultant_budgeted(&self, o: &ZPoly, budget: &Budget) -> Result<Int, BudgetExceeded> {
        resultant(self.coeffs(), o.coeffs(), budget)
    }
    /// `disc(self) = (-1)^(n(n-1)/2) res(self, self') / lc(self)`; 0 for zero, 1 for constants.
    pub fn discriminant(&self) -> Int {
        discriminant(self.coeffs(), Int::from, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::discriminant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn discriminant_budgeted(&self, budget: &Budget) -> Result<Int, BudgetExceeded> {
        discriminant(self.coeffs(), Int::from, budget)
    }
    /// Principal subresultant coefficients `[psc_0, ..., psc_k]`, `k = min(deg self, deg o)`
    /// (see the module header for the definition); empty if either is zero.
    pub fn subresultant_coeffs(&self, o: &ZPoly) -> Vec<Int> {
        psc(self.coeffs(), o.coeffs(), &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`ZPoly::subresultant_coeffs`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn subresultant_coeffs_budgeted(&self, o: &ZPoly, budget: &Budget) -> Result<Vec<Int>, BudgetExceeded> {
        psc(self.coeffs(), o.coeffs(), budget)
    }
}

// ---------------------------------------------------------------------------------------------
// UPoly: split off the rational contents, work over Z, put the contents back.

impl UPoly {
    /// The resultant over Q (the Sylvester determinant), computed over Z.
    ///
    /// Given `self`, `o`. Returns `res(self, o)` with the conventions of the module header.
    ///
    /// ```
    /// use qeplan::poly::UPoly;
    /// use qeplan::arith::Rat;
    /// // res(x^2 + 1, 2x) = 2^2 * (0^2 + 1) = 4
    /// assert_eq!(UPoly::from_i64s(&[1, 0, 1]).resultant(&UPoly::from_i64s(&[0, 2])), Rat::from_i64(4));
    /// ```
    pub fn resultant(&self, o: &UPoly) -> Rat {
        self.resultant_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::resultant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn resultant_budgeted(&self, o: &UPoly, budget: &Budget) -> Result<Rat, BudgetExceeded> {
        let (Some(n), Some(m)) = (self.degree(), o.degree()) else {
            return Ok(Rat::zero());
        };
        let (ca, za) = self.to_primitive_z();
        let (cb, zb) = o.to_primitive_z();
        let r = resultant(za.coeffs(), zb.coeffs(), budget)?;
        Ok(Rat::from_int(r) * ca.pow_u(m as u32) * cb.pow_u(n as u32))
    }
    /// `disc(self)` over Q with the conventions of the module header.
    ///
    /// ```
    /// use qeplan::poly::UPoly;
    /// use qeplan::arith::Rat;
    /// // disc(a x^2 + b x + c) = b^2 - 4ac
    /// assert_eq!(UPoly::from_i64s(&[3, 5, 2]).discriminant(), Rat::from_i64(25 - 24));
    /// ```
    pub fn discriminant(&self) -> Rat {
        self.discriminant_budgeted(&Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::discriminant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn discriminant_budgeted(&self, budget: &Budget) -> Result<Rat, BudgetExceeded> {
        let Some(n) = self.degree() else { return Ok(Rat::zero()) };
        if n == 0 {
            return Ok(Rat::one());
        }
        let (c, z) = self.to_primitive_z();
        let d = discriminant(z.coeffs(), Int::from, budget)?;
        Ok(Rat::from_int(d) * c.pow_u(2 * n as u32 - 2))
    }
    /// Principal subresultant coefficients `[psc_0, ..., psc_k]`, `k = min(deg self, deg o)`,
    /// over Q; empty if either is zero.
    pub fn subresultant_coeffs(&self, o: &UPoly) -> Vec<Rat> {
        self.subresultant_coeffs_budgeted(o, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`UPoly::subresultant_coeffs`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn subresultant_coeffs_budgeted(&self, o: &UPoly, budget: &Budget) -> Result<Vec<Rat>, BudgetExceeded> {
        let (Some(n), Some(m)) = (self.degree(), o.degree()) else {
            return Ok(Vec::new());
        };
        let (ca, za) = self.to_primitive_z();
        let (cb, zb) = o.to_primitive_z();
        let ps = psc(za.coeffs(), zb.coeffs(), budget)?;
        // psc_j is homogeneous of degree m - j in f's coefficients and n - j in g's.
        Ok(ps
            .into_iter()
            .enumerate()
            .map(|(j, s)| Rat::from_int(s) * ca.pow_u((m - j) as u32) * cb.pow_u((n - j) as u32))
            .collect())
    }
}

// ---------------------------------------------------------------------------------------------
// MPoly: coefficients in Q[other variables].

impl MPoly {
    /// The resultant with respect to `v`, a polynomial in the other variables.
    ///
    /// Given `self`, `o` and a variable `v` (which need not occur). Returns `res_v(self, o)`
    /// with the conventions of the module header, degrees taken in `v`.
    ///
    /// ```
    /// use qeplan::poly::{MPoly, Var};
    /// let (x, y) = (Var::new("x"), Var::new("y"));
    /// let (px, py) = (MPoly::var(x), MPoly::var(y));
    /// // res_y(x^2 + y^2 - 1, y - x) = 2x^2 - 1
    /// let circle = &(&(&px * &px) + &(&py * &py)) - &MPoly::one();
    /// let r = circle.resultant(&(&py - &px), y);
    /// assert_eq!(r.to_string(), "2*x^2 - 1");
    /// ```
    pub fn resultant(&self, o: &MPoly, v: Var) -> MPoly {
        self.resultant_budgeted(o, v, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::resultant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"` (or a product with too many terms).
    pub fn resultant_budgeted(&self, o: &MPoly, v: Var, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        if let Some(u) = bivariate(&[self, o], v) {
            let ((lf, f), (lg, g)) = (dense_z(self, v, u, budget)?, dense_z(o, v, u, budget)?);
            let r = resultant(&f, &g, budget)?;
            // res is homogeneous of degree deg g in f's coefficients and deg f in g's.
            let (n, m) = (f.len().saturating_sub(1) as u32, g.len().saturating_sub(1) as u32);
            return Ok(from_dense_z(&r, u, &(lf.pow(m) * lg.pow(n))));
        }
        resultant(&self.coeffs_in(v), &o.coeffs_in(v), budget)
    }
    /// The discriminant with respect to `v`: `(-1)^(n(n-1)/2) res_v(p, dp/dv) / lc_v(p)`, where
    /// `n = deg_v p`; 0 for zero, 1 when `v` does not occur.
    pub fn discriminant(&self, v: Var) -> MPoly {
        self.discriminant_budgeted(v, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::discriminant`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn discriminant_budgeted(&self, v: Var, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        if let Some(u) = bivariate(&[self], v) {
            let (l, f) = dense_z(self, v, u, budget)?;
            let d = discriminant(&f, |k| ZPoly::new(vec![Int::from(k)]), budget)?;
            // disc is homogeneous of degree 2 deg f - 2 in the coefficients.
            let n = f.len().saturating_sub(1) as u32;
            return Ok(from_dense_z(&d, u, &l.pow((2 * n).saturating_sub(2))));
        }
        discriminant(&self.coeffs_in(v), |k| MPoly::constant(Rat::from_i64(k as i64)), budget)
    }
    /// Principal subresultant coefficients in `v`, `[psc_0, ..., psc_k]` with
    /// `k = min(deg_v self, deg_v o)`; empty if either is zero.
    pub fn subresultant_coeffs(&self, o: &MPoly, v: Var) -> Vec<MPoly> {
        self.subresultant_coeffs_budgeted(o, v, &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::subresultant_coeffs`] under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"resultant"`.
    pub fn subresultant_coeffs_budgeted(&self, o: &MPoly, v: Var, budget: &Budget) -> Result<Vec<MPoly>, BudgetExceeded> {
        if let Some(u) = bivariate(&[self, o], v) {
            let ((lf, f), (lg, g)) = (dense_z(self, v, u, budget)?, dense_z(o, v, u, budget)?);
            let ps = psc(&f, &g, budget)?;
            // psc_j is homogeneous of degree deg g - j in f's coefficients and deg f - j in g's.
            let (n, m) = (f.len().saturating_sub(1) as u32, g.len().saturating_sub(1) as u32);
            return Ok(ps.iter().enumerate().map(|(j, s)| from_dense_z(s, u, &(lf.pow(m - j as u32) * lg.pow(n - j as u32)))).collect());
        }
        psc(&self.coeffs_in(v), &o.coeffs_in(v), budget)
    }
}

/// The one variable other than `v` that the polynomials have, if they have exactly one: the
/// coefficients in `v` are then univariate and the engine runs on dense integer polynomials
/// ([`ZPoly`]), far cheaper than sparse rational ones (a bivariate discriminant of degree 14 in
/// each variable: 1.7 s as `MPoly`, see the CAD section of the README).
fn bivariate(ps: &[&MPoly], v: Var) -> Option<Var> {
    let mut other = None;
    for p in ps {
        for u in p.vars() {
            if u == v {
                continue;
            }
            match other {
                None => other = Some(u),
                Some(w) if w == u => {}
                Some(_) => return None,
            }
        }
    }
    other
}

/// `p`'s coefficients in `v` as integer polynomials in `u` (lowest degree first), after
/// multiplying `p` by the least common denominator `l` of its coefficients: `(l, coeffs)`.
fn dense_z(p: &MPoly, v: Var, u: Var, budget: &Budget) -> Result<(Int, Vec<ZPoly>), BudgetExceeded> {
    let terms = p.len() as u128;
    let bits = p.max_bits();
    let dv = p.degree_in(v) as usize;
    let du = p.degree_in(u) as usize;
    budget.alloc(STAGE, (dv as u128 + 1) * (du as u128 + 1) * (2 + u128::from(crate::budget::cost::limbs(2 * bits))))?;
    budget.charge_words(STAGE, terms * (4 + 3 * crate::budget::cost::mul(bits, bits)))?;
    let l = p.denominator_lcm();
    let mut rows = vec![vec![Int::zero(); du + 1]; dv + 1];
    for (m, c) in p.terms() {
        let n = (c.numer() * l.clone()).div_exact(&c.denom());
        rows[m.degree_in(v) as usize][m.degree_in(u) as usize] = n;
    }
    let mut out: Vec<ZPoly> = rows.into_iter().map(ZPoly::new).collect();
    trim(&mut out);
    Ok((l, out))
}

/// The polynomial `z(u) / d`.
fn from_dense_z(z: &ZPoly, u: Var, d: &Int) -> MPoly {
    MPoly::from_terms(z.coeffs().iter().enumerate().filter(|(_, c)| !c.is_zero()).map(|(k, c)| (Rat::new(c.clone(), d.clone()), super::Monomial::var(u, k as u32))))
}
