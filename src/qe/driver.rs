//! The quantifier-elimination driver: from a formula to an equivalent quantifier-free one, with
//! answers and an exact witness point.
//!
//! # Method
//! 1. A closed formula in at most one variable goes to the exact one-variable decision
//!    ([`super::decide_closed`]) as before (method `auto` only).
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
//! Degree above 2 in every remaining variable of a disjunct needs CAD, which is not in this
//! release; the error names the variable and atom.

use std::collections::{BTreeMap, BTreeSet};

use crate::algebraic::Real;
use crate::arith::{Interval, Rat, Rel, Sign};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};

use super::lineq::{self, Search};
use super::normal::{nnf, prenex};
use super::onevar::{decompose, eval_formula};
use super::vs::{self, VsContext};
use super::{decide_closed, Answer, Method, QeOptions, QeOutput, Quantifier, RootTerm, TestValue};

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
    if f.is_quantifier_free() {
        let result = simplify(f, budget)?;
        return Ok(QeOutput {
            result,
            answers: Vec::new(),
            assumptions: Vec::new(),
            point: None,
            method: "simplification (the formula has no quantifiers)".to_string(),
        });
    }
    if opts.method == Method::Auto && f.is_closed() && f.all_vars().len() <= 1 {
        return closed_one_variable(f, opts, budget);
    }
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
            match d.point(&vars, &m, &presolved, &eqs, &outer_vars, &point_orders, 0) {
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
    Ok(QeOutput { result, answers, assumptions, point, method })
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
        let n = match super::simplify::normalize_atom(atom, budget) {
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
            Formula::Atom(atom) => super::simplify::normalize_atom(atom, budget)?,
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
fn simplify(f: &Formula, budget: &Budget) -> Result<Formula> {
    let folded = fold_constants(f);
    super::simplify::simplify(&folded, budget)
}

/// Constant atoms replaced by their truth; `and` / `or` rebuilt (flattened, units dropped).
fn fold_constants(f: &Formula) -> Formula {
    match f {
        Formula::Atom(a) => match a.poly.as_constant() {
            Some(c) => if a.rel.holds(c.sign()) { Formula::True } else { Formula::False },
            None => f.clone(),
        },
        Formula::And(v) => Formula::and(v.iter().map(fold_constants).collect()),
        Formula::Or(v) => Formula::or(v.iter().map(fold_constants).collect()),
        Formula::Not(a) => fold_constants(a).not(),
        Formula::Exists(vs, b) => Formula::exists(vs.clone(), fold_constants(b)),
        Formula::Forall(vs, b) => Formula::forall(vs.clone(), fold_constants(b)),
        other => other.clone(),
    }
}

/// A disjunct with the variables still to eliminate and the values found so far.
/// The flag: a square system was split off as degenerate above (solve equation by equation).
type Item = (Formula, Vec<Var>, Vec<(Var, TestValue)>, bool);

/// Values of eliminated variables, in order of elimination.
type Values = Vec<(Var, TestValue)>;

/// A witness point, or why none: the variable forced to an irrational value, if that is why.
type PointTry = std::result::Result<Vec<(Var, Real)>, (Option<Var>, String)>;

struct Driver<'a> {
    opts: &'a QeOptions,
    /// The free variables of the input (what generic assumptions may mention).
    params: Vec<Var>,
    assumptions: Vec<Formula>,
    /// Method name -> variables it eliminated.
    used: BTreeMap<&'static str, BTreeSet<&'static str>>,
    notes: Vec<String>,
    budget: &'a Budget,
}

impl Driver<'_> {
    fn count(&mut self, method: &'static str, v: Var) {
        self.used.entry(method).or_default().insert(v.name());
    }

    fn method(&self, with_point: bool) -> String {
        let order = ["linear equations", "virtual substitution", "one-variable decision"];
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
    fn block(&mut self, q: Quantifier, vars: &[Var], phi: &Formula) -> Result<Formula> {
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
    fn exists(&mut self, vars: &[Var], phi: &Formula, track: bool) -> Result<Vec<(Formula, Values)>> {
        let budget = self.budget;
        let mut work: Vec<Item> = vec![(phi.clone(), vars.to_vec(), Vec::new(), false)];
        let mut out = Vec::new();
        while let Some((phi, rem, mut vals, no_system)) = work.pop() {
            budget.spend("quantifier elimination", 1)?;
            let phi = simplify(&phi, budget)?;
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
                out.push((phi, vals));
                continue;
            }
            if let Formula::Or(ds) = &phi {
                for d in ds.iter().rev() {
                    work.push((d.clone(), present.clone(), vals.clone(), no_system));
                }
                continue;
            }
            // Closed in one remaining variable: decide it exactly.
            if self.opts.method == Method::Auto && present.len() == 1 && occurring == present {
                let x = present[0];
                self.count("one-variable decision", x);
                if let Some(r) = pick_cell(x, &phi, budget)? {
                    if track {
                        match real_term(&r, budget)? {
                            Some(t) => vals.push((x, TestValue::Term(t))),
                            None => self.notes.push(format!(
                                "the answer omits `{x}`: its value {} is algebraic of degree above 2",
                                r.to_decimal_budgeted(20, budget)?
                            )),
                        }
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
                        work.push((dg, present.clone(), vals, true));
                    }
                    work.push((step.solved, rest, solved_vals, no_system));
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
                    work.push((dg, present.clone(), vals, no_system));
                }
                work.push((step.solved, rest, solved_vals, no_system));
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
            let Some((x, cases, assumed)) = found else { return Err(needs_cad(&phi, &present)) };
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
                work.push((psi, rest.clone(), v2, no_system));
            }
        }
        Ok(out)
    }

    /// An exact point for `ex vars: m` (closed, true), as described in the module header; the
    /// presolved variables get their values from their equations. `Ok(Err(why))` when no point
    /// can be given.
    ///
    /// Tried in turn: the written order, then the reverse of each true disjunct's elimination
    /// order (`hints`), then the written order reversed, each moving a variable forced to an
    /// irrational value last; a sub-elimination that needs CAD only ends that order. Last, a
    /// search ([`Self::point_search`]): rational sample values for all variables but one, the
    /// last decided by the one-variable decision. Every point is verified exactly.
    fn point(
        &mut self,
        vars: &[Var],
        m: &Formula,
        presolved: &[(Var, RootTerm)],
        eqs: &[Formula],
        order: &[Var],
        hints: &[Vec<Var>],
        depth: u8,
    ) -> Result<std::result::Result<Vec<(Var, Real)>, String>> {
        let mut orders: Vec<Vec<Var>> = vec![vars.to_vec()];
        let reversed: Vec<Var> = vars.iter().rev().copied().collect();
        for h in hints.iter().chain(std::iter::once(&reversed)) {
            // A hint lists the variables it eliminated; the others (absent) go first.
            let mut o: Vec<Var> = vars.iter().copied().filter(|v| !h.contains(v)).collect();
            o.extend(h.iter().copied().filter(|v| vars.contains(v)));
            if !orders.contains(&o) {
                orders.push(o);
            }
        }
        // Why no point: an irrational value that would have to be substituted is the real
        // obstacle, so it is preferred to a sub-elimination that needed CAD.
        let mut why: Option<String> = None;
        let mut why_cad: Option<String> = None;
        for o in &orders {
            match self.point_moving_irrational(o, m, presolved, eqs, order) {
                Ok(Ok(pt)) => return Ok(Ok(pt)),
                Ok(Err(w)) => {
                    why.get_or_insert(w);
                }
                Err(Error::Unsupported { what, .. }) => {
                    why_cad.get_or_insert(what);
                }
                Err(e) => return Err(e),
            }
        }
        let why = why.or(why_cad);
        if let Some(pt) = self.point_search(vars, m, presolved, eqs, order)? {
            return Ok(Ok(pt));
        }
        if depth < 2 && presolved.is_empty() {
            if let Some(pt) = self.point_by_parts(vars, m, order, depth + 1)? {
                return Ok(Ok(pt));
            }
        }
        Ok(Err(why.unwrap_or_else(|| "no value was found".to_string())))
    }

    /// A point from the parts of `m`: a true disjunct on its own, or a conjunction whose atoms
    /// share no variable across groups, one point per group (each group may then have its own
    /// irrational coordinate: `x^2 = 2 and y^2 = 3`). Each part's point is verified exactly, and
    /// the groups' formulas have disjoint variables, so together they verify `m`.
    fn point_by_parts(&mut self, vars: &[Var], m: &Formula, order: &[Var], depth: u8) -> Result<Option<Vec<(Var, Real)>>> {
        if let Formula::Or(ds) = m {
            for d in ds {
                let sub: Vec<Var> = d.all_vars().into_iter().filter(|v| vars.contains(v)).collect();
                if let Ok(pt) = self.point(&sub, d, &[], &[], &sub, &[], depth)? {
                    return Ok(Some(assemble(order, &pt)));
                }
            }
            return Ok(None);
        }
        let parts: Vec<Formula> = match m {
            Formula::And(v) => v.clone(),
            _ => return Ok(None),
        };
        // Group the conjuncts by shared variables.
        let mut groups: Vec<(Vec<Var>, Vec<Formula>)> = Vec::new();
        for p in parts {
            let pv = p.all_vars();
            let (mut joined, rest): (Vec<_>, Vec<_>) = groups.into_iter().partition(|(gv, _)| gv.iter().any(|v| pv.contains(v)));
            groups = rest;
            let mut g = (pv, vec![p]);
            for (gv, gf) in joined.drain(..) {
                g.0.extend(gv);
                g.1.extend(gf);
            }
            g.0.sort_by_key(|v| v.name());
            g.0.dedup();
            groups.push(g);
        }
        if groups.len() < 2 {
            return Ok(None);
        }
        let mut pt: Vec<(Var, Real)> = Vec::new();
        for (gv, gf) in groups {
            let sub: Vec<Var> = gv.into_iter().filter(|v| vars.contains(v)).collect();
            match self.point(&sub, &Formula::and(gf), &[], &[], &sub, &[], depth)? {
                Ok(p) => pt.extend(p),
                Err(_) => return Ok(None),
            }
        }
        Ok(Some(assemble(order, &pt)))
    }

    /// [`Self::point_in_order`] in the order `vars`, moving a variable forced to an irrational
    /// value last and trying again (the last variable may be algebraic): at most one try per
    /// variable.
    fn point_moving_irrational(
        &mut self,
        vars: &[Var],
        m: &Formula,
        presolved: &[(Var, RootTerm)],
        eqs: &[Formula],
        order: &[Var],
    ) -> Result<std::result::Result<Vec<(Var, Real)>, String>> {
        let mut vs = vars.to_vec();
        let mut why = String::new();
        for _ in 0..vars.len().max(1) {
            let tried = match self.point_in_order(&vs, m, presolved, eqs, order) {
                // After a move, a sub-elimination that needs CAD leaves the irrational value as
                // the reason.
                Err(Error::Unsupported { .. }) if !why.is_empty() => return Ok(Err(why)),
                other => other?,
            };
            match tried {
                Ok(pt) => return Ok(Ok(pt)),
                Err((Some(y), w)) if vs.last() != Some(&y) => {
                    vs.retain(|&v| v != y);
                    vs.push(y);
                    why = w;
                }
                Err((_, w)) => return Ok(Err(w)),
            }
        }
        Ok(Err(why))
    }

    /// The fallback search: for each variable `y` as the last, the others take rational values
    /// from [`SEARCH_VALUES`] (at most [`SEARCH_TRIES`] combinations in all), and the
    /// one-variable decision picks `y` in what is left. `None` when no combination works: a
    /// witness then needs two irrational coordinates at once, or values outside the samples.
    fn point_search(
        &mut self,
        vars: &[Var],
        m: &Formula,
        presolved: &[(Var, RootTerm)],
        eqs: &[Formula],
        order: &[Var],
    ) -> Result<Option<Vec<(Var, Real)>>> {
        let budget = self.budget;
        let values: Vec<Rat> = SEARCH_VALUES.iter().map(|&(n, d)| Rat::frac(n, d)).collect();
        // Split the tries over the choices of the last variable, so many variables cost no more.
        let per_last = (SEARCH_TRIES / vars.len().max(1)).max(values.len());
        for &y in vars.iter().rev() {
            let others: Vec<Var> = vars.iter().copied().filter(|&v| v != y).collect();
            // Combination c gives the j-th other variable the j-th digit of c in base |values|.
            let total = values.len().checked_pow(others.len() as u32).unwrap_or(usize::MAX).min(per_last);
            for c in 0..total {
                budget.spend("witness search", 1 + others.len() as u64)?;
                let mut rest = c;
                let mut rats: BTreeMap<Var, Rat> = BTreeMap::new();
                for &v in &others {
                    rats.insert(v, values[rest % values.len()].clone());
                    rest /= values.len();
                }
                let phi = subst_rats(m, &rats, budget)?;
                if !phi.all_vars().iter().all(|&v| v == y) {
                    continue;
                }
                let Some(r) = pick_cell(y, &phi, budget)? else { continue };
                let last = match r.as_rat() {
                    Some(q) => {
                        rats.insert(y, q.clone());
                        None
                    }
                    None => Some((y, r)),
                };
                if let Ok(pt) = self.finish_point(rats, last, m, presolved, eqs, order)? {
                    return Ok(Some(pt));
                }
            }
        }
        Ok(None)
    }

    /// [`Self::point`] with the variables chosen in the order `vars`; a failure names the
    /// variable forced to an irrational value, if that was the reason.
    fn point_in_order(
        &mut self,
        vars: &[Var],
        m: &Formula,
        presolved: &[(Var, RootTerm)],
        eqs: &[Formula],
        order: &[Var],
    ) -> Result<PointTry> {
        let budget = self.budget;
        let mut rats: BTreeMap<Var, Rat> = BTreeMap::new();
        let mut last: Option<(Var, Real)> = None;
        // The sub-eliminations are not part of the reported method.
        let mut sub = Driver { opts: self.opts, params: Vec::new(), assumptions: Vec::new(), used: BTreeMap::new(), notes: Vec::new(), budget };
        for (i, &y) in vars.iter().enumerate() {
            let phi = subst_rats(m, &rats, budget)?;
            let inner = &vars[i + 1..];
            let psi = if inner.is_empty() {
                phi
            } else {
                let ds = sub.exists(inner, &phi, false)?;
                simplify(&Formula::or(ds.into_iter().map(|(g, _)| g).collect()), budget)?
            };
            let Some(r) = pick_cell(y, &psi, budget)? else {
                return Ok(Err((None, format!("no value of `{y}` was found (internal inconsistency)"))));
            };
            match r.as_rat() {
                Some(q) => {
                    rats.insert(y, q.clone());
                }
                None if inner.is_empty() => last = Some((y, r)),
                None => {
                    return Ok(Err((
                        Some(y),
                        format!(
                            "`{y}` must take an irrational algebraic value ({}) and substituting algebraic values into the remaining variables is not implemented",
                            r.to_decimal(20)
                        ),
                    )))
                }
            }
        }
        self.finish_point(rats, last, m, presolved, eqs, order)
    }

    /// The presolved variables from their equations, exact verification of the equations and
    /// the matrix, and the point in the block's written order.
    fn finish_point(
        &mut self,
        mut rats: BTreeMap<Var, Rat>,
        last: Option<(Var, Real)>,
        m: &Formula,
        presolved: &[(Var, RootTerm)],
        eqs: &[Formula],
        order: &[Var],
    ) -> Result<PointTry> {
        let budget = self.budget;
        // Presolved variables whose value depends on the irrational last coordinate `y`: their
        // value as a polynomial in `y` (constant pivots give rational-coefficient polynomials).
        let mut exprs: Vec<(Var, UPoly)> = Vec::new();
        for (x, t) in presolved.iter().rev() {
            let lookup = |v: Var| rats.get(&v).cloned();
            match (t.a.eval(&lookup), t.d.eval(&lookup)) {
                (Some(n), Some(dn)) if !dn.is_zero() && t.b.is_zero() => {
                    rats.insert(*x, n / dn);
                    continue;
                }
                _ => {}
            }
            let in_last = (|| -> Result<Option<UPoly>> {
                let Some((y, _)) = last.as_ref() else { return Ok(None) };
                if !t.b.is_zero() {
                    return Ok(None);
                }
                let Some(d) = subst_rats_poly(&t.d, &rats, budget)?.as_constant().filter(|d| !d.is_zero()) else { return Ok(None) };
                let mut a = subst_rats_poly(&t.a, &rats, budget)?;
                for (v, e) in &exprs {
                    if a.contains_var(*v) {
                        a = a.subst_budgeted(*v, &MPoly::from_upoly(e, *y), "witness search", budget)?;
                    }
                }
                if !a.vars().iter().all(|v| v == y) {
                    return Ok(None);
                }
                let Some(u) = a.to_upoly_budgeted(*y, "witness search", budget)? else { return Ok(None) };
                Ok(Some(u.mul_budgeted(&UPoly::constant(Rat::one() / d), "witness search", budget)?))
            })()?;
            match in_last {
                Some(u) => exprs.push((*x, u)),
                None => {
                    return Ok(Err((
                        None,
                        format!(
                            "`{x}` is given by an equation in the irrational value of `{}`, and rational-function values at algebraic numbers are not implemented",
                            last.as_ref().map_or("?", |(v, _)| v.name())
                        ),
                    )))
                }
            }
        }
        // Verify exactly: the solved equations and the matrix (the presolved variables that
        // depend on `y` replaced by their polynomials in `y`).
        let mut check = eqs.to_vec();
        check.push(m.clone());
        let mut full = subst_rats(&Formula::and(check), &rats, budget)?;
        if let Some((y, _)) = &last {
            let subs: Vec<(Var, MPoly)> = exprs.iter().map(|(v, e)| (*v, MPoly::from_upoly(e, *y))).collect();
            let mut failed = None;
            full = fold_constants(&full.map_atoms(&mut |a: &Atom| {
                if failed.is_some() {
                    return Formula::Atom(a.clone());
                }
                match a.poly.subst_all_budgeted(subs.iter().map(|(v, q)| (*v, q)), "witness search", budget) {
                    Ok(p) => Formula::atom(p, a.rel),
                    Err(e) => {
                        failed = Some(e);
                        Formula::Atom(a.clone())
                    }
                }
            }));
            if let Some(e) = failed {
                return Err(e.into());
            }
        }
        let ok = match &last {
            None => full.eval(&|v| rats.get(&v).cloned()) == Some(true),
            Some((y, r)) => holds_at(&full, *y, r, budget)?,
        };
        if !ok {
            return Ok(Err((None, "the computed point failed exact verification (a bug; please report it)".to_string())));
        }
        let mut pt = Vec::with_capacity(order.len());
        for &v in order {
            match (&last, rats.get(&v), exprs.iter().find(|(w, _)| *w == v)) {
                (Some((y, r)), _, _) if *y == v => pt.push((v, r.clone())),
                (_, Some(q), _) => pt.push((v, Real::from_rat(q.clone()))),
                (Some((_, r)), None, Some((_, e))) => pt.push((v, value_at(e, r, budget)?)),
                // Does not occur: any value.
                _ => pt.push((v, Real::zero())),
            }
        }
        Ok(Ok(pt))
    }
}

/// The point in the variable order `order`, from values by variable (a variable without one
/// does not occur: any value, 0).
fn assemble(order: &[Var], pt: &[(Var, Real)]) -> Vec<(Var, Real)> {
    order.iter().map(|&v| (v, pt.iter().find(|(w, _)| *w == v).map_or_else(Real::zero, |(_, r)| r.clone()))).collect()
}

/// The rational values the fallback witness search tries, simplest first.
const SEARCH_VALUES: [(i64, i64); 13] = [(0, 1), (1, 1), (-1, 1), (2, 1), (-2, 1), (1, 2), (-1, 2), (3, 1), (-3, 1), (1, 3), (-1, 3), (10, 1), (-10, 1)];

/// Combinations of [`SEARCH_VALUES`] the witness search tries in all (split over the choices
/// of the last variable, at least one pass over the values each).
const SEARCH_TRIES: usize = 600;

/// An enclosure `[a, b]` of `p` over `[lo, hi]`: the Taylor expansion at the midpoint `m` with
/// radius `r`, `|p(m + s) - p(m)| <= sum_{k >= 1} |p_k| r^k`.
pub fn enclose(p: &UPoly, lo: &Rat, hi: &Rat) -> (Rat, Rat) {
    let two = Rat::from_i64(2);
    let m = (lo + hi) / two.clone();
    let r = (hi - lo) / two;
    let taylor = p.shift(&m);
    let c = taylor.coeffs();
    let Some(c0) = c.first().cloned() else { return (Rat::zero(), Rat::zero()) };
    let mut e = Rat::zero();
    let mut rk = Rat::one();
    for ck in &c[1..] {
        rk = &rk * &r;
        e += &ck.abs() * &rk;
    }
    (&c0 - &e, &c0 + &e)
}

/// `p(c)` as an exact real: a root of `Res_t(q(t), y - p(t))` for the defining polynomial `q`
/// of `c`, picked by refining `c` until the enclosure of `p` over its interval meets one root.
///
/// # Errors
/// [`Error::Budget`] from the resultant, root isolation or refinement.
///
/// # Complexity
/// One resultant of degree `deg q` in `y`, its root isolation, and refinement of `c` until the
/// roots of the resultant near `p(c)` are told apart.
pub fn value_at(p: &UPoly, c: &Real, budget: &Budget) -> Result<Real> {
    if let Some(q) = c.as_rat() {
        // Horner at a rational: n products on values growing to bits(p) + n bits(q).
        let (n, b) = (p.coeffs().len() as u64, q.bit_len() as u64 + 1);
        let grown = p.max_bits().saturating_add(n.saturating_mul(b));
        budget.charge_words("verification", 4 * u128::from(n) * (crate::budget::cost::mul(grown, b) + crate::budget::cost::mul(grown, grown)))?;
        return Ok(Real::from_rat(p.eval(q)));
    }
    let q = UPoly::from(c.defining_poly().expect("invariant: irrational reals have a defining polynomial"));
    let (t, y) = (Var::new("t_of_value"), Var::new("value_of_p"));
    let diff = &MPoly::var(y) - &MPoly::from_upoly(p, t);
    let res = MPoly::from_upoly(&q, t).resultant_budgeted(&diff, t, budget)?;
    let ru = res.to_upoly_budgeted(y, "verification", budget)?.expect("invariant: the resultant is a polynomial in y alone");
    let roots: Vec<Real> = Real::roots_of(&ru, budget)?.into_iter().map(|(r, _)| r).collect();
    if roots.len() == 1 {
        return Ok(roots[0].clone());
    }
    let mut width = c.width();
    loop {
        budget.spend("verification", 1)?;
        let (lo, hi) = c.enclosure();
        // The interval Taylor shift in `enclose`, charged by bits (its centre has the ends' size).
        budget.charge_words("verification", 2 * p.shift_words(if lo.bit_len() > hi.bit_len() { &lo } else { &hi }))?;
        let (a, b) = enclose(p, &lo, &hi);
        let mut hits: Vec<&Real> = Vec::new();
        for r in &roots {
            if r.cmp_rat_budgeted(&a, budget)? != std::cmp::Ordering::Less && r.cmp_rat_budgeted(&b, budget)? != std::cmp::Ordering::Greater {
                hits.push(r);
            }
        }
        if let [one] = hits.as_slice() {
            return Ok((*one).clone());
        }
        width = width / Rat::from_i64(16);
        c.refine_budgeted(&width, budget)?;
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
            "quantifier elimination needs CAD: `{x}` has degree {deg} in `{atom}` (every variable left to eliminate, {}, has degree above 2 even after degree reduction), virtual substitution handles degree at most 2, and CAD is not in this release (method auto will hand such formulas to CAD once it lands)",
            names.join(", ")
        ),
        Some(format!("give values to some parameters, or reformulate so that `{x}` occurs with degree at most 2")),
    )
}

/// `m` with the given rational values substituted (constant atoms folded).
fn subst_rats(m: &Formula, rats: &BTreeMap<Var, Rat>, budget: &Budget) -> Result<Formula> {
    let mut failed = None;
    let f = fold_constants(&m.map_atoms(&mut |a: &Atom| {
        if failed.is_some() {
            return Formula::Atom(a.clone());
        }
        match subst_rats_poly(&a.poly, rats, budget) {
            Ok(p) => Formula::atom(p, a.rel),
            Err(e) => {
                failed = Some(e);
                Formula::Atom(a.clone())
            }
        }
    }));
    match failed {
        Some(e) => Err(e),
        None => Ok(f),
    }
}

/// `p` with the given rational values substituted (charged by bits first).
fn subst_rats_poly(p: &MPoly, rats: &BTreeMap<Var, Rat>, budget: &Budget) -> Result<MPoly> {
    let mut p = p.clone();
    for (v, q) in rats {
        if p.contains_var(*v) {
            p = p.subst_rat_budgeted(*v, q, "witness search", budget)?;
        }
    }
    Ok(p)
}

/// Whether the quantifier-free `phi` (no variable but `y`) holds at `y = r`, exactly.
fn holds_at(phi: &Formula, y: Var, r: &Real, budget: &Budget) -> Result<bool> {
    let mut err = None;
    let t = eval_formula(phi, &mut |a: &Atom| {
        if err.is_some() {
            return false;
        }
        let s = match a.poly.to_upoly_budgeted(y, "one-variable decision", budget) {
            Err(e) => {
                err = Some(Error::from(e));
                Sign::Zero
            }
            Ok(Some(u)) => match r.sign_of_budgeted(&u, budget) {
                Ok(s) => s,
                Err(e) => {
                    err = Some(Error::from(e));
                    Sign::Zero
                }
            },
            Ok(None) => {
                err = Some(Error::unsupported(format!("atom `{a}` has variables other than `{y}`"), None));
                Sign::Zero
            }
        };
        a.rel.holds(s)
    });
    match err {
        Some(e) => Err(e),
        None => Ok(t),
    }
}

/// A point where the quantifier-free `phi` (no variable but `y`) holds, preferring a rational
/// one (an open cell's sample or a rational root) over an irrational root; `None` if `phi` holds
/// nowhere.
fn pick_cell(y: Var, phi: &Formula, budget: &Budget) -> Result<Option<Real>> {
    let mut polys: Vec<UPoly> = Vec::new();
    for a in phi.atoms() {
        let u = a.poly.to_upoly_budgeted(y, "one-variable decision", budget)?.ok_or_else(|| {
            Error::unsupported(format!("atom `{a}` has variables other than `{y}`"), None)
        })?;
        if u.degree().unwrap_or(0) > 0 && !polys.contains(&u) {
            polys.push(u);
        }
    }
    let cells = decompose(&polys, &Interval::whole(), budget)?;
    let mut irrational = None;
    for c in cells {
        budget.spend("sign evaluation", 1)?;
        let s = c.sample();
        if (s.is_rational() || irrational.is_none()) && holds_at(phi, y, &s, budget)? {
            if s.is_rational() {
                return Ok(Some(s));
            }
            irrational = Some(s);
        }
    }
    Ok(irrational)
}
