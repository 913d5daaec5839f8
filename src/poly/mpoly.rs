//! Sparse multivariate polynomials over Q.
//!
//! Canonical form: a map from monomials to non-zero rational coefficients. A monomial is a list
//! of `(variable, exponent)` pairs sorted by variable with every exponent positive; the empty
//! monomial is the constant term. Two equal polynomials have equal representations.

use crate::arith::Rat;
use crate::budget::{cost, Budget, BudgetExceeded, MAX_DEGREE, WORDS_PER_STEP};
use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use super::{UPoly, Var};

/// A monomial `x1^e1 * ... * xk^ek`, sorted by variable, exponents positive.
///
/// Up to [`Monomial::INLINE`] pairs are stored in place, more on the heap: the monomials of QE
/// problems rarely have more than four variables, and a heap vector per term made every
/// polynomial clone, product and drop one allocation per term (allocation was about a third of
/// a QE run's instructions). Comparisons, hashing and printing see only [`Monomial::pairs`], so
/// the two representations are indistinguishable (and a monomial of at most
/// [`Monomial::INLINE`] pairs is always stored in place).
#[derive(Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Monomial(Small<(Var, u32)>);

/// Pairs stored in place, at most this many ([`Monomial::INLINE`]).
const INLINE: usize = 4;

/// Up to [`INLINE`] items in place, more on the heap, and always in place when they fit (so
/// each sequence has one representation). Equality, order (lexicographic, as a vector's) and
/// hashing are the slice's. Used by monomials and by their print keys.
#[derive(Clone)]
enum Small<T: Copy> {
    Inline(u8, [T; INLINE]),
    Heap(Vec<T>),
}

impl<T: Copy> Small<T> {
    /// Empty, with room for `n` items; `fill` pads the unused slots (never read).
    fn with_capacity(n: usize, fill: T) -> Small<T> {
        if n <= INLINE {
            Small::Inline(0, [fill; INLINE])
        } else {
            Small::Heap(Vec::with_capacity(n))
        }
    }
    fn from_slice(xs: &[T], fill: T) -> Small<T> {
        if xs.len() <= INLINE {
            let mut a = [fill; INLINE];
            a[..xs.len()].copy_from_slice(xs);
            Small::Inline(xs.len() as u8, a)
        } else {
            Small::Heap(xs.to_vec())
        }
    }
    fn as_slice(&self) -> &[T] {
        match self {
            Small::Inline(n, a) => &a[..usize::from(*n)],
            Small::Heap(v) => v,
        }
    }
    fn as_mut_slice(&mut self) -> &mut [T] {
        match self {
            Small::Inline(n, a) => &mut a[..usize::from(*n)],
            Small::Heap(v) => v,
        }
    }
    #[inline]
    fn push(&mut self, x: T) {
        match self {
            Small::Inline(n, a) if usize::from(*n) < INLINE => {
                a[usize::from(*n)] = x;
                *n += 1;
            }
            Small::Inline(_, a) => {
                let mut v = Vec::with_capacity(2 * INLINE);
                v.extend_from_slice(a);
                v.push(x);
                *self = Small::Heap(v);
            }
            Small::Heap(v) => v.push(x),
        }
    }
    fn extend_from_slice(&mut self, xs: &[T]) {
        for &x in xs {
            self.push(x);
        }
    }
    /// In place again when the items fit (a heap vector reserved larger than needed).
    fn canonical(self, fill: T) -> Small<T> {
        match self {
            Small::Heap(v) if v.len() <= INLINE => Small::from_slice(&v, fill),
            s => s,
        }
    }
}

impl<T: Copy + PartialEq> PartialEq for Small<T> {
    fn eq(&self, o: &Small<T>) -> bool {
        self.as_slice() == o.as_slice()
    }
}

impl<T: Copy + Eq> Eq for Small<T> {}

impl<T: Copy + Ord> PartialOrd for Small<T> {
    fn partial_cmp(&self, o: &Small<T>) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}

impl<T: Copy + Ord> Ord for Small<T> {
    fn cmp(&self, o: &Small<T>) -> std::cmp::Ordering {
        self.as_slice().cmp(o.as_slice())
    }
}

impl<T: Copy + std::hash::Hash> std::hash::Hash for Small<T> {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        self.as_slice().hash(h);
    }
}

const FILL: (Var, u32) = (Var::FILLER, 0);

impl Default for Monomial {
    fn default() -> Monomial {
        Monomial::one()
    }
}

impl fmt::Debug for Monomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_tuple("Monomial").field(&self.pairs()).finish()
    }
}

impl FromIterator<(Var, u32)> for Monomial {
    /// Pairs already sorted by variable with positive exponents (the invariant is the caller's).
    fn from_iter<I: IntoIterator<Item = (Var, u32)>>(it: I) -> Monomial {
        let it = it.into_iter();
        let mut b = Small::with_capacity(it.size_hint().0, FILL);
        for p in it {
            b.push(p);
        }
        Monomial(b.canonical(FILL))
    }
}

impl Monomial {
    /// Pairs stored in place (without a heap allocation), at most.
    pub const INLINE: usize = INLINE;

    pub fn one() -> Monomial {
        Monomial(Small::with_capacity(0, FILL))
    }
    pub fn var(v: Var, e: u32) -> Monomial {
        if e == 0 {
            Monomial::one()
        } else {
            Monomial(Small::from_slice(&[(v, e)], FILL))
        }
    }
    /// From arbitrary pairs (merged, sorted, zero exponents dropped).
    pub fn from_pairs(pairs: &[(Var, u32)]) -> Monomial {
        if let [(v, e)] = *pairs {
            return Monomial::var(v, e);
        }
        let mut m: BTreeMap<Var, u32> = BTreeMap::new();
        for &(v, e) in pairs {
            *m.entry(v).or_insert(0) += e;
        }
        m.into_iter().filter(|&(_, e)| e > 0).collect()
    }
    pub fn pairs(&self) -> &[(Var, u32)] {
        self.0.as_slice()
    }
    pub fn is_one(&self) -> bool {
        self.pairs().is_empty()
    }
    pub fn degree(&self) -> u32 {
        self.pairs().iter().map(|&(_, e)| e).sum()
    }
    pub fn degree_in(&self, v: Var) -> u32 {
        self.pairs().iter().find(|&&(w, _)| w == v).map_or(0, |&(_, e)| e)
    }
    /// This monomial with variable `v` removed.
    pub fn without(&self, v: Var) -> Monomial {
        self.pairs().iter().copied().filter(|&(w, _)| w != v).collect()
    }
    /// The product, for callers that know no exponent can pass [`MAX_DEGREE`] (e.g. the
    /// factors have disjoint variables, or one is a part of a monomial that exists).
    pub fn mul(&self, o: &Monomial) -> Monomial {
        self.checked_mul(o).expect("invariant: a monomial product within the degree limit")
    }
    /// The product, or `Err(e)` with the first exponent `e` past [`MAX_DEGREE`] (computed
    /// without wrapping).
    pub fn checked_mul(&self, o: &Monomial) -> Result<Monomial, u64> {
        let (a, b) = (self.pairs(), o.pairs());
        let mut out = Small::with_capacity(a.len() + b.len(), FILL);
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            if a[i].0 == b[j].0 {
                let e = u64::from(a[i].1) + u64::from(b[j].1);
                if e > u64::from(MAX_DEGREE) {
                    return Err(e);
                }
                out.push((a[i].0, e as u32));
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
        Ok(Monomial(out.canonical(FILL)))
    }
    /// Largest exponent of any variable (0 for the constant monomial).
    pub fn max_exponent(&self) -> u32 {
        self.pairs().iter().map(|&(_, e)| e).max().unwrap_or(0)
    }
    /// Formatted in the grammar, variables sorted by name: `x^2*y`.
    pub fn format(&self) -> String {
        let mut s = String::new();
        self.write_to(&mut s);
        s
    }
    /// [`Monomial::format`] appended to `out`.
    pub(crate) fn write_to(&self, out: &mut String) {
        let mut write = |i: usize, n: &str, e: u32| {
            if i > 0 {
                out.push('*');
            }
            super::print::push_power(out, n, e);
        };
        if let [(v, e)] = *self.pairs() {
            return write(0, v.name(), e);
        }
        let mut ps: Vec<(&'static str, u32)> = self.pairs().iter().map(|&(v, e)| (v.name(), e)).collect();
        ps.sort();
        for (i, &(n, e)) in ps.iter().enumerate() {
            write(i, n, e);
        }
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
                && m.pairs().iter().all(|&(_, e)| e > 0)
                && m.pairs().windows(2).all(|w| w[0].0 < w[1].0)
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
    /// The positive lcm of the coefficients' denominators (1 for integer coefficients).
    pub fn denominator_lcm(&self) -> crate::arith::Int {
        let mut l = crate::arith::Int::one();
        for c in self.terms.values() {
            if !c.is_integer() {
                l = l.lcm(&c.denom());
            }
        }
        l
    }
    /// The terms, moved out (in monomial order).
    pub(crate) fn into_terms(self) -> impl Iterator<Item = (Monomial, Rat)> {
        self.terms.into_iter()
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
        // Few variables per polynomial: a vector with a linear membership test, and the names
        // (behind the interner's lock) looked up once per variable for the sort.
        let mut v: Vec<Var> = Vec::new();
        for m in self.terms.keys() {
            for &(w, _) in m.pairs() {
                if !v.contains(&w) {
                    v.push(w);
                }
            }
        }
        v.sort_by_cached_key(|x| x.name());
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
    /// Largest coefficient size in bits (see [`Rat::bit_len`]; 0 for zero).
    pub fn max_bits(&self) -> u64 {
        self.terms.values().map(|c| c.bit_len() as u64).max().unwrap_or(0)
    }
    /// Largest exponent of any variable in any term.
    pub fn max_exponent(&self) -> u32 {
        self.terms.keys().map(Monomial::max_exponent).max().unwrap_or(0)
    }
    /// Product, charged before it is built: the coefficient products by their limb counts
    /// ([`cost::poly_mul`], numerators and denominators), the term products and their
    /// insertions by `TERM_OP_WORDS` each, and the result's memory by its estimated size;
    /// results past [`MPoly::MAX_TERMS`] terms or [`MAX_DEGREE`] in a variable are refused.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial product"` (also for a degree too large).
    pub fn mul_budgeted(&self, o: &MPoly, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        self.mul_budgeted_in(o, "polynomial product", budget)
    }
    /// Word operations [`MPoly::mul_budgeted`] charges for `self * o`.
    pub fn mul_cost_words(&self, o: &MPoly) -> u128 {
        mul_words(coefficient_factor(self, o), self.len() as u64, self.max_bits(), o.len() as u64, o.max_bits())
    }
    /// [`MPoly::mul_budgeted`] charged to `stage`.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn mul_budgeted_in(&self, o: &MPoly, stage: &'static str, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        let (la, lb) = (self.len() as u64, o.len() as u64);
        if la == 0 || lb == 0 {
            return Ok(MPoly::zero());
        }
        let (ba, bb) = (self.max_bits(), o.max_bits());
        let pairs = u128::from(la) * u128::from(lb);
        budget.charge_words(stage, mul_words(coefficient_factor(self, o), la, ba, lb, bb))?;
        let terms = pairs.min(MPoly::MAX_TERMS as u128 + 1);
        budget.alloc(stage, terms * term_words(ba.saturating_add(bb)))?;
        let mut p = MPoly::zero();
        for (m1, c1) in &self.terms {
            for (m2, c2) in &o.terms {
                let m = m1.checked_mul(m2).map_err(|d| BudgetExceeded::degree_too_large(stage, budget.limit(), d))?;
                p.add_term(c1 * c2, m);
            }
            if p.len() > MPoly::MAX_TERMS {
                return Err(BudgetExceeded::new("polynomial product (too many terms)", MPoly::MAX_TERMS as u64));
            }
        }
        Ok(p)
    }
    /// `self^e` by repeated squaring under a budget (each product charged as in
    /// [`MPoly::mul_budgeted`]); a single term's power is charged by its coefficient's size.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in stage `"polynomial power"` for a degree past [`MAX_DEGREE`] or a
    /// coefficient too large, else as for [`MPoly::mul_budgeted`].
    pub fn pow_budgeted(&self, e: u32, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        const STAGE: &str = "polynomial power";
        if e == 0 {
            return Ok(MPoly::one());
        }
        // Checked before any product: the result's degree in some variable.
        budget.degree(STAGE, u128::from(self.max_exponent()) * u128::from(e))?;
        // A single term is cheap whatever the exponent, but for its coefficient.
        if self.len() == 1 {
            let (m, c) = self.terms.iter().next().expect("one term");
            let bits = u128::from(c.bit_len() as u64) * u128::from(e);
            let bits = u64::try_from(bits).unwrap_or(u64::MAX);
            budget.alloc(STAGE, 2 * u128::from(cost::limbs(bits)))?;
            // Repeated squaring: the last squaring dominates; the geometric sum at most doubles it.
            budget.charge_words(STAGE, 4 * cost::mul(bits / 2, bits / 2))?;
            let pairs: Vec<(Var, u32)> = m.pairs().iter().map(|&(v, k)| (v, k * e)).collect();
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
    /// Bounds on `self^e` known before any product is computed, for callers that refuse a
    /// power that cannot fit (the parser, with a message naming the bound) rather than spend
    /// budget on the first squarings of one that cannot finish.
    ///
    /// Given `e >= 1`; returns [`PowBounds`] such that `self^e` has at most `terms` terms and no
    /// numerator or denominator of more than `bits` bits, and `steps` estimates from below what
    /// [`MPoly::pow_budgeted`]'s products are charged by [`MPoly::mul_budgeted`]'s cost model:
    /// every intermediate power of the repeated squaring counted with as many terms as the bound
    /// allows (dense powers of generic polynomials have them) and coefficients no larger than
    /// the base's (they grow), so a power refused on `steps` would not finish in that budget.
    pub fn pow_bounds(&self, e: u32) -> PowBounds {
        let factor = coefficient_factor(self, self);
        let bits = self.max_bits();
        // Term counts past the limit are clamped: mul_budgeted refuses such products anyway.
        let terms = |k: u32| pow_term_bound(self, k).min(MPoly::MAX_TERMS as f64 + 1.0) as u64;
        let product = |j: u32, k: u32| mul_words(factor, terms(j), bits, terms(k), bits) as f64 / WORDS_PER_STEP as f64;
        // Step 1: the products of repeated squaring, as in pow_budgeted.
        let mut steps = 0.0;
        let (mut result, mut base, mut rest) = (0u32, 1u32, e);
        while rest > 0 {
            if rest & 1 == 1 {
                if result > 0 {
                    steps += product(result, base);
                }
                result += base;
            }
            rest >>= 1;
            if rest > 0 {
                steps += product(base, base);
                base *= 2;
            }
        }
        PowBounds { terms: pow_term_bound(self, e), bits: coefficient_growth(self).saturating_mul(u64::from(e)), steps }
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
            for &(v, e) in m.pairs() {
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
        // The powers of r, each computed once (terms share them).
        let mut pows: Vec<Rat> = vec![Rat::one()];
        let mut p = MPoly::zero();
        for (m, c) in &self.terms {
            let e = m.degree_in(v) as usize;
            if e == 0 {
                p.add_term(c.clone(), m.clone());
            } else {
                while pows.len() <= e {
                    let next = &pows[pows.len() - 1] * r;
                    pows.push(next);
                }
                p.add_term(c * &pows[e], m.without(v));
            }
        }
        p
    }
    /// [`MPoly::subst_rat`] charged before it is computed: the powers of `r` by their bit length
    /// (`deg * bits(r)`), and one coefficient product per term.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn subst_rat_budgeted(&self, v: Var, r: &Rat, stage: &'static str, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        let rb = r.bit_len() as u64;
        let mut words: u128 = 0;
        for (m, c) in &self.terms {
            let pb = rb.saturating_mul(u64::from(m.degree_in(v)));
            budget.alloc(stage, 2 * u128::from(cost::limbs(pb)))?;
            words += 4 * cost::mul(pb / 2, pb / 2) + 2 * cost::mul(pb, c.bit_len() as u64) + TERM_OP_WORDS;
        }
        budget.charge_words(stage, words)?;
        Ok(self.subst_rat(v, r))
    }
    /// Substitute several rationals at once (`vals`: distinct variables), in one pass over the
    /// terms and in integers: with `x_j = n_j / d_j` and `D_j` the degree in `x_j`, each term
    /// `c * prod x_j^e_j * m` contributes `c * prod n_j^e_j * d_j^(D_j - e_j)` to the integer
    /// sum of its remaining monomial `m`, and the sums are divided by `prod d_j^D_j` once at
    /// the end (after clearing the coefficients' denominators). Equal to substituting one
    /// variable after another ([`MPoly::subst_rat`]), without the intermediate polynomials and
    /// the gcd of every rational product.
    pub fn subst_rats(&self, vals: &[(Var, &Rat)]) -> MPoly {
        self.subst_rats_budgeted(vals, "substitution", &Budget::unlimited()).expect("unlimited budget")
    }
    /// [`MPoly::subst_rats`] charged before it is computed: the powers by their bit lengths, and
    /// per term its products (the coefficient times one power of each numerator and
    /// denominator, each of at most the term's final size) and its share of the result.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn subst_rats_budgeted(&self, vals: &[(Var, &Rat)], stage: &'static str, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        use crate::arith::Int;
        // One pass: the degree in each substituted variable, and whether a term keeps another.
        let mut deg = vec![0u32; vals.len()];
        let mut partial = false;
        let mut integral = true;
        for (m, c) in &self.terms {
            for &(w, e) in m.pairs() {
                match vals.iter().position(|&(v, _)| v == w) {
                    Some(j) => deg[j] = deg[j].max(e),
                    None => partial = true,
                }
            }
            integral &= c.is_integer();
        }
        let subs: Vec<(usize, u32)> = deg.iter().enumerate().filter(|&(_, &d)| d > 0).map(|(j, &d)| (j, d)).collect();
        match subs.len() {
            0 => return Ok(self.clone()),
            1 => return self.subst_rat_budgeted(vals[subs[0].0].0, vals[subs[0].0].1, stage, budget),
            _ => {}
        }
        // Charged first: the powers by their bit lengths, per term its products (each of at
        // most the term's final size), and the result.
        let mut all_pow_bits = 0u64;
        let mut words: u128 = 0;
        for &(j, d) in &subs {
            let b = vals[j].1.bit_len() as u64;
            let pb = u64::from(d).saturating_mul(b);
            all_pow_bits = all_pow_bits.saturating_add(pb);
            words += 2 * u128::from(d) * cost::mul(pb, b);
            budget.alloc(stage, 2 * u128::from(d + 1) * u128::from(cost::limbs(pb)))?;
        }
        let mut lcm_bits = 0u64;
        for c in self.terms.values() {
            let cb = c.bit_len() as u64;
            let tb = cb.saturating_add(all_pow_bits);
            words += (2 * subs.len() as u128 + 2) * cost::mul(tb, tb) + TERM_OP_WORDS;
            if !integral {
                lcm_bits = lcm_bits.saturating_add(cb);
            }
        }
        budget.alloc(stage, self.len() as u128 * u128::from(cost::limbs(lcm_bits.saturating_add(all_pow_bits).saturating_add(64))))?;
        budget.charge_words(stage, words)?;
        // Powers of numerators and denominators, exponents 0..=D_j, indexed like `vals`.
        let mut pn: Vec<Vec<Int>> = vec![Vec::new(); vals.len()];
        let mut pd: Vec<Vec<Int>> = vec![Vec::new(); vals.len()];
        for &(j, d) in &subs {
            let (n, q) = (vals[j].1.numer(), vals[j].1.denom());
            let (mut a, mut b) = (Vec::with_capacity(d as usize + 1), Vec::with_capacity(d as usize + 1));
            a.push(Int::one());
            b.push(Int::one());
            for e in 1..=d as usize {
                let x = &a[e - 1] * &n;
                a.push(x);
                let y = &b[e - 1] * &q;
                b.push(y);
            }
            pn[j] = a;
            pd[j] = b;
        }
        // The common denominator of the coefficients.
        let l = if integral { Int::one() } else { self.denominator_lcm() };
        // A term's integer contribution `c * L * prod n_j^e_j * d_j^(D_j - e_j)`.
        let term_value = |m: &Monomial, c: &Rat| -> Int {
            let mut t = if l.is_one() { c.numer() } else { &c.numer() * &l.div_exact(&c.denom()) };
            for &(j, d) in &subs {
                let e = m.degree_in(vals[j].0);
                if e > 0 {
                    t = &t * &pn[j][e as usize];
                }
                if e < d {
                    t = &t * &pd[j][(d - e) as usize];
                }
            }
            t
        };
        let mut den = l.clone();
        for &(j, d) in &subs {
            den = &den * &pd[j][d as usize];
        }
        let finish = |s: Int| if den.is_one() { Rat::from_int(s) } else { Rat::new(s, den.clone()) };
        if !partial {
            // Every variable substituted: one integer sum.
            let mut sum = Int::zero();
            for (m, c) in &self.terms {
                sum += term_value(m, c);
            }
            return Ok(MPoly::constant(finish(sum)));
        }
        let mut sums: BTreeMap<Monomial, Int> = BTreeMap::new();
        for (m, c) in &self.terms {
            let t = term_value(m, c);
            let rest: Monomial = m.pairs().iter().copied().filter(|&(w, _)| vals.iter().all(|&(v, _)| v != w)).collect();
            use std::collections::btree_map::Entry;
            match sums.entry(rest) {
                Entry::Vacant(e) => {
                    e.insert(t);
                }
                Entry::Occupied(mut e) => *e.get_mut() += &t,
            }
        }
        let mut terms = BTreeMap::new();
        for (m, s) in sums {
            if !s.is_zero() {
                terms.insert(m, finish(s));
            }
        }
        Ok(MPoly { terms })
    }
    /// [`MPoly::subst`] under a budget: the result's degree is checked first, and every Horner
    /// step's product ([`MPoly::mul_budgeted_in`]) and sum is charged before it is computed.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn subst_budgeted(&self, v: Var, q: &MPoly, stage: &'static str, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        let d = self.degree_in(v);
        if d == 0 {
            return Ok(self.clone());
        }
        budget.degree(stage, u128::from(d) * u128::from(q.max_exponent()) + u128::from(self.max_exponent()))?;
        let cs = self.coeffs_in_budgeted(v, stage, budget)?;
        let mut acc = MPoly::zero();
        for c in cs.iter().rev() {
            acc = acc.mul_budgeted_in(q, stage, budget)?;
            let (n, bits) = ((acc.len() + c.len()) as u128, acc.max_bits().max(c.max_bits()));
            budget.alloc(stage, n * term_words(bits.saturating_add(1)))?;
            budget.charge_words(stage, coefficient_factor(&acc, c) * n * u128::from(cost::limbs(bits)) + n * TERM_OP_WORDS)?;
            acc = &acc + c;
        }
        Ok(acc)
    }
    /// `self` with every variable replaced by a univariate polynomial (in one common variable),
    /// as a univariate polynomial: `None` when a variable of `self` has no replacement.
    ///
    /// Dense univariate arithmetic throughout: the powers of each replacement are built once
    /// and shared by the terms, and each term is a product of cached powers scaled by its
    /// coefficient. This is the planner's "obstacle along a segment" composition, several
    /// times cheaper than [`MPoly::subst_all_budgeted`]'s sparse multivariate products. Every
    /// product and sum is charged before it is computed ([`UPoly::mul_budgeted`],
    /// [`UPoly::add_budgeted`]).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    ///
    /// ```
    /// use qeplan::poly::{MPoly, UPoly, Var};
    /// use qeplan::Budget;
    /// let (vx, vy) = (Var::new("x"), Var::new("y"));
    /// let (x, y) = (MPoly::var(vx), MPoly::var(vy));
    /// let p = &(&x * &x) + &y; // x^2 + y
    /// let (xt, yt) = (UPoly::from_i64s(&[1, 1]), UPoly::from_i64s(&[0, 0, 2])); // 1 + t, 2 t^2
    /// let u = p.compose_univariate_budgeted(&[(vx, &xt), (vy, &yt)], "test", &Budget::unlimited()).unwrap().unwrap();
    /// assert_eq!(u, UPoly::from_i64s(&[1, 2, 3])); // (1 + t)^2 + 2 t^2
    /// ```
    pub fn compose_univariate_budgeted(&self, subs: &[(Var, &UPoly)], stage: &'static str, budget: &Budget) -> Result<Option<UPoly>, BudgetExceeded> {
        Composer::new(subs, stage, budget)?.compose(self, stage, budget)
    }
    /// [`MPoly::subst_budgeted`] for several variables in turn (those that occur).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn subst_all_budgeted<'a>(&self, subs: impl IntoIterator<Item = (Var, &'a MPoly)>, stage: &'static str, budget: &Budget) -> Result<MPoly, BudgetExceeded> {
        let mut p = self.clone();
        for (v, q) in subs {
            if p.contains_var(v) {
                p = p.subst_budgeted(v, q, stage, budget)?;
            }
        }
        Ok(p)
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
    /// [`MPoly::coeffs_in`], charged first by the dense vector it builds (`deg + 1` entries):
    /// a sparse `x^(10^6)` costs a million entries.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (too large an object included).
    pub fn coeffs_in_budgeted(&self, v: Var, stage: &'static str, budget: &Budget) -> Result<Vec<MPoly>, BudgetExceeded> {
        let d = u128::from(self.degree_in(v)) + 1;
        budget.alloc(stage, d * MPOLY_WORDS + self.len() as u128 * TERM_OP_WORDS)?;
        Ok(self.coeffs_in(v))
    }
    /// [`MPoly::to_upoly`], charged first by the dense coefficient vector it builds (`deg + 1`
    /// rationals) and the coefficients it copies.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (too large an object included).
    pub fn to_upoly_budgeted(&self, v: Var, stage: &'static str, budget: &Budget) -> Result<Option<UPoly>, BudgetExceeded> {
        let d = u128::from(self.degree_in(v)) + 1;
        let copy: u128 = self.terms.values().map(|c| u128::from(cost::limbs(c.bit_len() as u64))).sum();
        budget.alloc(stage, d * RAT_WORDS + 2 * copy)?;
        Ok(self.to_upoly(v))
    }
    /// The univariate polynomial in `v`, if no other variable occurs.
    pub fn to_upoly(&self, v: Var) -> Option<UPoly> {
        let mut c = vec![Rat::zero(); self.degree_in(v) as usize + 1];
        for (m, a) in &self.terms {
            let e = m.degree_in(v);
            if m.pairs().len() > usize::from(e > 0) {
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
            let pairs: Vec<(Var, u32)> = m.pairs().iter().map(|&(v, e)| (f(v), e)).collect();
            (c.clone(), Monomial::from_pairs(&pairs))
        }))
    }
    /// Terms sorted for printing: total degree descending, then by variable names.
    pub fn sorted_terms(&self) -> Vec<(&Monomial, &Rat)> {
        self.print_order().1.into_iter().map(|(_, t)| t).collect()
    }
    /// The first of [`MPoly::sorted_terms`], found in one pass without sorting.
    pub fn leading_term(&self) -> Option<(&Monomial, &Rat)> {
        let names = self.vars();
        let mut best: Option<(PrintKey, (&Monomial, &Rat))> = None;
        for t in &self.terms {
            let k = print_key(t.0, &names);
            if best.as_ref().is_none_or(|(b, _)| k < *b) {
                best = Some((k, t));
            }
        }
        best.map(|(_, t)| t)
    }
    /// The variables sorted by name, and the terms in print order with their keys.
    fn print_order(&self) -> (Vec<Var>, Vec<(PrintKey, (&Monomial, &Rat))>) {
        let names = self.vars();
        let mut ts: Vec<(PrintKey, (&Monomial, &Rat))> = self.terms.iter().map(|t| (print_key(t.0, &names), t)).collect();
        // Distinct monomials have distinct keys: no order among equal keys to keep.
        ts.sort_unstable_by(|a, b| a.0.cmp(&b.0));
        (names, ts)
    }
}

/// A term's place in print order: total degree descending, then its `(variable, exponent)`
/// pairs in name order compared lexicographically (a smaller name first, then a larger
/// exponent first, and a prefix first). Variables are compared by their rank in the
/// polynomial's name-sorted variables, which orders them exactly as their names (distinct
/// variables have distinct names), without a string comparison or an allocation per term.
#[derive(PartialEq, Eq, PartialOrd, Ord)]
struct PrintKey(std::cmp::Reverse<u32>, KeyPairs);

/// `(rank, Reverse(exponent))` pairs sorted by rank; in place up to [`INLINE`] pairs.
type KeyPairs = Small<(u32, std::cmp::Reverse<u32>)>;

/// The print key of `m`, given the polynomial's variables sorted by name.
fn print_key(m: &Monomial, names: &[Var]) -> PrintKey {
    let rank = |v: Var| names.iter().position(|&w| w == v).expect("invariant: a variable of the polynomial") as u32;
    let ps = m.pairs();
    let mut pairs: KeyPairs = Small::with_capacity(ps.len(), (0, std::cmp::Reverse(0)));
    for &(v, e) in ps {
        pairs.push((rank(v), std::cmp::Reverse(e)));
    }
    pairs.as_mut_slice().sort_unstable();
    PrintKey(std::cmp::Reverse(m.degree()), pairs)
}

/// Words one rational occupies with small parts (its two big-number headers), as on a 64-bit
/// target: a constant, not `size_of`, so that one budget gives the same answer natively and in
/// wasm32 (whose pointers are half as wide).
pub(crate) const RAT_WORDS: u128 = 6;

/// Words of one `MPoly` header, as on a 64-bit target (see [`RAT_WORDS`]).
pub(crate) const MPOLY_WORDS: u128 = 3;

/// Word operations charged per term product and map insertion besides the coefficient
/// arithmetic (monomial merge and allocation, a tree search, a rational normalisation);
/// calibrated by `bench/budget`.
pub const TERM_OP_WORDS: u128 = 32;

/// Word operations [`MPoly::mul_budgeted`] charges for a product of `la` and `lb` terms whose
/// coefficients have at most `ba` and `bb` bits: `factor` big-number products per coefficient
/// product ([`coefficient_factor`]) and [`TERM_OP_WORDS`] per term product.
fn mul_words(factor: u128, la: u64, ba: u64, lb: u64, bb: u64) -> u128 {
    factor * cost::poly_mul(la, ba, lb, bb) + u128::from(la) * u128::from(lb) * TERM_OP_WORDS
}

/// What [`MPoly::pow_bounds`] knows of a power before computing it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowBounds {
    /// Terms of the power, at most (saturating far above any limit).
    pub terms: f64,
    /// Bits of each numerator and denominator of the power, at most (saturating).
    pub bits: u64,
    /// Steps charged for the products, estimated from below (see [`MPoly::pow_bounds`]).
    pub steps: f64,
}

/// An upper bound on the number of terms of `p^k`: the least of the number of multisets of `k`
/// terms, of monomials of total degree at most `k * deg p`, and of monomials with each degree at
/// most `k` times that of `p`.
fn pow_term_bound(p: &MPoly, k: u32) -> f64 {
    if k == 0 {
        return 1.0;
    }
    // C(a + b, b) by a product of min(a, b) factors, saturating far above any limit.
    let binomial = |a: f64, b: f64| {
        let (a, b) = if a < b { (b, a) } else { (a, b) };
        let mut c = 1.0f64;
        let mut i = 1.0;
        while i <= b && c < 1e30 {
            c = c * (a + i) / i;
            i += 1.0;
        }
        c
    };
    let k = f64::from(k);
    let vars = p.vars();
    let multisets = binomial(p.len() as f64 - 1.0, k);
    let dense = binomial(vars.len() as f64, k * f64::from(p.total_degree()));
    let boxed = vars.iter().fold(1.0f64, |acc, &v| (acc * (k * f64::from(p.degree_in(v)) + 1.0)).min(1e30));
    multisets.min(dense).min(boxed)
}

/// Bits per unit of exponent that bound the coefficients of a power of `p`: a coefficient of
/// `p^e` is `N / D` with `D | lcm(d)^e` and `|N / D| <= (terms * max |n|)^e`, so its size is at
/// most `e * (log terms + log max |n| + 2 log lcm(d))`, and `lcm(d) <= prod d`. Units count 0.
fn coefficient_growth(p: &MPoly) -> u64 {
    let nb = |n: &crate::arith::Int| if n.abs().is_one() { 0 } else { n.bit_len() as u64 };
    let num = p.terms().map(|(_, c)| nb(&c.numer())).max().unwrap_or(0);
    let den: u64 = p.terms().map(|(_, c)| nb(&c.denom())).sum();
    let terms = if p.len() > 1 { 64 - u64::from((p.len() as u64).leading_zeros()) } else { 0 };
    num + 2 * den + terms
}

/// Big-number products per coefficient product: one for integers; for fractions two products
/// and the cross gcds that keep the result in lowest terms (about four products' worth).
fn coefficient_factor(a: &MPoly, b: &MPoly) -> u128 {
    if a.terms.values().chain(b.terms.values()).all(Rat::is_integer) {
        1
    } else {
        4
    }
}

/// Words of one stored term whose coefficient has `bits` bits: the tree node, the monomial's
/// vector and the rational.
fn term_words(bits: u64) -> u128 {
    8 + RAT_WORDS + 2 * u128::from(cost::limbs(bits))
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
        let (vars, terms) = self.print_order();
        let names: Vec<&'static str> = vars.iter().map(|v| v.name()).collect();
        for (key, (m, c)) in terms {
            // The key's pairs are the monomial's in name order: written from them directly.
            super::print::push_term_with(&mut out, c, !m.is_one(), |out| {
                for (i, &(r, std::cmp::Reverse(e))) in key.1.as_slice().iter().enumerate() {
                    if i > 0 {
                        out.push('*');
                    }
                    super::print::push_power(out, names[r as usize], e);
                }
            });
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

/// Composition of many polynomials with the same univariate replacements (see
/// [`MPoly::compose_univariate_budgeted`]): each replacement is held as `s_k Z_k` (a rational
/// scale and a primitive integer polynomial) and its powers are built once and shared by every
/// polynomial composed, as the planner's obstacles along one segment share the segment's
/// position polynomials.
#[derive(Debug, Clone)]
pub struct Composer {
    vars: Vec<Var>,
    prims: Vec<(Rat, crate::poly::ZPoly)>,
    powers: Vec<Vec<crate::poly::ZPoly>>,
}

impl Composer {
    /// The replacements `vars[k] -> subs[k]`, converted to their primitive forms (charged).
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage`.
    pub fn new(subs: &[(Var, &UPoly)], stage: &'static str, budget: &Budget) -> Result<Composer, BudgetExceeded> {
        let mut prims = Vec::with_capacity(subs.len());
        for (_, u) in subs {
            prims.push(u.to_primitive_z_budgeted(stage, budget)?);
        }
        let one = crate::poly::ZPoly::from_i64s(&[1]);
        Ok(Composer { vars: subs.iter().map(|(v, _)| *v).collect(), prims, powers: vec![vec![one]; subs.len()] })
    }

    /// `p` with the replacements substituted, as a univariate polynomial; `None` when a
    /// variable of `p` has no replacement. Every product and sum is charged before it is
    /// computed.
    ///
    /// # Errors
    /// [`BudgetExceeded`] in `stage` (also for a degree too large).
    pub fn compose(&mut self, p: &MPoly, stage: &'static str, budget: &Budget) -> Result<Option<UPoly>, BudgetExceeded> {
        use crate::arith::Int;
        use crate::poly::ZPoly;
        let one = ZPoly::from_i64s(&[1]);
        // The terms as (rational scalar, integer polynomial).
        let mut parts: Vec<(Rat, ZPoly)> = Vec::with_capacity(p.len());
        for (m, c) in p.terms() {
            let mut scalar = c.clone();
            let mut z: Option<ZPoly> = None;
            for &(v, e) in m.pairs() {
                let Some(k) = self.vars.iter().position(|w| *w == v) else { return Ok(None) };
                budget.degree(stage, u128::from(e) * self.prims[k].1.degree().unwrap_or(0) as u128)?;
                while self.powers[k].len() <= e as usize {
                    let next = self.powers[k].last().expect("power 0 is present").mul_budgeted(&self.prims[k].1, stage, budget)?;
                    self.powers[k].push(next);
                }
                let pw = &self.powers[k][e as usize];
                z = Some(match z {
                    None => pw.clone(),
                    Some(z) => z.mul_budgeted(pw, stage, budget)?,
                });
                let sb = (self.prims[k].0.bit_len() as u64).saturating_mul(u64::from(e));
                budget.charge_words(stage, 4 * cost::mul(scalar.bit_len() as u64, sb) + 4 * cost::mul(sb, sb))?;
                scalar = &scalar * &self.prims[k].0.pow_u(e);
            }
            parts.push((scalar, z.unwrap_or_else(|| one.clone())));
        }
        // Sum over the common denominator of the scalars.
        let mut den = Int::one();
        for (r, _) in &parts {
            budget.charge_words(stage, 3 * cost::mul(den.bit_len() as u64, r.denom().bit_len() as u64))?;
            den = den.lcm(&r.denom());
        }
        let len = parts.iter().map(|(_, z)| z.coeffs().len()).max().unwrap_or(0);
        let mut acc: Vec<Int> = vec![Int::zero(); len];
        for (r, z) in &parts {
            let k = (r.numer() * den.clone()).div_exact(&r.denom());
            let (kb, zb) = (k.bit_len() as u64, z.max_bits() as u64);
            budget.alloc(stage, z.coeffs().len() as u128 * u128::from(cost::limbs(kb + zb + 64)))?;
            budget.charge_words(stage, z.coeffs().len() as u128 * (cost::mul(kb, zb) + u128::from(cost::limbs(kb + zb + 64))))?;
            for (a, b) in acc.iter_mut().zip(z.coeffs()) {
                *a += &(&k * b);
            }
        }
        // The normalisation of each coefficient over den: a gcd of numbers of the larger size.
        let nb = acc.iter().map(|a| a.bit_len() as u64).max().unwrap_or(0).max(den.bit_len() as u64);
        budget.charge_words(stage, len as u128 * 3 * cost::mul(nb, nb))?;
        Ok(Some(UPoly::new(acc.into_iter().map(|a| Rat::new(a, den.clone())).collect())))
    }
}

#[cfg(test)]
mod size_tests {
    /// The charged header sizes are the 64-bit layout's (a changed layout must update them).
    #[test]
    #[cfg(target_pointer_width = "64")]
    fn charged_sizes_are_the_64_bit_layout() {
        assert_eq!(super::RAT_WORDS, (std::mem::size_of::<crate::arith::Rat>() as u128).div_ceil(8));
        assert_eq!(super::MPOLY_WORDS, (std::mem::size_of::<super::MPoly>() as u128).div_ceil(8));
    }
}
