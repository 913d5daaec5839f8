//! The exact one-variable decision.
//!
//! Given a quantifier-free formula `phi(t)` whose atoms are polynomials in `t` with rational
//! coefficients and an interval `I` (rational or algebraic ends, each open, closed or infinite),
//! decide `exists t in I: phi` or `forall t in I: phi`.
//!
//! Method (a one-dimensional CAD): the real roots of every atom polynomial that lie inside `I`,
//! together with the closed ends of `I`, cut `I` into finitely many *cells* (points and open
//! gaps) on each of which every atom has a constant sign, so the formula has a constant truth
//! value. Each cell is tested at one exact sample: the point itself (an algebraic number), or the
//! simplest rational inside a gap. Cells are visited in increasing order, so the first
//! counterexample of a `forall` is the earliest failing cell. No floating-point value takes part
//! in any decision.

use crate::algebraic::Real;
use crate::arith::{Bound, Interval, Rat, Sign};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{UPoly, Var, ZPoly};
use std::collections::HashMap;

/// Which quantifier is being decided.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantifier {
    Exists,
    Forall,
}

/// A cell of the decomposition of `I`: a point, or the open gap between two points (or
/// infinities).
#[derive(Debug, Clone)]
pub enum Cell {
    Point(Real),
    Gap { lo: Option<Real>, hi: Option<Real>, sample: Rat },
}

impl Cell {
    /// The cell's exact sample point.
    pub fn sample(&self) -> Real {
        match self {
            Cell::Point(r) => r.clone(),
            Cell::Gap { sample, .. } => Real::from_rat(sample.clone()),
        }
    }
    /// The infimum of the cell (`None` for `-inf`).
    pub fn infimum(&self) -> Option<Real> {
        match self {
            Cell::Point(r) => Some(r.clone()),
            Cell::Gap { lo, .. } => lo.clone(),
        }
    }
}

/// The outcome of [`decide_interval`].
#[derive(Debug, Clone)]
pub struct Decision {
    /// Whether the quantified statement is true.
    pub holds: bool,
    /// For `exists` and true: a witness. For `forall` and false: the sample of the earliest
    /// failing cell (a counterexample). Otherwise `None`.
    pub point: Option<Real>,
    /// The cell `point` was taken from (its infimum is the first time the statement fails, for a
    /// `forall`).
    pub cell: Option<Cell>,
}

/// Decide `Q t in iv: phi`, where `phi` is quantifier-free with no variable other than `t`.
///
/// Given: a quantifier `q`, the variable `t`, a quantifier-free formula `phi` whose atoms are
/// polynomials in `t` only, an interval `iv` of reals.
/// Returns: whether the statement holds, with the witness (exists) or earliest counterexample
/// (forall) as an exact real.
/// Such that: every sign used was computed exactly.
///
/// # Errors
/// [`Error::Unsupported`] if `phi` has a quantifier or another variable; [`Error::Budget`] if
/// the budget runs out (stage "root isolation", "sign evaluation").
///
/// # Complexity
/// Dominated by root isolation of the atoms' polynomials (Descartes' method).
pub fn decide_interval(
    q: Quantifier,
    t: Var,
    phi: &Formula,
    iv: &Interval<Real>,
    budget: &Budget,
) -> Result<Decision> {
    if !phi.is_quantifier_free() {
        return Err(Error::unsupported(
            "the one-variable decision needs a quantifier-free formula",
            None,
        ));
    }
    // Step 1: the atoms' polynomials as univariate polynomials in t, each distinct one
    // converted once to its primitive integer form (kept for every sign evaluation below).
    let mut prepared: Vec<Prepared> = Vec::new();
    let mut of_atom: HashMap<*const Atom, AtomSign> = HashMap::new();
    let ends = rational_ends(iv);
    for atom in phi.atoms() {
        let u = univariate(atom, t, budget)?;
        let entry = match u.as_constant() {
            Some(c) => AtomSign::Constant(c.sign()),
            None => AtomSign::Poly(match prepared.iter().position(|p| p.u == u) {
                Some(k) => k,
                None => {
                    prepared.push(Prepared::new(u, ends.as_ref(), budget)?);
                    prepared.len() - 1
                }
            }),
        };
        of_atom.insert(atom as *const Atom, entry);
    }
    // Step 2: the decomposition of iv into sign-invariant cells.
    let cells = decompose_prepared(&prepared, iv, budget)?;
    // Step 3: test one sample per cell, in increasing order.
    for cell in cells {
        budget.spend("sign evaluation", 1)?;
        let point = cell.sample();
        let value = phi.eval_with(&mut |atom: &Atom| {
            let sign = match of_atom.get(&(atom as *const Atom)).expect("every atom was prepared") {
                AtomSign::Constant(s) => *s,
                AtomSign::Poly(k) => match &prepared[*k].form {
                    Form::SignOnInterval(s) => *s,
                    Form::Primitive(scale, z) => *scale * point.sign_of_z_budgeted(z, budget)?,
                },
            };
            Ok::<bool, Error>(atom.rel.holds(sign))
        })?;
        match (q, value) {
            (Quantifier::Exists, true) => {
                return Ok(Decision { holds: true, point: Some(cell.sample()), cell: Some(cell) })
            }
            (Quantifier::Forall, false) => {
                return Ok(Decision { holds: false, point: Some(cell.sample()), cell: Some(cell) })
            }
            _ => {}
        }
    }
    Ok(Decision { holds: q == Quantifier::Forall, point: None, cell: None })
}

/// A non-constant atom polynomial of the one-variable decision.
struct Prepared {
    u: UPoly,
    form: Form,
}

enum Form {
    /// `u` has this sign at every point of the closed interval between the rational ends
    /// (certified by [`crate::roots::bernstein::sign_on`]): no root inside, no evaluation.
    SignOnInterval(Sign),
    /// `u = scale * z` with `z` primitive over the integers (`scale` as a sign: only signs are
    /// needed).
    Primitive(Sign, ZPoly),
}

impl Prepared {
    /// `ends`: the interval's ends when both are rational and `lo < hi`.
    fn new(u: UPoly, ends: Option<&(Rat, Rat)>, budget: &Budget) -> Result<Prepared> {
        if let Some((a, b)) = ends {
            budget.charge_words("root isolation", crate::roots::bernstein::range_enclosure_words(&u, a, b))?;
            if let Some(s) = crate::roots::bernstein::sign_on(&u, a, b) {
                return Ok(Prepared { u, form: Form::SignOnInterval(s) });
            }
        }
        let (c, z) = u.to_primitive_z_budgeted("polynomial gcd", budget)?;
        Ok(Prepared { u, form: Form::Primitive(c.sign(), z) })
    }
}

/// Both ends of `iv` when they are rational and `lo < hi`.
fn rational_ends(iv: &Interval<Real>) -> Option<(Rat, Rat)> {
    match (iv.lo.value().and_then(Real::as_rat), iv.hi.value().and_then(Real::as_rat)) {
        (Some(a), Some(b)) if a < b => Some((a.clone(), b.clone())),
        _ => None,
    }
}

/// How an atom's sign is found: a constant, or the prepared polynomial at that index.
enum AtomSign {
    Constant(Sign),
    Poly(usize),
}

fn univariate(atom: &Atom, t: Var, budget: &Budget) -> Result<UPoly> {
    atom.poly.to_upoly_budgeted(t, "one-variable decision", budget)?.ok_or_else(|| {
        let others: Vec<String> =
            atom.poly.vars().into_iter().filter(|&v| v != t).map(|v| v.name().to_string()).collect();
        Error::unsupported(
            format!(
                "atom `{atom}` has variables other than `{t}` ({}); the one-variable decision needs a single variable",
                others.join(", ")
            ),
            None,
        )
    })
}

/// The sign-invariant cells of `iv` for `polys`, in increasing order.
pub fn decompose(polys: &[UPoly], iv: &Interval<Real>, budget: &Budget) -> Result<Vec<Cell>> {
    let mut prepared = Vec::with_capacity(polys.len());
    let ends = rational_ends(iv);
    for p in polys.iter().filter(|p| p.degree().unwrap_or(0) > 0) {
        prepared.push(Prepared::new(p.clone(), ends.as_ref(), budget)?);
    }
    decompose_prepared(&prepared, iv, budget)
}

fn decompose_prepared(polys: &[Prepared], iv: &Interval<Real>, budget: &Budget) -> Result<Vec<Cell>> {
    if Real::interval_is_empty(iv, budget)? {
        return Ok(Vec::new());
    }
    // Rational ends: a polynomial Descartes proves root-free inside (lo, hi) contributes no
    // cell boundary, and its isolation (square-free decomposition, every real root, rational
    // root searches) is skipped. The typical obstacle along a segment is far from the segment
    // at most times, so this is the common case of the planner's checks.
    let ends = rational_ends(iv);
    // All roots of all polynomials, sorted and without repeats (budgeted comparisons).
    let mut roots: Vec<Real> = Vec::new();
    for p in polys {
        let z = match &p.form {
            Form::SignOnInterval(_) => continue,
            Form::Primitive(_, z) => z,
        };
        if let Some((a, b)) = &ends {
            if crate::roots::no_root_between_z(z, a, b, budget)? {
                continue;
            }
        }
        for (r, _) in Real::roots_of_z(z, budget)? {
            roots.push(r);
        }
    }
    let roots = Real::sort_dedup_budgeted(roots, budget)?;
    // Keep the roots strictly inside iv.
    let lo = iv.lo.value().cloned();
    let hi = iv.hi.value().cloned();
    let mut inside = Vec::with_capacity(roots.len());
    for r in roots {
        let above = match &lo {
            Some(a) => r.cmp_budgeted(a, budget)? == std::cmp::Ordering::Greater,
            None => true,
        };
        if above && hi.as_ref().map_or(Ok(true), |b| r.cmp_budgeted(b, budget).map(|o| o == std::cmp::Ordering::Less))? {
            inside.push(r);
        }
    }
    // Boundaries of the gaps: lo end, the roots, hi end.
    let mut cells = Vec::with_capacity(2 * inside.len() + 3);
    if let Bound::Closed(a) = &iv.lo {
        cells.push(Cell::Point(a.clone()));
    }
    let mut left = lo.clone();
    for r in inside {
        cells.push(gap(left.clone(), Some(r.clone()), budget)?);
        cells.push(Cell::Point(r.clone()));
        left = Some(r);
    }
    // The last gap, up to the upper end (a degenerate closed interval [a, a] has no gap).
    let degenerate = match (&lo, &hi) {
        (Some(a), Some(b)) => a.eq_budgeted(b, budget)?,
        _ => false,
    };
    if !degenerate {
        cells.push(gap(left, hi.clone(), budget)?);
    }
    if let Bound::Closed(b) = &iv.hi {
        let same = match &lo {
            Some(a) => a.eq_budgeted(b, budget)?,
            None => false,
        };
        if !same || !iv.lo.is_closed() {
            cells.push(Cell::Point(b.clone()));
        }
    }
    Ok(cells)
}

fn gap(lo: Option<Real>, hi: Option<Real>, budget: &Budget) -> Result<Cell> {
    let sample = match (&lo, &hi) {
        (Some(a), Some(b)) => Real::simplest_between_budgeted(a, b, budget)?,
        (Some(a), None) => {
            let (_, h) = a.enclosure();
            Rat::from_int(h.floor()) + Rat::one()
        }
        (None, Some(b)) => {
            let (l, _) = b.enclosure();
            Rat::from_int(l.ceil()) - Rat::one()
        }
        (None, None) => Rat::zero(),
    };
    Ok(Cell::Gap { lo, hi, sample })
}

/// The answer for a closed formula.
#[derive(Debug, Clone)]
pub struct ClosedDecision {
    pub truth: bool,
    /// The outermost quantifier's witness (true `ex`) or counterexample (false `all`).
    pub witness: Option<(Var, Quantifier, Real)>,
}

/// Decide a closed formula in which at most one variable occurs (possibly quantified several
/// times, e.g. `ex t: t > 0 and all t: t^2 >= 0`).
///
/// # Errors
/// [`Error::Unsupported`] for free variables or two or more distinct variables;
/// [`Error::Budget`] if the budget runs out.
pub fn decide_closed(f: &Formula, budget: &Budget) -> Result<ClosedDecision> {
    let free = f.free_vars();
    if !free.is_empty() {
        let names: Vec<&str> = free.iter().map(|v| v.name()).collect();
        return Err(Error::unsupported(
            format!(
                "the formula has free variable{} {}: eliminating quantifiers with parameters needs virtual substitution or CAD, which are not in this release",
                if names.len() == 1 { "" } else { "s" },
                names.join(", ")
            ),
            Some(format!("bind every variable with `ex` or `all`, e.g. `ex {}: ...`", names[0])),
        ));
    }
    let vars = f.all_vars();
    if vars.len() > 1 {
        let names: Vec<&str> = vars.iter().map(|v| v.name()).collect();
        return Err(Error::unsupported(
            format!(
                "the formula has {} variables ({}); this release decides formulas in one variable only (general quantifier elimination is not available yet)",
                names.len(),
                names.join(", ")
            ),
            None,
        ));
    }
    closed(f, budget, true)
}

fn closed(f: &Formula, budget: &Budget, outer: bool) -> Result<ClosedDecision> {
    let plain = |truth| Ok(ClosedDecision { truth, witness: None });
    match f {
        Formula::True => plain(true),
        Formula::False => plain(false),
        Formula::Atom(a) => match a.constant_truth() {
            Some(t) => plain(t),
            None => Err(Error::unsupported(format!("atom `{a}` is not closed"), None)),
        },
        Formula::Not(g) => plain(!closed(g, budget, false)?.truth),
        Formula::And(gs) => {
            for g in gs {
                if !closed(g, budget, false)?.truth {
                    return plain(false);
                }
            }
            plain(true)
        }
        Formula::Or(gs) => {
            for g in gs {
                if closed(g, budget, false)?.truth {
                    return plain(true);
                }
            }
            plain(false)
        }
        Formula::Implies(a, b) => {
            plain(!closed(a, budget, false)?.truth || closed(b, budget, false)?.truth)
        }
        Formula::Equiv(a, b) => {
            plain(closed(a, budget, false)?.truth == closed(b, budget, false)?.truth)
        }
        Formula::Exists(vs, body) | Formula::Forall(vs, body) => {
            let q = if matches!(f, Formula::Exists(..)) { Quantifier::Exists } else { Quantifier::Forall };
            let t = vs[0];
            // Closed subformulas of the body (re-quantifications of t) become constants.
            let body = fold_closed(body, budget)?;
            let d = decide_interval(q, t, &body, &Interval::whole(), budget)?;
            let witness = if outer { d.point.map(|p| (t, q, p)) } else { None };
            Ok(ClosedDecision { truth: d.holds, witness })
        }
    }
}

/// Replace every quantified (hence closed, in a one-variable formula) subformula by its truth.
fn fold_closed(f: &Formula, budget: &Budget) -> Result<Formula> {
    Ok(match f {
        Formula::Exists(..) | Formula::Forall(..) => {
            if closed(f, budget, false)?.truth {
                Formula::True
            } else {
                Formula::False
            }
        }
        Formula::Not(g) => Formula::Not(Box::new(fold_closed(g, budget)?)),
        Formula::And(gs) => Formula::And(gs.iter().map(|g| fold_closed(g, budget)).collect::<Result<_>>()?),
        Formula::Or(gs) => Formula::Or(gs.iter().map(|g| fold_closed(g, budget)).collect::<Result<_>>()?),
        Formula::Implies(a, b) => {
            Formula::Implies(Box::new(fold_closed(a, budget)?), Box::new(fold_closed(b, budget)?))
        }
        Formula::Equiv(a, b) => {
            Formula::Equiv(Box::new(fold_closed(a, budget)?), Box::new(fold_closed(b, budget)?))
        }
        other => other.clone(),
    })
}
