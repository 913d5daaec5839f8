//! Equational constraints first: eliminating an existential variable by a linear equation.
//!
//! If the quantifier-free `phi` is a conjunction with a conjunct `a*x + b = 0` (`a`, `b` free of
//! `x`), then `ex x: phi` is
//!
//! * `phi[x := -b/a]` when `a` is a non-zero constant (exact substitution over Q), and otherwise
//! * `(a <> 0 and phi[x := -b/a]) or (a = 0 and b = 0 and ex x: phi')`, where `phi'` is `phi`
//!   without that equation (which holds for every `x` when `a = b = 0`), or, in generic mode and
//!   when `a` involves only parameters, just `phi[x := -b/a]` under the assumption `a <> 0`.
//!
//! Substituting the rational term `n/d` into an atom `p rel 0` with `deg_x p = k` multiplies by
//! `d^k` (an equation or `<>`), or by `d^(k + k mod 2)` (an even power, so the sign is kept) for
//! orderings: `d^k p(n/d) = sum_i p_i n^i d^(k-i)` is a polynomial, and the atom's truth is the
//! same wherever `d <> 0`.
//!
//! Several linear equations in several variables are solved by applying this step repeatedly,
//! always preferring an equation with a constant coefficient (the driver does so): that is
//! Gaussian elimination by exact substitution, with each non-constant pivot's non-degeneracy
//! condition explicit (a case split, or a generic assumption).

use crate::arith::Rel;
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, Var};

use super::RootTerm;

/// `(a, b)` with `p = a*x + b`, if `p` has degree exactly 1 in `x`.
pub fn linear_coeffs(p: &MPoly, x: Var) -> Option<(MPoly, MPoly)> {
    if p.degree_in(x) != 1 {
        return None;
    }
    let mut cs = p.coeffs_in(x);
    let a = cs.pop().expect("degree 1");
    let b = cs.pop().expect("degree 1");
    Some((a, b))
}

/// The atom `p rel 0` with `x := num/den`, cleared of the denominator (see the module header);
/// the result is equivalent to the substituted atom wherever `den <> 0`.
///
/// # Errors
/// [`crate::Error::Budget`] in stage "polynomial product".
pub fn subst_atom(atom: &Atom, x: Var, num: &MPoly, den: &MPoly, budget: &Budget) -> Result<Atom> {
    let k = atom.poly.degree_in(x);
    if k == 0 {
        return Ok(atom.clone());
    }
    let cs = atom.poly.coeffs_in(x);
    // Horner-like: sum_i cs[i] num^i den^(k-i).
    let mut num_pows = vec![MPoly::one()];
    for i in 1..=k as usize {
        let next = num_pows[i - 1].mul_budgeted(num, budget)?;
        num_pows.push(next);
    }
    let mut den_pows = vec![MPoly::one()];
    for i in 1..=k as usize {
        let next = den_pows[i - 1].mul_budgeted(den, budget)?;
        den_pows.push(next);
    }
    let mut q = MPoly::zero();
    for (i, c) in cs.iter().enumerate() {
        if c.is_zero() {
            continue;
        }
        let t = c.mul_budgeted(&num_pows[i], budget)?.mul_budgeted(&den_pows[k as usize - i], budget)?;
        q = &q + &t;
    }
    let needs_even = k % 2 == 1 && !matches!(atom.rel, Rel::Eq | Rel::Ne);
    if needs_even {
        q = q.mul_budgeted(den, budget)?;
    }
    Ok(Atom::new(q, atom.rel))
}

/// `phi[x := num/den]` atom by atom (see [`subst_atom`]), equivalent to the substituted formula
/// wherever `den <> 0`. Subformulas under a quantifier binding `x` are left alone; the caller
/// makes sure no variable of `num`, `den` is bound inside `phi` (e.g. by
/// [`super::normal::rename_apart`]).
///
/// # Errors
/// As [`subst_atom`].
pub fn subst_formula(phi: &Formula, x: Var, num: &MPoly, den: &MPoly, budget: &Budget) -> Result<Formula> {
    Ok(match phi {
        Formula::True | Formula::False => phi.clone(),
        Formula::Atom(a) => {
            let s = subst_atom(a, x, num, den, budget)?;
            match s.poly.as_constant() {
                Some(c) => if s.rel.holds(c.sign()) { Formula::True } else { Formula::False },
                None => Formula::Atom(s),
            }
        }
        Formula::Not(a) => subst_formula(a, x, num, den, budget)?.not(),
        Formula::And(v) => Formula::and(v.iter().map(|c| subst_formula(c, x, num, den, budget)).collect::<Result<_>>()?),
        Formula::Or(v) => Formula::or(v.iter().map(|c| subst_formula(c, x, num, den, budget)).collect::<Result<_>>()?),
        Formula::Implies(a, b) => Formula::Implies(
            Box::new(subst_formula(a, x, num, den, budget)?),
            Box::new(subst_formula(b, x, num, den, budget)?),
        ),
        Formula::Equiv(a, b) => Formula::Equiv(
            Box::new(subst_formula(a, x, num, den, budget)?),
            Box::new(subst_formula(b, x, num, den, budget)?),
        ),
        Formula::Exists(vs, b) | Formula::Forall(vs, b) => {
            if vs.contains(&x) {
                phi.clone()
            } else {
                let body = Box::new(subst_formula(b, x, num, den, budget)?);
                if matches!(phi, Formula::Exists(..)) {
                    Formula::Exists(vs.clone(), body)
                } else {
                    Formula::Forall(vs.clone(), body)
                }
            }
        }
    })
}

/// The top-level conjuncts of `phi` (`phi` itself if it is not a conjunction).
pub fn conjuncts(phi: &Formula) -> Vec<&Formula> {
    match phi {
        Formula::And(v) => v.iter().flat_map(conjuncts).collect(),
        other => vec![other],
    }
}

/// What may be used as a linear equation (see [`find_equation`]).
#[derive(Debug, Clone, Copy)]
pub struct Search<'a> {
    /// Candidate variables (the existential block being eliminated).
    pub vars: &'a [Var],
    /// Variables the equation must not mention (those bound inside, for a matrix whose inner
    /// blocks are still quantified).
    pub avoid: &'a [Var],
    /// Accept a non-constant coefficient `a`.
    pub parametric: bool,
}

/// A linear equation `a*x + b = 0` among the top-level conjuncts.
#[derive(Debug, Clone)]
pub struct Equation {
    /// Its position among [`conjuncts`].
    pub index: usize,
    pub var: Var,
    pub a: MPoly,
    pub b: MPoly,
}

impl Equation {
    /// The solution `x = -b/a` as a root term (a polynomial when `a` is constant).
    pub fn value(&self) -> RootTerm {
        RootTerm::rational(-&self.b, self.a.clone())
    }
}

/// The best linear equation for eliminating one of `s.vars` from the conjunction `phi`: a
/// constant coefficient first, then (if allowed) the coefficient with the fewest terms; ties go
/// to the variable listed last (innermost) and then to the equation with fewest terms.
pub fn find_equation(phi: &Formula, s: Search<'_>) -> Option<Equation> {
    let mut best: Option<((bool, usize, usize, usize), Equation)> = None;
    for (index, c) in conjuncts(phi).into_iter().enumerate() {
        let Formula::Atom(atom) = c else { continue };
        if atom.rel != Rel::Eq || s.avoid.iter().any(|&v| atom.poly.contains_var(v)) {
            continue;
        }
        for (pos, &x) in s.vars.iter().enumerate() {
            let Some((a, b)) = linear_coeffs(&atom.poly, x) else { continue };
            let constant = a.as_constant().is_some();
            if !constant && !s.parametric {
                continue;
            }
            let key = (!constant, a.len(), s.vars.len() - pos, atom.poly.len());
            if best.as_ref().is_none_or(|(k, _)| key < *k) {
                best = Some((key, Equation { index, var: x, a, b }));
            }
        }
    }
    best.map(|(_, e)| e)
}

/// The result of eliminating one variable by a linear equation.
#[derive(Debug, Clone)]
pub struct LinearStep {
    pub var: Var,
    /// The solution `x = value`.
    pub value: RootTerm,
    /// `a <> 0 and phi[x := -b/a]` (just `phi[x := -b/a]` for a constant `a` or under a generic
    /// assumption).
    pub solved: Formula,
    /// `a = 0 and b = 0 and phi'` in which `x` is still to be eliminated; `None` for a constant
    /// `a` or under a generic assumption.
    pub degenerate: Option<Formula>,
    /// The generic assumption `a <> 0`, if one was made.
    pub assumption: Option<Formula>,
}

/// Eliminate one variable from `ex x: phi` by the equation `eq` (found by [`find_equation`]).
///
/// Given `generic` and `params` (the free variables of the whole problem): when `a` is not
/// constant and involves only `params`, assume `a <> 0` instead of splitting.
///
/// # Errors
/// [`crate::Error::Budget`] in stage "polynomial product".
pub fn eliminate_by(phi: &Formula, eq: &Equation, generic: bool, params: &[Var], budget: &Budget) -> Result<LinearStep> {
    budget.spend("linear equations", 1 + phi.atoms().len() as u64)?;
    let value = eq.value();
    let substituted = subst_formula(phi, eq.var, &value.a, &value.d, budget)?;
    if eq.a.as_constant().is_some() {
        return Ok(LinearStep { var: eq.var, value, solved: substituted, degenerate: None, assumption: None });
    }
    let nonzero = Formula::atom(eq.a.clone(), Rel::Ne);
    if generic && eq.a.vars().iter().all(|v| params.contains(v)) {
        return Ok(LinearStep { var: eq.var, value, solved: substituted, degenerate: None, assumption: Some(nonzero) });
    }
    let rest: Vec<Formula> = conjuncts(phi)
        .into_iter()
        .enumerate()
        .filter(|&(i, _)| i != eq.index)
        .map(|(_, c)| c.clone())
        .collect();
    let mut deg = vec![Formula::atom(eq.a.clone(), Rel::Eq), Formula::atom(eq.b.clone(), Rel::Eq)];
    deg.extend(rest);
    Ok(LinearStep {
        var: eq.var,
        value,
        solved: Formula::and(vec![nonzero, substituted]),
        degenerate: Some(Formula::and(deg)),
        assumption: None,
    })
}
