//! Atoms in normal form, and atoms over one key as sets of reals.
//!
//! # Normal form ([`normalize_atom`])
//! `p rel 0` becomes `q rel' 0` with `q` the canonical associate of `p`
//! ([`MPoly::canonical_associate`]: integer coefficients of gcd 1, first printed term positive),
//! `rel'` flipped when the factor is negative. Constant atoms fold to `true` / `false`. Then
//! *factor parity*: `p = k * O * E1^(2a1) * ... ` where the monomial content and (when cheap) the
//! square-free decomposition give the odd part `O` (square-free) and the even-multiplicity factors
//! `Ei`, and only the sign of `O` and the vanishing of the `Ei` matter:
//! `x^2*y > 0` is `y > 0 and x <> 0`, `x^2 >= 0` is `true`, `(x - y)^2 = 0` is `x - y = 0`.
//! The square-free decomposition runs under a small local budget; when that runs out only the
//! monomial content is used (the steps spent are charged to the caller's budget either way).
//! A *trivial square sum* (every exponent even, every coefficient positive) is positive with a
//! constant term and otherwise zero exactly where every monomial is: `a^2 + 1 <= 0` is `false`,
//! `x^2 + y^2 <= 0` is `x = 0 and y = 0`, and such factors drop out of the parity
//! (`(x^2 + 1)*y > 0` is `y > 0`).
//!
//! # Keys and sets (`key_of`, `set_formula`)
//! The *key* of a normal atom `q rel 0` is the canonical associate `N` of the non-constant part
//! of `q`, so that the atom says `N` lies in a set of reals with one rational breakpoint
//! ([`RSet`]); `set_formula` writes such a set back as atoms in `N`.

use std::collections::BTreeMap;

use crate::arith::{RSet, Rat, Rel, Sign};
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, Monomial, Var};

use super::normal::nnf;

/// The budget stage of simplification.
pub(super) const STAGE: &str = "simplification";

/// Steps the square-free decomposition of one atom may take before only its monomial content is
/// used.
const SQFREE_STEPS: u64 = 200_000;

/// The most square-free decompositions kept between calls (the cache is emptied when full).
const MAX_KEPT_DECOMPOSITIONS: usize = 8192;

std::thread_local! {
    /// Square-free decompositions already computed (`None`: not found within [`SQFREE_STEPS`]),
    /// with the steps they took, by polynomial. Virtual substitution simplifies each disjunct again after simplifying the
    /// whole formula, and the final answer once more, so the same atoms come back many times;
    /// a decomposition is a function of the polynomial alone (variables are interned for the
    /// process), so one computed under the full local budget serves every later call.
    static DECOMPOSITIONS: std::cell::RefCell<crate::hash::FastMap<MPoly, (Option<Vec<(MPoly, u32)>>, u64)>> =
        std::cell::RefCell::new(crate::hash::FastMap::default());
}

/// One atom in normal form: `true`, `false`, an atom `q rel 0` with `q` primitive, integer,
/// sign-normalised (see [`MPoly::canonical_associate`]), or a small conjunction / disjunction of
/// such atoms from factor parity (`x^2*y > 0` is `y > 0 and x <> 0`).
///
/// # Errors
/// [`crate::Error::Budget`] if the budget runs out.
pub fn normalize_atom(a: &Atom, budget: &Budget) -> Result<Formula> {
    budget.spend(STAGE, a.poly.len() as u64 + 1)?;
    let p = &a.poly;
    if let Some(t) = a.constant_truth() {
        return Ok(Formula::constant(t));
    }
    // Monomial content: the least exponent of every variable over all terms.
    let mut content: BTreeMap<Var, u32> = BTreeMap::new();
    let mut first = true;
    for (m, _) in p.terms() {
        if first {
            content = m.pairs().iter().copied().collect();
            first = false;
        } else {
            content.retain(|v, e| {
                let d = m.degree_in(*v);
                *e = (*e).min(d);
                d > 0
            });
        }
    }
    let q = if content.is_empty() {
        p.canonical_associate()
    } else {
        MPoly::from_terms(p.terms().map(|(m, c)| {
            let pairs: Vec<(Var, u32)> =
                m.pairs().iter().map(|&(v, e)| (v, e - content.get(&v).copied().unwrap_or(0))).collect();
            (c.clone(), Monomial::from_pairs(&pairs))
        }))
        .canonical_associate()
    };
    // A trivial square sum (every exponent even, every coefficient positive) is positive
    // definite with a constant term and semidefinite without: it vanishes exactly where every
    // monomial does.
    if let Some(definite) = square_sum(&q) {
        let rel = if p.lex_leading_sign() != q.lex_leading_sign() { a.rel.flip() } else { a.rel };
        let monomials = content.len() + q.len();
        if definite && content.is_empty() {
            return Ok(Formula::constant(rel.holds(Sign::Positive)));
        }
        if content.is_empty() && monomials <= 8 {
            // q >= 0, and q = 0 iff in every monomial some variable is 0.
            let zero = || {
                Formula::and(
                    q.terms()
                        .map(|(m, _)| Formula::or(m.pairs().iter().map(|&(v, _)| Formula::atom(MPoly::var(v), Rel::Eq)).collect()))
                        .collect(),
                )
            };
            return Ok(match rel {
                Rel::Ge => Formula::True,
                Rel::Lt => Formula::False,
                Rel::Eq | Rel::Le => zero(),
                Rel::Ne | Rel::Gt => nnf(&zero().not()),
            });
        }
    }
    // Square-free decomposition of the rest, under a local budget.
    let mut factors: Vec<(MPoly, u32)> = Vec::new();
    if q.as_constant().is_none() {
        let dec = if q.total_degree() >= 2 && q.len() >= 2 && q.len() <= 64 && q.total_degree() <= 16 {
            // A decomposition under the full local budget depends on `q` alone, so it may be
            // kept; one cut short by the caller's remaining budget may not.
            let pure = budget.remaining() >= SQFREE_STEPS;
            let hit = if pure { DECOMPOSITIONS.with(|c| c.borrow().get(&q).cloned()) } else { None };
            if let Some((dec, spent)) = hit {
                // Charged as when it was computed, so that steps (and where a budget runs out)
                // do not depend on what an earlier call left in the cache.
                budget.spend(STAGE, spent)?;
                dec
            } else {
                let local = Budget::new(SQFREE_STEPS.min(budget.remaining()));
                let dec = sqfree_decomposition(&q, &local);
                budget.spend(STAGE, local.spent())?;
                if pure {
                    DECOMPOSITIONS.with(|c| {
                        let mut c = c.borrow_mut();
                        if c.len() >= MAX_KEPT_DECOMPOSITIONS {
                            c.clear();
                        }
                        c.insert(q.clone(), (dec.clone(), local.spent()));
                    });
                }
                dec
            }
        } else {
            None
        };
        factors = dec.unwrap_or_else(|| vec![(q.clone(), 1)]);
    }
    for (&v, &e) in &content {
        factors.push((MPoly::var(v), e));
    }
    // Odd part O (a product of distinct factors) and the even-multiplicity factors.
    let mut odd = MPoly::one();
    let mut even: Vec<MPoly> = Vec::new();
    for (f, m) in &factors {
        match square_sum(f) {
            Some(true) => continue, // positive everywhere: no influence on the sign
            Some(false) => {
                even.push(f.clone()); // >= 0, zero on a set: like a square
                continue;
            }
            None => {}
        }
        if m % 2 == 1 {
            odd = odd.mul_budgeted(f, budget)?;
        } else {
            even.push(f.clone());
        }
    }
    let odd_raw = odd;
    let odd = odd_raw.canonical_associate();
    // p = k * odd * (squares): the sign of k is the sign of the lex-leading coefficients' ratio
    // (lex is a monomial order, so leading terms multiply, and squares lead positively).
    let flip = p.lex_leading_sign() != odd.lex_leading_sign();
    let rel = if flip { a.rel.flip() } else { a.rel };
    let ne = |e: &MPoly| Formula::atom(e.clone(), Rel::Ne);
    let eq = |e: &MPoly| Formula::atom(e.clone(), Rel::Eq);
    let odd_const = odd.as_constant().is_some(); // then odd = 1 > 0
    let odd_atom = |r: Rel| if odd_const { Formula::constant(r.holds(Sign::Positive)) } else { Formula::atom(odd.clone(), r) };
    let out = match rel {
        Rel::Eq => Formula::or(std::iter::once(odd_atom(Rel::Eq)).chain(even.iter().map(eq)).collect()),
        Rel::Ne => Formula::and(std::iter::once(odd_atom(Rel::Ne)).chain(even.iter().map(ne)).collect()),
        Rel::Lt | Rel::Gt => Formula::and(std::iter::once(odd_atom(rel)).chain(even.iter().map(ne)).collect()),
        Rel::Le | Rel::Ge => Formula::or(std::iter::once(odd_atom(rel)).chain(even.iter().map(eq)).collect()),
    };
    Ok(out)
}

/// For a polynomial whose exponents are all even and coefficients all positive:
/// `Some(true)` if it has a constant term (then it is positive everywhere), `Some(false)`
/// otherwise (non-negative, zero where every monomial is). `None` for any other polynomial.
fn square_sum(p: &MPoly) -> Option<bool> {
    if p.as_constant().is_some() {
        return None;
    }
    let mut constant_term = false;
    for (m, c) in p.terms() {
        if !c.is_positive() || m.pairs().iter().any(|&(_, e)| e % 2 == 1) {
            return None;
        }
        constant_term |= m.is_one();
    }
    Some(constant_term)
}

/// The square-free decomposition `q = k * prod f_j^j` (distinct `j`, each `f_j` square-free,
/// canonical, non-constant) by repeated square-free parts; `None` if the budget runs out.
fn sqfree_decomposition(q: &MPoly, budget: &Budget) -> Option<Vec<(MPoly, u32)>> {
    let mut s_prev = q.square_free_part_budgeted(budget).ok()?; // prod_{i>=1} f_i
    if &s_prev == q {
        return Some(vec![(q.clone(), 1)]);
    }
    let mut r = q.exact_div(&s_prev)?; // prod f_i^(i-1)
    let mut out = Vec::new();
    let mut j = 1u32;
    loop {
        budget.spend(STAGE, r.len() as u64 + 1).ok()?;
        if r.as_constant().is_some() {
            out.push((s_prev, j));
            return Some(out);
        }
        let s_next = r.square_free_part_budgeted(budget).ok()?; // prod_{i>j} f_i
        let f = s_prev.exact_div(&s_next)?;
        if f.as_constant().is_none() {
            out.push((f.canonical_associate(), j));
        }
        r = r.exact_div(&s_next)?;
        s_prev = s_next;
        j += 1;
    }
}

/// The formula `n in set`, as a conjunction (`conj`: the complement's components excluded one
/// by one) or a disjunction (the set's components).
pub(super) fn set_formula(n: &MPoly, set: &RSet, conj: bool) -> Formula {
    let atom = |t: &Rat, rel: Rel| {
        let q = (n - &MPoly::constant(t.clone())).canonical_associate();
        Formula::atom(q, rel)
    };
    // Region index -> (breakpoint, whether the region is that point).
    let lower = |i: usize| -> Option<(Rat, bool)> {
        if i == 0 {
            None
        } else if i % 2 == 1 {
            Some((set.breakpoints()[(i - 1) / 2].clone(), true))
        } else {
            Some((set.breakpoints()[i / 2 - 1].clone(), false))
        }
    };
    let last = set.regions().len() - 1;
    let upper = |j: usize| -> Option<(Rat, bool)> {
        if j == last {
            None
        } else if j % 2 == 1 {
            Some((set.breakpoints()[(j - 1) / 2].clone(), true))
        } else {
            Some((set.breakpoints()[j / 2].clone(), false))
        }
    };
    if conj {
        let mut parts = Vec::new();
        for (i, j) in set.runs(false) {
            // not (n in component i..=j)
            if i == j && i % 2 == 1 {
                parts.push(atom(&set.breakpoints()[(i - 1) / 2], Rel::Ne));
                continue;
            }
            let lo = lower(i).map(|(t, closed)| atom(&t, if closed { Rel::Lt } else { Rel::Le }));
            let hi = upper(j).map(|(t, closed)| atom(&t, if closed { Rel::Gt } else { Rel::Ge }));
            parts.push(Formula::or(lo.into_iter().chain(hi).collect()));
        }
        Formula::and(parts)
    } else {
        let mut parts = Vec::new();
        for (i, j) in set.runs(true) {
            if i == j && i % 2 == 1 {
                parts.push(atom(&set.breakpoints()[(i - 1) / 2], Rel::Eq));
                continue;
            }
            let lo = lower(i).map(|(t, closed)| atom(&t, if closed { Rel::Ge } else { Rel::Gt }));
            let hi = upper(j).map(|(t, closed)| atom(&t, if closed { Rel::Le } else { Rel::Lt }));
            parts.push(Formula::and(lo.into_iter().chain(hi).collect()));
        }
        Formula::or(parts)
    }
}

/// The key and set of a normalised atom `q rel 0`: `N` the canonical associate of `q`'s
/// non-constant part and the set of values of `N` where the atom holds.
pub(super) fn key_of(a: &Atom) -> Option<(MPoly, RSet)> {
    let q = &a.poly;
    let c = q.constant_term();
    let raw = q - &MPoly::constant(c.clone());
    if raw.is_zero() {
        return None;
    }
    let n = raw.canonical_associate();
    let (m, rc) = raw.terms().next()?;
    let nc = n.terms().find(|(mm, _)| *mm == m).map(|(_, c)| c.clone())?;
    let mu = &nc / rc; // n = mu * raw
    let t = -(&c * &mu);
    // q rel 0  <=>  raw + c rel 0  <=>  n/mu + c rel 0  <=>  n - t rel' 0 (rel' = rel when mu > 0)
    let rel = if mu.is_negative() { a.rel.flip() } else { a.rel };
    Some((n, RSet::from_rel(t, rel)))
}

