//! The quantifier-elimination driver: from a formula to an equivalent quantifier-free one, with
//! answers and an exact witness point.
//!
//! # Method
//! 1. A closed formula in at most one variable goes to the exact one-variable decision
//!    ([`super::decide_closed`]) as before (method `auto` only).
//! 1b. A closed sentence `ex c: all t: lo <= t <= hi ==> phi` (one universal variable, guarded
//!    conjuncts) goes to the exists-forall decision ([`super::ef`], method `auto`, in half the
//!    budget; method `ef` alone); without a verdict the steps below run unchanged on what is left,
//!    and the reply's `method` (or budget error) says what was tried.
//! 2. [`super::normal::prenex`]: negation normal form, bound variables renamed apart, blocks of
//!    equal quantifiers with the fewest alternations.
//! 3. Equations first, across inner blocks: for an `ex` block, a top-level conjunct
//!    `a*x + b = 0` of the matrix with constant `a`, in which no variable of an inner block
//!    occurs, commutes with the inner quantifiers (`Q y: (E and R)` is `E and Q y: R` when `y`
//!    is not in `E`), so `x := -b/a` is substituted before anything else (this is what removes
//!    the coefficient variables of the paper's segment formula before its `all s`).
//! 4. Blocks innermost first. `all X: phi` is `not ex X: not phi`. An `ex` block works on a list
//!    of disjuncts, each with the variables still to eliminate: a disjunction is split (`ex`
//!    distributes over `or`); a disjunct closed in one remaining variable is decided by the
//!    one-variable decision (method `auto`); a linear equation with a constant pivot eliminates
//!    its variable exactly; else a square parametric linear system is solved at once by Cramer's
//!    rule with Bareiss determinants (one condition `det <> 0`: a case split whose degenerate
//!    branch goes equation by equation, or a generic assumption); else a linear equation with a
//!    parametric pivot (case split or generic assumption); otherwise the variable of least
//!    degree (then fewest atoms) goes to virtual substitution, which needs degree at most 2
//!    after degree reduction (higher-degree variables are tried in turn).
//!    Every intermediate formula is simplified ([`super::simplify::simplify`]).
//! 5. Answers (outermost block, when it is `ex`; none when it is `all`): per final disjunct its
//!    guard and the values of the block's variables, listed in reverse order of elimination, so
//!    each value mentions only the free variables and the variables listed before it (this
//!    dependency order can differ from the block's written order). A value that is no root term
//!    (an algebraic number of degree above 2 from the one-variable decision, or a root of a root
//!    term after degree reduction) is left out and `method` says so.
//! 6. Witness point (closed formulas: a true `ex` block, or a false `all` block as a
//!    counterexample): variables outermost first; for `y_i`, the formula
//!    `ex y_(i+1) ... y_k: M` with the values already chosen substituted is eliminated to a
//!    formula in `y_i` alone, and the one-variable decision picks a true cell, preferring a
//!    rational sample; so infinitesimal and infinite test values never need resolving. An
//!    irrational value is allowed only for the last variable (a variable forced to one is moved
//!    last). When the written order fails (a sub-elimination needs CAD, or two values would be
//!    irrational), the reverse of each true disjunct's elimination order is tried (it repeats
//!    steps known to succeed), then the written order reversed, then a search: rational sample
//!    values for all variables but one, the last decided by the one-variable decision; then
//!    each disjunct alone, and groups of conjuncts that share no variable, one point per group
//!    (each with its own irrational coordinate). Substituting an algebraic value into the other
//!    variables is not implemented, so two coupled irrational coordinates leave the point
//!    `None`, and `method` says why. Every point is verified exactly against the block's matrix
//!    (rational evaluation, and exact sign evaluation of univariate polynomials at the
//!    algebraic value).
//!
//! Degree above 2 in every remaining variable of a disjunct: method `auto` eliminates that
//! disjunct's remaining variables by CAD ([`super::cad`]), with every other variable free;
//! method `vs` says "needs CAD", naming the variable and atom.

use std::collections::{BTreeMap, BTreeSet};

use crate::algebraic::Real;
use crate::arith::{Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::poly::{MPoly, Var};

use super::lineq::{self, Search};
use super::normal::{nnf, prenex};
use super::vs::{self, VsContext};
pub use super::witness::{enclose, value_at};
use super::{decide_closed, Answer, DecidedBy, Method, QeOptions, QeOutput, Quantifier, RootTerm, TestValue};

/// Eliminate the quantifiers of `f`.
///
/// Given: any formula, options (method, answers, generic), a budget.
/// Returns: a quantifier-free formula in the free variables of `f` equivalent to `f` (under the
/// reported assumptions in generic mode), with answers and a witness point where requested and
/// available (see the module header), and the methods used in words.
///
/// # Errors
/// [`Error::Unsupported`] ("needs CAD") when a block cannot be finished by linear equations,
/// virtual substitution (degree at most 2) or the one-variable decision;
/// [`Error::Budget`] naming the stage.
pub fn eliminate(f: &Formula, opts: &QeOptions, budget: &Budget) -> Result<QeOutput> {
    budget.spend("quantifier elimination", 1)?;
    // The atoms' normal forms are shared by the whole elimination's simplifications.
    let _atoms = super::simplify::AtomCache::enter();
    if f.is_quantifier_free() {
        let result = simplify(f, budget)?;
        return Ok(QeOutput {
            result,
            answers: Vec::new(),
            assumptions: Vec::new(),
            point: None,
            method: "simplification (the formula has no quantifiers)".to_string(),
            decided_by: DecidedBy::Simplification,
            cad: None,
            exists_forall: None,
        });
    }
    if opts.method == Method::Auto && f.is_closed() && f.all_vars().len() <= 1 {
        return closed_one_variable(f, opts, budget);
    }
    if opts.method == Method::Cad {
        return super::cad::eliminate(f, opts, budget);
    }
    if opts.method == Method::ExistsForall {
        let mut notes = Vec::new();
        return match super::ef::decide(f, budget, &mut notes)? {
            Some(out) => Ok(out),
            None if notes.is_empty() => Err(Error::unsupported(
                "the exists-forall decision needs a closed sentence `ex c1, ..., cn: all t: lo <= t <= hi ==> phi` (one universal variable; every conjunct with t guarded by bounds on t)",
                Some("use method auto, which decides every formula (CAD is its complete fallback)".to_string()),
            )),
            None => Err(Error::unsupported(notes.join("; "), Some("use method auto: CAD is the complete fallback".to_string()))),
        };
    }
    if opts.method == Method::Auto && f.is_closed() {
        // Exists-forall sentences first, in half the budget (issue 12); without a verdict the
        // dispatch below runs unchanged with what is left, and says what was tried.
        let half = Budget::new(budget.remaining() / 2);
        let mut notes = Vec::new();
        let tried = super::ef::decide(f, &half, &mut notes);
        budget.spend("exists-forall refinement", half.spent().max(1))?;
        match tried {
            Ok(Some(out)) => return Ok(out),
            Ok(None) => {}
            Err(Error::Budget(b)) => notes.push(format!("the exists-forall decision ran out of its half of the budget: {b}")),
            Err(e) => return Err(e),
        }
        if !notes.is_empty() {
            return match auto(f, opts, budget) {
                Ok(mut out) => {
                    out.method.push_str(&format!("; before: {}", notes.join("; ")));
                    Ok(out)
                }
                Err(Error::Budget(mut b)) => {
                    let r = b.reached.take().map(|r| format!("{r}; ")).unwrap_or_default();
                    b.reached = Some(format!("{r}before: {}", notes.join("; ")));
                    Err(Error::Budget(b))
                }
                Err(e) => Err(e),
            };
        }
    }
    if opts.method == Method::Auto {
        return auto(f, opts, budget);
    }
    pipeline(f, opts, budget)
}

/// Method `auto` after the one-variable and exists-forall decisions: the pipeline in half the
/// budget, then CAD.
fn auto(f: &Formula, opts: &QeOptions, budget: &Budget) -> Result<QeOutput> {
    // A sentence whose innermost block CAD decides on full-dimensional cells only (an `ex`
    // block over strict atoms, an `all` block over non-strict ones: every sample rational,
    // the witness point a by-product) goes to CAD first, in half the budget: virtual
    // substitution's case splits multiply with each variable, and its witness point costs
    // further eliminations (McCallum's balls: 17 k steps by CAD, 133 k by substitution).
    // (Not when answers are asked for: CAD gives no witness terms.)
    if f.is_closed() && !opts.answers && sectors_first(f, budget)? {
        let half = Budget::new(budget.remaining() / 2);
        let first = super::cad::eliminate(f, opts, &half);
        budget.spend("quantifier elimination", half.spent().max(1))?;
        match first {
            Ok(out) => return Ok(out),
            Err(Error::Unsupported { .. }) => {}
            Err(Error::Budget(b)) if !b.is_size_limit() => {}
            Err(e) => return Err(e),
        }
    }
    // CAD for what the pipeline cannot do (degree above 2 everywhere), and for what it
    // cannot do in half the budget (virtual substitution's case splits explode where CAD's
    // cells stay few).
    let half = Budget::new(budget.remaining() / 2);
    let first = pipeline(f, opts, &half);
    budget.spend("quantifier elimination", half.spent().max(1))?;
    match first {
        Err(Error::Unsupported { .. }) => super::cad::eliminate(f, opts, budget),
        // Out of budget in CAD on a disjunct virtual substitution left: CAD on the whole
        // formula would only be larger.
        Err(Error::Budget(b)) if b.reached.as_deref().is_some_and(|r| r.contains(RESIDUAL)) => {
            Err(Error::Budget(crate::budget::BudgetExceeded { limit: budget.limit(), ..b }))
        }
        Err(Error::Budget(b)) if !b.is_size_limit() => super::cad::eliminate(f, opts, budget),
        Err(Error::Budget(b)) => Err(Error::Budget(crate::budget::BudgetExceeded { limit: budget.limit(), ..b })),
        other => other,
    }
}

/// Whether `f`'s innermost quantifier block is decided on sectors only by CAD
/// ([`super::cad::lifting::sectors_suffice`] on the prepared matrix).
fn sectors_first(f: &Formula, budget: &Budget) -> Result<bool> {
    let prep = super::cad::prepare(f, budget)?;
    Ok(match prep.blocks.last() {
        Some((q, _)) => super::cad::lifting::sectors_suffice(&prep.matrix, *q),
        None => false,
    })
}

/// Marks a budget error from CAD on a disjunct that virtual substitution left.
const RESIDUAL: &str = "CAD on a disjunct left by virtual substitution";

/// Linear equations, virtual substitution and the one-variable decision (methods `vs`, and
/// `auto` before CAD).
fn pipeline(f: &Formula, opts: &QeOptions, budget: &Budget) -> Result<QeOutput> {
    let mut d = Driver { opts, params: f.free_vars(), assumptions: Vec::new(), used: BTreeMap::new(), notes: Vec::new(), budget };
    let p = prenex(f);
    let mut blocks = p.blocks;
    let mut matrix = simplify(&p.matrix, budget)?;
    let outer_vars: Vec<Var> = blocks.first().map(|b| b.1.clone()).unwrap_or_default();

    // Step 3: equations first, outermost ex block first.
    let mut presolved: Vec<(Var, RootTerm)> = Vec::new();
    let mut presolved_eqs: Vec<Formula> = Vec::new();
    for i in 0..blocks.len() {
        if blocks[i].0 != Quantifier::Exists {
            continue;
        }
        let avoid: Vec<Var> = blocks[i + 1..].iter().flat_map(|b| b.1.iter().copied()).collect();
        loop {
            let s = Search { vars: &blocks[i].1, avoid: &avoid, parametric: false };
            let Some(eq) = lineq::find_equation(&matrix, s) else { break };
            let step = lineq::eliminate_by(&matrix, &eq, false, &[], budget)?;
            d.count("linear equations", eq.var);
            if i == 0 {
                presolved_eqs.push(Formula::atom(&(&eq.a * &MPoly::var(eq.var)) + &eq.b, Rel::Eq));
                presolved.push((eq.var, step.value.clone()));
            }
            blocks[i].1.retain(|&v| v != eq.var);
            matrix = simplify(&step.solved, budget)?;
        }
    }

    // Step 4: inner blocks, innermost first.
    for i in (1..blocks.len()).rev() {
        let (q, vars) = blocks[i].clone();
        matrix = d.block(q, &vars, &matrix)?;
    }

    // The outermost block, with answers.
    let mut answers = Vec::new();
    let mut point_orders: Vec<Vec<Var>> = Vec::new();
    let result = match blocks.first().cloned() {
        None => matrix.clone(),
        Some((Quantifier::Exists, vars)) => {
            let ds = d.exists(&vars, &matrix, opts.answers)?;
            // The reverse of each true disjunct's elimination order: choosing the point's
            // values in that order repeats steps that are known to succeed.
            for (guard, vals) in &ds {
                if *guard == Formula::True {
                    let order: Vec<Var> = vals.iter().rev().map(|(v, _)| *v).filter(|v| vars.contains(v)).collect();
                    if !point_orders.contains(&order) {
                        point_orders.push(order);
                    }
                }
            }
            if opts.answers {
                for (guard, vals) in &ds {
                    let mut values: Vec<(Var, TestValue)> = vals.iter().rev().cloned().collect();
                    values.extend(presolved.iter().rev().map(|(v, t)| (*v, TestValue::Term(t.clone()))));
                    answers.push(Answer { guard: guard.clone(), values });
                }
            }
            Formula::or(ds.into_iter().map(|(g, _)| g).collect())
        }
        Some((Quantifier::Forall, vars)) => {
            let neg = nnf(&matrix.clone().not());
            let ds = d.exists(&vars, &neg, false)?;
            nnf(&Formula::or(ds.into_iter().map(|(g, _)| g).collect()).not())
        }
    };
    let mut result = simplify(&result, budget)?;
    if f.is_closed() {
        // Every atom is constant now; fold whatever the simplifier left.
        if let Some(t) = result.eval(&|_| None) {
            result = if t { Formula::True } else { Formula::False };
        }
    }

    // Step 6: the witness point.
    let mut point = None;
    if f.is_closed() {
        let want = match blocks.first() {
            Some((Quantifier::Exists, _)) => result == Formula::True,
            Some((Quantifier::Forall, _)) => result == Formula::False,
            None => false,
        };
        if want {
            let (q, vars) = blocks[0].clone();
            let (m, eqs) = match q {
                Quantifier::Exists => (matrix.clone(), presolved_eqs.clone()),
                Quantifier::Forall => (nnf(&matrix.clone().not()), Vec::new()),
            };
            match d.point(&vars, super::witness::Block { m: &m, presolved: &presolved, eqs: &eqs, order: &outer_vars }, &point_orders, 0) {
                Ok(Ok(pt)) => point = Some(pt),
                Ok(Err(why)) => d.notes.push(format!("no witness point: {why}")),
                // The result stands; only the point's sub-eliminations hit a limit.
                Err(Error::Unsupported { what, .. }) => d.notes.push(format!("no witness point: {what}")),
                // The result is known; only the search for its point ran out of work.
                Err(Error::Budget(b)) => d.notes.push(format!("no witness point: {b} (a larger budget may find one)")),
                Err(e) => return Err(e),
            }
        }
    }
    let method = d.method(point.is_some());
    let assumptions = normalize_assumptions(&d.assumptions, budget)?;
    // Generic mode: the result only has to hold where the assumptions do, so a branch that
    // contradicts one (`a = 0` under `a <> 0`) goes, and an assumed `a <> 0` is true.
    let (result, answers) = if assumptions.is_empty() {
        (result, answers)
    } else {
        let result = under_assumptions(&result, &assumptions, budget)?;
        let mut kept = Vec::with_capacity(answers.len());
        for a in answers {
            let guard = under_assumptions(&a.guard, &assumptions, budget)?;
            if guard != Formula::False {
                kept.push(Answer { guard, ..a });
            }
        }
        (result, kept)
    };
    Ok(QeOutput { result, answers, assumptions, point, method, decided_by: DecidedBy::Elimination, cad: None, exists_forall: None })
}

/// `f` with every atom decided by the (normalised, `p <> 0`) assumptions replaced by its truth
/// value, simplified. Sound where the assumptions hold, which is all generic QE promises.
fn under_assumptions(f: &Formula, assumptions: &[Formula], budget: &Budget) -> Result<Formula> {
    let assumed: Vec<&MPoly> = assumptions
        .iter()
        .filter_map(|a| match a {
            Formula::Atom(atom) if atom.rel == Rel::Ne => Some(&atom.poly),
            _ => None,
        })
        .collect();
    let mut failed = None;
    let g = f.map_atoms(&mut |atom| {
        let n = match super::atom::normalize_atom(atom, budget) {
            Ok(n) => n,
            Err(e) => {
                failed.get_or_insert(e);
                return Formula::Atom(atom.clone());
            }
        };
        match &n {
            Formula::Atom(na) if assumed.contains(&&na.poly) => match na.rel {
                Rel::Ne => Formula::True,
                Rel::Eq => Formula::False,
                _ => n,
            },
            _ => n,
        }
    });
    if let Some(e) = failed {
        return Err(e);
    }
    simplify(&g, budget)
}

/// The assumptions as normalised atoms (`-1/3*t^3 <> 0` is `t <> 0`), without repeats.
fn normalize_assumptions(raw: &[Formula], budget: &Budget) -> Result<Vec<Formula>> {
    let mut out: Vec<Formula> = Vec::new();
    for a in raw {
        let n = match a {
            Formula::Atom(atom) => super::atom::normalize_atom(atom, budget)?,
            other => other.clone(),
        };
        let parts = match n {
            Formula::And(v) => v,
            Formula::True => Vec::new(),
            other => vec![other],
        };
        for p in parts {
            if !out.contains(&p) {
                out.push(p);
            }
        }
    }
    Ok(out)
}

/// A closed formula in at most one variable: the exact one-variable decision.
fn closed_one_variable(f: &Formula, opts: &QeOptions, budget: &Budget) -> Result<QeOutput> {
    let dec = decide_closed(f, budget)?;
    let mut answers = Vec::new();
    let mut point = None;
    if let Some((v, q, r)) = dec.witness {
        if opts.answers && q == Quantifier::Exists {
            if let Some(t) = real_term(&r, budget)? {
                answers.push(Answer { guard: Formula::True, values: vec![(v, TestValue::Term(t))] });
            }
        }
        point = Some(vec![(v, r)]);
    }
    Ok(QeOutput {
        result: if dec.truth { Formula::True } else { Formula::False },
        answers,
        assumptions: Vec::new(),
        point,
        method: "one-variable decision (exact real root isolation and sign evaluation)".to_string(),
        decided_by: DecidedBy::OneVariableDecision,
        cad: None,
        exists_forall: None,
    })
}

/// A rational, or a quadratic irrational `(-p1 +- sqrt(p1^2 - 4 p2 p0)) / (2 p2)`, as a root
/// term; `None` for algebraic numbers of higher degree.
fn real_term(r: &Real, budget: &Budget) -> Result<Option<RootTerm>> {
    if let Some(q) = r.as_rat() {
        return Ok(Some(rational_term(q)));
    }
    let Some(p) = r.defining_poly() else { return Ok(None) };
    if p.degree() != Some(2) {
        return Ok(None);
    }
    let c: Vec<Rat> = p.coeffs().iter().map(|k| Rat::from_int(k.clone())).collect();
    let (p0, p1, p2) = (&c[0], &c[1], &c[2]);
    let disc = p1 * p1 - Rat::from_i64(4) * p2 * p0;
    // r = m + s*sqrt(disc)/(2 p2) with m = -p1/(2 p2): s = sign(r - m) * sign(p2).
    let two_p2 = Rat::from_i64(2) * p2;
    let m = -(p1.clone()) / two_p2.clone();
    let above = r.cmp_rat_budgeted(&m, budget)? == std::cmp::Ordering::Greater;
    let s = if above == p2.is_positive() { Rat::one() } else { -Rat::one() };
    Ok(Some(RootTerm {
        a: MPoly::constant(-(p1.clone())),
        b: MPoly::constant(s),
        c: MPoly::constant(disc),
        d: MPoly::constant(two_p2),
    }))
}

fn rational_term(q: &Rat) -> RootTerm {
    RootTerm::rational(MPoly::constant(q.clone()), MPoly::one())
}

/// Simplification between steps: constants folded, then the shared simplifier.
pub(super) fn simplify(f: &Formula, budget: &Budget) -> Result<Formula> {
    let folded = f.fold_constants();
    super::simplify::simplify(&folded, budget)
}

/// A disjunct with the variables still to eliminate and the values found so far.
/// The first flag: a square system was split off as degenerate above (solve equation by
/// equation); the second: the formula is a disjunct of one just simplified (simplifying it
/// again on its own would only repeat that work).
type Item = (Formula, Vec<Var>, Vec<(Var, TestValue)>, bool, bool);

/// Values of eliminated variables, in order of elimination.
pub(super) type Values = Vec<(Var, TestValue)>;


pub(super) struct Driver<'a> {
    pub(super) opts: &'a QeOptions,
    /// The free variables of the input (what generic assumptions may mention).
    pub(super) params: Vec<Var>,
    pub(super) assumptions: Vec<Formula>,
    /// Method name -> variables it eliminated.
    pub(super) used: BTreeMap<&'static str, BTreeSet<&'static str>>,
    pub(super) notes: Vec<String>,
    pub(super) budget: &'a Budget,
}

impl Driver<'_> {
    pub(super) fn count(&mut self, method: &'static str, v: Var) {
        self.used.entry(method).or_default().insert(v.name());
    }

    pub(super) fn method(&self, with_point: bool) -> String {
        let order = ["linear equations", "virtual substitution", "one-variable decision", "cylindrical algebraic decomposition"];
        let mut parts: Vec<String> = Vec::new();
        for m in order {
            if let Some(vs) = self.used.get(m) {
                let n = vs.len();
                parts.push(format!("{m} ({n} variable{})", if n == 1 { "" } else { "s" }));
            }
        }
        if parts.is_empty() {
            parts.push("simplification".to_string());
        }
        if with_point {
            parts.push("witness point by the one-variable decision, verified exactly".to_string());
        }
        let mut s = parts.join(", ");
        for n in &self.notes {
            s.push_str("; ");
            s.push_str(n);
        }
        s
    }

    /// `Q vars: phi` as a quantifier-free formula.
    pub(super) fn block(&mut self, q: Quantifier, vars: &[Var], phi: &Formula) -> Result<Formula> {
        match q {
            Quantifier::Exists => {
                let ds = self.exists(vars, phi, false)?;
                simplify(&Formula::or(ds.into_iter().map(|(g, _)| g).collect()), self.budget)
            }
            Quantifier::Forall => {
                let neg = nnf(&phi.clone().not());
                let ds = self.exists(vars, &neg, false)?;
                simplify(&nnf(&Formula::or(ds.into_iter().map(|(g, _)| g).collect()).not()), self.budget)
            }
        }
    }

    /// `ex vars: phi` (quantifier-free `phi`) as disjuncts, each with the values of the
    /// variables in order of elimination (when `track`).
    pub(super) fn exists(&mut self, vars: &[Var], phi: &Formula, track: bool) -> Result<Vec<(Formula, Values)>> {
        let budget = self.budget;
        let mut work: Vec<Item> = vec![(phi.clone(), vars.to_vec(), Vec::new(), false, false)];
        let mut out = Vec::new();
        while let Some((phi, rem, mut vals, no_system, simplified)) = work.pop() {
            budget.spend("quantifier elimination", 1)?;
            let phi = if simplified { phi } else { simplify(&phi, budget)? };
            if phi == Formula::False {
                continue;
            }
            let occurring = phi.all_vars();
            let (present, absent): (Vec<Var>, Vec<Var>) = rem.iter().partition(|v| occurring.contains(v));
            if track {
                // A variable that no longer occurs may take any value.
                vals.extend(absent.into_iter().map(|v| (v, TestValue::Term(rational_term(&Rat::zero())))));
            }
            if present.is_empty() {
                // A true disjunct decides the disjunction: the rest need no work (unless
                // answers are tracked, which list every disjunct).
                if phi == Formula::True && !track {
                    return Ok(vec![(phi, vals)]);
                }
                out.push((phi, vals));
                continue;
            }
            if let Formula::Or(ds) = &phi {
                for d in ds.iter().rev() {
                    work.push((d.clone(), present.clone(), vals.clone(), no_system, true));
                }
                continue;
            }
            // Closed in one remaining variable: decide it exactly.
            if self.opts.method == Method::Auto && present.len() == 1 && occurring == present {
                let x = present[0];
                self.count("one-variable decision", x);
                if let Some(r) = super::witness::pick_cell(x, &phi, budget)? {
                    if track {
                        match real_term(&r, budget)? {
                            Some(t) => vals.push((x, TestValue::Term(t))),
                            None => self.notes.push(format!(
                                "the answer omits `{x}`: its value {} is algebraic of degree above 2",
                                r.to_decimal_budgeted(20, budget)?
                            )),
                        }
                    }
                    if !track {
                        return Ok(vec![(Formula::True, vals)]);
                    }
                    out.push((Formula::True, vals));
                }
                continue;
            }
            // A square parametric linear system (when no equation has a constant pivot):
            // Cramer with Bareiss determinants.
            let constant_pivot = lineq::find_equation(&phi, Search { vars: &present, avoid: &[], parametric: false }).is_some();
            if !no_system && !constant_pivot {
                if let Some(step) = lineq::solve_system(&phi, &present, self.opts.generic, &self.params, budget)? {
                    for (x, _) in &step.values {
                        self.count("linear equations", *x);
                    }
                    if let Some(a) = step.assumption {
                        if !self.assumptions.contains(&a) {
                            self.assumptions.push(a);
                        }
                    }
                    let rest: Vec<Var> = present.iter().copied().filter(|v| step.values.iter().all(|(x, _)| x != v)).collect();
                    let mut solved_vals = vals.clone();
                    if track {
                        solved_vals.extend(step.values.iter().map(|(x, t)| (*x, TestValue::Term(t.clone()))));
                    }
                    if let Some(dg) = step.degenerate {
                        work.push((dg, present.clone(), vals, true, false));
                    }
                    work.push((step.solved, rest, solved_vals, no_system, false));
                    continue;
                }
            }
            // A linear equation.
            let s = Search { vars: &present, avoid: &[], parametric: true };
            if let Some(eq) = lineq::find_equation(&phi, s) {
                let step = lineq::eliminate_by(&phi, &eq, self.opts.generic, &self.params, budget)?;
                self.count("linear equations", eq.var);
                if let Some(a) = step.assumption {
                    if !self.assumptions.contains(&a) {
                        self.assumptions.push(a);
                    }
                }
                let rest: Vec<Var> = present.iter().copied().filter(|&v| v != eq.var).collect();
                let mut solved_vals = vals.clone();
                if track {
                    solved_vals.push((eq.var, TestValue::Term(step.value.clone())));
                }
                if let Some(dg) = step.degenerate {
                    work.push((dg, present.clone(), vals, no_system, false));
                }
                work.push((step.solved, rest, solved_vals, no_system, false));
                continue;
            }
            // Virtual substitution on the variable of least degree (degree reduction may
            // still handle a variable of higher degree: those are tried in turn). Answers need
            // root-term witnesses; without them (or when degree reduction leaves a root of a root
            // term) the reduced elimination is used and the value is left out.
            let mut found = None;
            for x in vs_candidates(&phi, &present) {
                let high = phi.atoms().iter().any(|a| a.poly.degree_in(x) > 2);
                let mut ctx = VsContext { generic: self.opts.generic, params: self.params.clone(), assumptions: Vec::new() };
                if track {
                    match vs::eliminate_exists(x, &phi, &mut ctx, budget) {
                        Ok(cases) => {
                            let cases = cases.into_iter().map(|(f, t)| (f, Some(t))).collect::<Vec<_>>();
                            found = Some((x, cases, ctx.assumptions));
                            break;
                        }
                        Err(Error::Unsupported { .. }) if high => {}
                        Err(e) => return Err(e),
                    }
                }
                match vs::eliminate_exists_reduced(x, &phi, &mut ctx, budget) {
                    Ok(red) => {
                        let mut cases = Vec::with_capacity(red.disjuncts.len());
                        let mut omitted = false;
                        for (f, t) in red.disjuncts {
                            let v = if red.power == 1 {
                                Some(t)
                            } else if track {
                                vs::root_of_value(&t, red.power, budget)?
                            } else {
                                None
                            };
                            omitted |= track && v.is_none();
                            cases.push((f, v));
                        }
                        if omitted {
                            let root = match red.power {
                                2 => "square root".to_string(),
                                3 => "cube root".to_string(),
                                g => format!("{g}-th root"),
                            };
                            self.notes.push(format!("some answers omit `{x}`: after degree reduction its witness is a {root} that is not a root term"));
                        }
                        found = Some((x, cases, ctx.assumptions));
                        break;
                    }
                    Err(Error::Unsupported { .. }) if high => {}
                    Err(e) => return Err(e),
                }
            }
            let Some((x, cases, assumed)) = found else {
                if self.opts.method != Method::Auto {
                    return Err(needs_cad(&phi, &present));
                }
                // CAD finishes this disjunct: `ex present: phi` with everything else free.
                let sub = QeOptions { method: Method::Cad, answers: false, generic: false, order: None };
                let done = super::cad::eliminate(&Formula::exists(present.clone(), phi.clone()), &sub, budget).map_err(|e| match e {
                    Error::Budget(mut b) => {
                        b.reached = Some(match b.reached.take() {
                            Some(r) => format!("{RESIDUAL}: {r}"),
                            None => RESIDUAL.to_string(),
                        });
                        Error::Budget(b)
                    }
                    other => other,
                })?;
                for v in &present {
                    self.count("cylindrical algebraic decomposition", *v);
                }
                if track {
                    let names: Vec<&str> = present.iter().map(|v| v.name()).collect();
                    let note = format!("some answers omit {}: CAD eliminated them (it gives no witness terms)", names.join(", "));
                    if !self.notes.contains(&note) {
                        self.notes.push(note);
                    }
                }
                if done.result == Formula::True && !track {
                    return Ok(vec![(Formula::True, vals)]);
                }
                out.push((done.result, vals));
                continue;
            };
            self.count("virtual substitution", x);
            for a in assumed {
                if !self.assumptions.contains(&a) {
                    self.assumptions.push(a);
                }
            }
            let rest: Vec<Var> = present.iter().copied().filter(|&v| v != x).collect();
            for (psi, tv) in cases.into_iter().rev() {
                let mut v2 = vals.clone();
                if let (true, Some(tv)) = (track, tv) {
                    v2.push((x, tv));
                }
                work.push((psi, rest.clone(), v2, no_system, false));
            }
        }
        Ok(out)
    }
}

/// The variables in the order virtual substitution tries them: least maximal degree, then
/// fewest atoms.
fn vs_candidates(phi: &Formula, present: &[Var]) -> Vec<Var> {
    let atoms = phi.atoms();
    let mut keyed: Vec<((u32, usize), Var)> = present
        .iter()
        .map(|&x| {
            let deg = atoms.iter().map(|a| a.poly.degree_in(x)).max().unwrap_or(0);
            let n = atoms.iter().filter(|a| a.poly.contains_var(x)).count();
            ((deg, n), x)
        })
        .collect();
    keyed.sort_by_key(|&(k, _)| k);
    keyed.into_iter().map(|(_, x)| x).collect()
}

/// The error for a disjunct no method here can finish: the variable of least degree and an atom
/// where that degree occurs.
fn needs_cad(phi: &Formula, present: &[Var]) -> Error {
    let x = vs_candidates(phi, present)[0];
    let atoms = phi.atoms();
    let deg = atoms.iter().map(|a| a.poly.degree_in(x)).max().unwrap_or(0);
    let atom = atoms.iter().find(|a| a.poly.degree_in(x) == deg).map(|a| a.to_string()).unwrap_or_default();
    let names: Vec<&str> = present.iter().map(|v| v.name()).collect();
    Error::unsupported(
        format!(
            "quantifier elimination needs CAD: `{x}` has degree {deg} in `{atom}` (every variable left to eliminate, {}, has degree above 2 even after degree reduction), virtual substitution handles degree at most 2 (methods auto and cad use CAD)",
            names.join(", ")
        ),
        Some(format!("give values to some parameters, or reformulate so that `{x}` occurs with degree at most 2")),
    )
}
