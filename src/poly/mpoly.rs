//! Sparse multivariate polynomials over Q.
//!
//! Canonical form: a map from monomials to non-zero rational coefficients. A monomial is a list
//! of `(variable, exponent)` pairs sorted by variable with every exponent positive; the empty
//! monomial is the constant term. Two equal polynomials have equal representations.

use crate::arith::Rat;
use crate::budget::{Budget, BudgetExceeded};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use super::{UPoly, Var};

/// A monomial `x1^e1 * ... * xk^ek`, sorted by variable, exponents positive.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Debug)]
pub struct Monomial(Vec<(Var, u32)>);

impl Monomial {
    pub fn one() -> Monomial {
        Monomial(Vec::new())
    }
    pub fn var(v: Var, e: u32) -> Monomial {
        if e == 0 {
            Monomial::one()
        } else {
            Monomial(vec![(v, e)])
        }
    }
    /// From arbitrary pairs (merged, sorted, zero exponents dropped).
    pub fn from_pairs(pairs: &[(Var, u32)]) -> Monomial {
        let mut m: BTreeMap<Var, u32> = BTreeMap::new();
        for &(v, e) in pairs {
            *m.entry(v).or_insert(0) += e;
        }
        Monomial(m.into_iter().filter(|&(_, e)| e > 0).collect())
    }
    pub fn pairs(&self) -> &[(Var, u32)] {
        &self.0
    }
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }
    pub fn degree(&self) -> u32 {
        self.0.iter().map(|&(_, e)| e).sum()
    }
    pub fn degree_in(&self, v: Var) -> u32 {
        self.0.iter().find(|&&(w, _)| w == v).map_or(0, |&(_, e)| e)
    }
    /// This monomial with variable `v` removed.
    pub fn without(&self, v: Var) -> Monomial {
        Monomial(self.0.iter().copied().filter(|&(w, _)| w != v).collect())
    }
    pub fn mul(&self, o: &Monomial) -> Monomial {
        let (a, b) = (&self.0, &o.0);
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            if a[i].0 == b[j].0 {
                out.push((a[i].0, a[i].1 + b[j].1));
                i += 1;
                j += 1;
            } else if a[i].0 < b[j].0 {
                out.push(a[i]);
                i += 1;
            } else {
                out.push(b[j]);
                j += 1;
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        Monomial(out)
    }
    /// Formatted in the grammar, variables sorted by name: `x^2*y`.
    pub fn format(&self) -> String {
        let mut ps: Vec<(&'static str, u32)> = self.0.iter().map(|&(v, e)| (v.name(), e)).collect();
        ps.sort();
        ps.iter().map(|&(n, e)| super::print::power(n, e)).collect::<Vec<_>>().join("*")
    }
}

/// A multivariate polynomial with rational coefficients.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
pub struct MPoly {
    terms: BTreeMap<Monomial, Rat>,
}

impl MPoly {
    /// Largest number of terms a product may have before it is refused (see [`MPoly::mul_budgeted`]).
    pub const MAX_TERMS: usize = 200_000;

    pub fn zero() -> MPoly {
        MPoly { terms: BTreeMap::new() }
    }
    pub fn one() -> MPoly {
        MPoly::constant(Rat::one())
    }
    pub fn constant(c: Rat) -> MPoly {
        let mut terms = BTreeMap::new();
        if !c.is_zero() {
            terms.insert(Monomial::one(), c);
        }
        MPoly { terms }
    }
    pub fn var(v: Var) -> MPoly {
        MPoly::term(Rat::one(), Monomial::var(v, 1))
    }
    pub fn term(c: Rat, m: Monomial) -> MPoly {
        let mut terms = BTreeMap::new();
        if !c.is_zero() {
            terms.insert(m, c);
        }
        MPoly { terms }
    }
    /// From `(coefficient, monomial)` pairs, summing repeats.
    pub fn from_terms(ts: impl IntoIterator<Item = (Rat, Monomial)>) -> MPoly {
        let mut p = MPoly::zero();
        for (c, m) in ts {
            p.add_term(c, m);
        }
        p
    }
    /// The univariate polynomial `u` in variable `v`.
    pub fn from_upoly(u: &UPoly, v: Var) -> MPoly {
        MPoly::from_terms(
            u.coeffs().iter().enumerate().map(|(k, c)| (c.clone(), Monomial::var(v, k as u32))),
        )
    }
    pub fn is_valid(&self) -> bool {
        self.terms.iter().all(|(m, c)| {
            !c.is_zero()
                && m.0.iter().all(|&(_, e)| e > 0)
                && m.0.windows(2).all(|w| w[0].0 < w[1].0)
        })
    }
    fn add_term(&mut self, c: Rat, m: Monomial) {
        if c.is_zero() {
            return;
        }
        use std::collections::btree_map::Entry;
        match self.terms.entry(m) {
            Entry::Vacant(e) => {
                e.insert(c);
            }
            Entry::Occupied(mut e) => {
                *e.get_mut() += c;
                if e.get().is_zero() {
                    e.remove();
                }
            }
        }
    }
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
    /// Number of terms.
    pub fn len(&self) -> usize {
        self.terms.len()
    }
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }
    /// Terms in canonical (internal) order.
    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, &Rat)> {
        self.terms.iter()
    }
    /// The value if the polynomial is constant.
    pub fn as_constant(&self) -> Option<Rat> {
        match self.terms.len() {
            0 => Some(Rat::zero()),
            1 => self.terms.get(&Monomial::one()).cloned(),
            _ => None,
        }
    }
    pub fn constant_term(&self) -> Rat {
        self.terms.get(&Monomial::one()).cloned().unwrap_or_else(Rat::zero)
    }
    /// The variables that occur, sorted by name.
    pub fn vars(&self) -> Vec<Var> {
        let s: BTreeSet<Var> = self.terms.keys().flat_map(|m| m.0.iter().map(|&(v, _)| v)).collect();
        let mut v: Vec<Var> = s.into_iter().collect();
        v.sort_by_key(|x| x.name());
        v
    }
    pub fn contains_var(&self, v: Var) -> bool {
        self.terms.keys().any(|m| m.degree_in(v) > 0)
    }
    pub fn degree_in(&self, v: Var) -> u32 {
        self.terms.keys().map(|m| m.degree_in(v)).max().unwrap_or(0)
    }
    /// Total degree (0 for constants and for zero).
    pub fn total_degree(&self) -> u32 {
        self.terms.keys().map(|m| m.degree()).max().unwrap_or(0)
    }
    pub fn scale(&self, k: &Rat) -> MPoly {
        if k.is_zero() {
            return MPoly::zero();
        }
        MPoly { terms: self.terms.iter().map(|(m, c)| (m.clone(), c * k)).collect() }
    }
    /// Product, refusing results past [`MPoly::MAX_TERMS`] and spending one step per term product.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial product"`.
    pub fn mul_budgeted(&self, o: &MPoly, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        budget.spend("polynomial product", (self.len() as u64).saturating_mul(o.len() as u64))?;
        let mut p = MPoly::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                p.add_term(c1 * c2, m1.mul(m2));
            }
            if p.len() > MPoly::MAX_TERMS {
                return Err(BudgetExceeded::new("polynomial product (too many terms)", MPoly::MAX_TERMS as u64));
            }
        }
        Ok(p)
    }
    /// `self^e` by repeated squaring under a budget.
    ///
    /// # Errors
    /// [`BudgetExceeded`] as for [`MPoly::mul_budgeted`].
    pub fn pow_budgeted(&self, e: u32, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        // A single term is cheap whatever the exponent.
        if self.len() == 1 {
            let (m, c) = self.terms.iter().next().expect("one term");
            let pairs: Vec<(Var, u32)> = m.0.iter().map(|&(v, k)| (v, k.saturating_mul(e))).collect();
            return Ok(MPoly::term(c.pow_u(e), Monomial::from_pairs(&pairs)));
        }
        let mut result = MPoly::one();
        let mut base = self.clone();
        let mut e = e;
        while e > 0 {
            if e & 1 == 1 {
                result = result.mul_budgeted(&base, budget)?;
            }
            e >>= 1;
            if e > 0 {
                base = base.mul_budgeted(&base, budget)?;
            }
        }
        Ok(result)
    }
    /// Unbudgeted power, for internal callers with small inputs.
    pub fn pow(&self, e: u32) -> MPoly {
        self.pow_budgeted(e, &Budget::unlimited()).expect("unlimited budget")
    }
    /// Value under an assignment; `None` if some variable is unassigned.
    pub fn eval(&self, value: &dyn Fn(Var) -> Option<Rat>) -> Option<Rat> {
        let mut cache: HashMap<(Var, u32), Rat> = HashMap::new();
        let mut acc = Rat::zero();
        for (m, c) in &self.terms {
            let mut t = c.clone();
            for &(v, e) in &m.0 {
                let p = match cache.get(&(v, e)) {
                    Some(p) => p.clone(),
                    None => {
                        let p = value(v)?.pow_u(e);
                        cache.insert((v, e), p.clone());
                        p
                    }
                };
                t *= p;
            }
            acc += t;
        }
        Some(acc)
    }
    /// Value under a map assignment.
    pub fn eval_map(&self, a: &HashMap<Var, Rat>) -> Option<Rat> {
        self.eval(&|v| a.get(&v).cloned())
    }
    /// Substitute the rational `r` for `v`.
    pub fn subst_rat(&self, v: Var, r: &Rat) -> MPoly {
        let mut p = MPoly::zero();
        for (m, c) in &self.terms {
            let e = m.degree_in(v);
            if e == 0 {
                p.add_term(c.clone(), m.clone());
            } else {
                p.add_term(c * &r.pow_u(e), m.without(v));
            }
        }
        p
    }
    /// Substitute the polynomial `q` for `v` (composition).
    pub fn subst(&self, v: Var, q: &MPoly) -> MPoly {
        let cs = self.coeffs_in(v);
        // Horner in q
        let mut acc = MPoly::zero();
        for c in cs.iter().rev() {
            acc = &(&acc * q) + c;
        }
        acc
    }
    /// Coefficients as a polynomial in `v`: `self = sum_k cs[k] v^k`, `cs` lowest first, the
    /// last non-zero (empty for zero).
    pub fn coeffs_in(&self, v: Var) -> Vec<MPoly> {
        let d = self.degree_in(v) as usize;
        if self.is_zero() {
            return Vec::new();
        }
        let mut cs = vec![MPoly::zero(); d + 1];
        for (m, c) in &self.terms {
            let e = m.degree_in(v) as usize;
            cs[e].add_term(c.clone(), m.without(v));
        }
        cs
    }
    /// The univariate polynomial in `v`, if no other variable occurs.
    pub fn to_upoly(&self, v: Var) -> Option<UPoly> {
        let mut c = vec![Rat::zero(); self.degree_in(v) as usize + 1];
        for (m, a) in &self.terms {
            let e = m.degree_in(v);
            if m.0.len() > usize::from(e > 0) {
                return None;
            }
            c[e as usize] = a.clone();
        }
        Some(UPoly::new(c))
    }
    /// Partial derivative in `v`.
    pub fn derivative(&self, v: Var) -> MPoly {
        let mut p = MPoly::zero();
        for (m, c) in &self.terms {
            let e = m.degree_in(v);
            if e == 0 {
                continue;
            }
            let rest = m.without(v).mul(&Monomial::var(v, e - 1));
            p.add_term(c * &Rat::from_i64(e as i64), rest);
        }
        p
    }
    /// Rename variables.
    pub fn rename(&self, f: &dyn Fn(Var) -> Var) -> MPoly {
        MPoly::from_terms(self.terms.iter().map(|(m, c)| {
            let pairs: Vec<(Var, u32)> = m.0.iter().map(|&(v, e)| (f(v), e)).collect();
            (c.clone(), Monomial::from_pairs(&pairs))
        }))
    }
    /// Terms sorted for printing: total degree descending, then by variable names.
    pub fn sorted_terms(&self) -> Vec<(&Monomial, &Rat)> {
        let mut ts: Vec<(&Monomial, &Rat)> = self.terms.iter().collect();
        ts.sort_by_cached_key(|(m, _)| {
            let mut ps: Vec<(&'static str, std::cmp::Reverse<u32>)> =
                m.0.iter().map(|&(v, e)| (v.name(), std::cmp::Reverse(e))).collect();
            ps.sort();
            (std::cmp::Reverse(m.degree()), ps)
        });
        ts
    }
}

impl Add for &MPoly {
    type Output = MPoly;
    fn add(self, o: &MPoly) -> MPoly {
        let mut p = self.clone();
        for (m, c) in &o.terms {
            p.add_term(c.clone(), m.clone());
        }
        p
    }
}
impl Sub for &MPoly {
    type Output = MPoly;
    fn sub(self, o: &MPoly) -> MPoly {
        let mut p = self.clone();
        for (m, c) in &o.terms {
            p.add_term(-c, m.clone());
        }
        p
    }
}
impl Mul for &MPoly {
    type Output = MPoly;
    fn mul(self, o: &MPoly) -> MPoly {
        let mut p = MPoly::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                p.add_term(c1 * c2, m1.mul(m2));
            }
        }
        p
    }
}
impl Neg for &MPoly {
    type Output = MPoly;
    fn neg(self) -> MPoly {
        MPoly { terms: self.terms.iter().map(|(m, c)| (m.clone(), -c)).collect() }
    }
}
impl Add for MPoly { type Output = MPoly; fn add(self, o: MPoly) -> MPoly { &self + &o } }
impl Sub for MPoly { type Output = MPoly; fn sub(self, o: MPoly) -> MPoly { &self - &o } }
impl Mul for MPoly { type Output = MPoly; fn mul(self, o: MPoly) -> MPoly { &self * &o } }
impl Neg for MPoly { type Output = MPoly; fn neg(self) -> MPoly { -&self } }

impl fmt::Display for MPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = String::new();
        for (m, c) in self.sorted_terms() {
            super::print::push_term(&mut out, c, &m.format());
        }
        if out.is_empty() {
            out.push('0');
        }
        f.write_str(&out)
    }
}
impl fmt::Debug for MPoly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "MPoly({})", self)
    }
}
