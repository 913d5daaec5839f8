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
//! Several linear equations in several variables: a *square* system with some non-constant
//! coefficient ([`solve_system`]) is solved at once by Cramer's rule, the determinants computed
//! by Bareiss' fraction-free elimination over `Q[parameters]` (every division exact, constant
//! pivots preferred), with the one non-degeneracy condition `det <> 0` explicit (a case split
//! whose degenerate branch `det = 0` goes equation by equation, or a generic assumption).
//! Otherwise this step is applied repeatedly, preferring an equation with a constant
//! coefficient (the driver does so): Gaussian elimination by exact substitution.

use crate::arith::Rel;
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::{Atom, Formula};
use crate::poly::{bareiss_det, MPoly, Var};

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
    // Checked before anything is built: the substitution multiplies x's degree k by that of
    // num (or den) in every variable.
    let top = num.max_exponent().max(den.max_exponent());
    budget.degree("linear equations", u128::from(k) * u128::from(top) + u128::from(atom.poly.max_exponent()))?;
    let cs = atom.poly.coeffs_in_budgeted(x, "linear equations", budget)?;
    // sum_i cs[i] num^i den^(k-i). A sparse atom (few non-zero cs[i], e.g. y^10000 - 2) takes
    // each power by repeated squaring; a dense one keeps every power of the running products.
    let used: Vec<usize> = (0..cs.len()).filter(|&i| !cs[i].is_zero()).collect();
    let sparse = (used.len() as u64) * u64::from(32 - k.leading_zeros()) < u64::from(k);
    let powers = |p: &MPoly| -> Result<Vec<MPoly>> {
        if sparse {
            let mut out = vec![MPoly::zero(); k as usize + 1];
            for &i in &used {
                for j in [i, k as usize - i] {
                    if out[j].is_zero() {
                        out[j] = p.pow_budgeted(j as u32, budget)?;
                    }
                }
            }
            Ok(out)
        } else {
            let mut out = vec![MPoly::one()];
            for i in 1..=k as usize {
                let next = out[i - 1].mul_budgeted(p, budget)?;
                out.push(next);
            }
            Ok(out)
        }
    };
    let num_pows = powers(num)?;
    let den_pows = powers(den)?;
    let mut q = MPoly::zero();
    for &i in &used {
        let t = cs[i].mul_budgeted(&num_pows[i], budget)?.mul_budgeted(&den_pows[k as usize - i], budget)?;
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
            if best.as_ref().map_or(true, |(k, _)| key < *k) {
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

// ---------------------------------------------------------------------------------------------
// Square systems with parametric coefficients: Bareiss and Cramer

/// Largest square system solved at once (larger ones go equation by equation).
pub const MAX_SYSTEM: usize = 8;

/// A square linear system among the top-level conjuncts, solved by Cramer's rule with
/// fraction-free (Bareiss) determinants: `x_i = nums[i] / det`.
#[derive(Debug, Clone)]
pub struct SystemStep {
    /// The solved variables with their values `nums[i] / det`.
    pub values: Vec<(Var, RootTerm)>,
    /// The determinant (non-constant: a constant one is left to [`eliminate_by`]).
    pub det: MPoly,
    /// `det <> 0 and phi[x_i := nums[i]/det]` (without the guard under a generic assumption).
    pub solved: Formula,
    /// `det = 0 and phi`, in which the variables are still to be eliminated (equation by
    /// equation); `None` under a generic assumption.
    pub degenerate: Option<Formula>,
    /// The generic assumption `det <> 0`, if one was made.
    pub assumption: Option<Formula>,
}

/// The square systems's rows: the top-level equations of total degree 1 in `vars` with
/// coefficients free of `vars`, if there are `n >= 2` of them in exactly `n` of the variables,
/// `n <= MAX_SYSTEM`, and some coefficient is not constant. Returns the conjunct indices, the
/// variables, the coefficient rows and the right-hand sides (`sum_j A_ij x_j = rhs_i`).
#[allow(clippy::type_complexity)]
fn square_system(phi: &Formula, vars: &[Var]) -> Option<(Vec<usize>, Vec<Var>, Vec<Vec<MPoly>>, Vec<MPoly>)> {
    let mut rows: Vec<(usize, Vec<(Var, MPoly)>, MPoly)> = Vec::new();
    for (index, c) in conjuncts(phi).into_iter().enumerate() {
        let Formula::Atom(atom) = c else { continue };
        if atom.rel != Rel::Eq {
            continue;
        }
        let mut coeffs = Vec::new();
        let mut rest = atom.poly.clone();
        let mut linear = true;
        for &x in vars {
            match atom.poly.degree_in(x) {
                0 => {}
                1 => {
                    let (a, _) = linear_coeffs(&rest, x).expect("degree 1");
                    if vars.iter().any(|&y| a.contains_var(y)) {
                        linear = false;
                        break;
                    }
                    rest = &rest - &(&a * &MPoly::var(x));
                    coeffs.push((x, a));
                }
                _ => {
                    linear = false;
                    break;
                }
            }
        }
        if linear && !coeffs.is_empty() && vars.iter().all(|&y| !rest.contains_var(y)) {
            rows.push((index, coeffs, -&rest));
        }
    }
    let mut used: Vec<Var> = Vec::new();
    for (_, cs, _) in &rows {
        for (x, _) in cs {
            if !used.contains(x) {
                used.push(*x);
            }
        }
    }
    let n = rows.len();
    if n < 2 || n != used.len() || n > MAX_SYSTEM {
        return None;
    }
    if rows.iter().all(|(_, cs, _)| cs.iter().all(|(_, a)| a.as_constant().is_some())) {
        return None;
    }
    let matrix: Vec<Vec<MPoly>> = rows
        .iter()
        .map(|(_, cs, _)| used.iter().map(|x| cs.iter().find(|(y, _)| y == x).map_or_else(MPoly::zero, |(_, a)| a.clone())).collect())
        .collect();
    let rhs = rows.iter().map(|(_, _, r)| r.clone()).collect();
    Some((rows.iter().map(|r| r.0).collect(), used, matrix, rhs))
}

/// `p rel 0` with `x_i := nums[i] / den` for all `i` at once, cleared of `den` by
/// `den^(k + k mod 2)` (`k` the total degree in the `x_i`; `den^k` for `=` and `<>`).
fn subst_common(atom: &Atom, xs: &[Var], nums: &[MPoly], den: &MPoly, budget: &Budget) -> Result<Atom> {
    let k = atom.poly.terms().map(|(m, _)| xs.iter().map(|&x| m.degree_in(x)).sum::<u32>()).max().unwrap_or(0);
    if k == 0 {
        return Ok(atom.clone());
    }
    // Checked before anything is built (as in `subst_atom`).
    let top = nums.iter().map(MPoly::max_exponent).chain([den.max_exponent()]).max().unwrap_or(0);
    budget.degree("linear equations", u128::from(k) * u128::from(top) + u128::from(atom.poly.max_exponent()))?;
    // Only the powers of den the terms use, each by repeated squaring: a sparse atom of high
    // degree must not build all k + 1 of them.
    let mut den_pows: std::collections::BTreeMap<u32, MPoly> = std::collections::BTreeMap::new();
    for (m, _) in atom.poly.terms() {
        let e: u32 = xs.iter().map(|&x| m.degree_in(x)).sum();
        if !den_pows.contains_key(&(k - e)) {
            den_pows.insert(k - e, den.pow_budgeted(k - e, budget)?);
        }
    }
    let mut q = MPoly::zero();
    for (m, c) in atom.poly.terms() {
        let mut t = MPoly::term(c.clone(), xs.iter().fold(m.clone(), |acc, &x| acc.without(x)));
        let mut e = 0;
        for (i, &x) in xs.iter().enumerate() {
            let d = m.degree_in(x);
            if d > 0 {
                t = t.mul_budgeted(&nums[i].pow_budgeted(d, budget)?, budget)?;
                e += d;
            }
        }
        t = t.mul_budgeted(&den_pows[&(k - e)], budget)?;
        q = &q + &t;
    }
    if k % 2 == 1 && !matches!(atom.rel, Rel::Eq | Rel::Ne) {
        q = q.mul_budgeted(den, budget)?;
    }
    Ok(Atom::new(q, atom.rel))
}

/// Solve a square parametric linear system of `ex vars: phi` at once (see [`SystemStep`]);
/// `None` when `phi` has none (see `square_system`) or its determinant vanishes identically.
///
/// # Errors
/// [`crate::Error::Budget`].
pub fn solve_system(phi: &Formula, vars: &[Var], generic: bool, params: &[Var], budget: &Budget) -> Result<Option<SystemStep>> {
    let Some((_, xs, a, rhs)) = square_system(phi, vars) else { return Ok(None) };
    budget.spend("linear equations", (xs.len() * xs.len()) as u64)?;
    let det = bareiss_det(a.clone(), budget)?;
    if det.is_zero() || det.as_constant().is_some() {
        // Singular (go equation by equation), or constant pivots suffice.
        return Ok(None);
    }
    let mut nums = Vec::with_capacity(xs.len());
    for i in 0..xs.len() {
        let mut ai = a.clone();
        for (r, row) in ai.iter_mut().enumerate() {
            row[i] = rhs[r].clone();
        }
        nums.push(bareiss_det(ai, budget)?);
    }
    let mut err = None;
    let solved_phi = phi.map_atoms(&mut |atom: &Atom| {
        if err.is_some() {
            return Formula::True;
        }
        match subst_common(atom, &xs, &nums, &det, budget) {
            Ok(s) => match s.poly.as_constant() {
                Some(c) => if s.rel.holds(c.sign()) { Formula::True } else { Formula::False },
                None => Formula::Atom(s),
            },
            Err(e) => {
                err = Some(e);
                Formula::True
            }
        }
    });
    if let Some(e) = err {
        return Err(e);
    }
    let values = xs.iter().zip(&nums).map(|(&x, n)| (x, RootTerm::rational(n.clone(), det.clone()))).collect();
    let nonzero = Formula::atom(det.clone(), Rel::Ne);
    if generic && det.vars().iter().all(|v| params.contains(v)) {
        return Ok(Some(SystemStep { values, det, solved: solved_phi, degenerate: None, assumption: Some(nonzero) }));
    }
    Ok(Some(SystemStep {
        values,
        solved: Formula::and(vec![nonzero, solved_phi]),
        degenerate: Some(Formula::and(vec![Formula::atom(det.clone(), Rel::Eq), phi.clone()])),
        det,
        assumption: None,
    }))
}
