//! Cylindrical algebraic decomposition (issue 11): complete quantifier elimination over the
//! reals.
//!
//! # Phases (one file each, laid out as QEPCAD B does)
//! * [`order`]: the variable order within what the quantifier blocks allow.
//! * [`projection`]: the projection factor set (primitive, square-free, sign-normalised,
//!   gcd-free), McCallum's operator with the equational-constraint reduction.
//! * [`sample`]: exact arithmetic at sample points whose coordinates are real algebraic numbers
//!   (signs by interval evaluation with an exact resultant fallback, roots of a polynomial
//!   specialised at a point).
//! * [`lifting`]: stacks over sample points, partial CAD with truth propagation.
//! * [`solution`]: the quantifier-free answer from the signatures of the free-variable cells.
//! * [`view`]: the decomposition of the plane for the page.
//!
//! # The driver ([`eliminate`])
//! The formula is put in prenex form and its matrix simplified; variables that no longer occur
//! are dropped. Levels: the free variables first, then the quantified ones, outermost block
//! first; within a group the order is free ([`order::choose`]). The top level's equational
//! constraint, if any, reduces the top projection. A sentence is decided at the root cell;
//! with free variables the cells of the free levels are built in full and the solution
//! formula is read off their signatures, with derivatives added to the factor set (Brown's
//! method) when the signatures do not separate true from false cells.

pub mod lifting;
pub mod order;
pub mod projection;
pub mod sample;
pub mod solution;
pub mod view;

pub use view::{view, CadView, ViewCell, ViewColumn, Window};

use crate::algebraic::Real;
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::poly::{MPoly, Var};

use super::normal::prenex;
use super::{DecidedBy, QeOptions, QeOutput, Quantifier};
use lifting::{Cell, Lifter, Matrix};

/// What a CAD run did (reported by `qeplan qe` and the page).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CadStats {
    /// The variable order, lowest level first.
    pub order: Vec<crate::poly::Var>,
    /// Projection factors per level (level 1 first).
    pub factors: Vec<usize>,
    /// Cells built per level (level 1 first).
    pub cells: Vec<u64>,
    /// The projection operator used, in words.
    pub projection: String,
}

thread_local! {
    static PROGRESS: std::cell::RefCell<Option<Box<dyn Fn(u64, usize)>>> = const { std::cell::RefCell::new(None) };
}

/// Install (or remove) a progress hook for CAD runs on this thread: it is called with the
/// cells built so far and the level being lifted, every [`PROGRESS_EVERY`] cells. The wasm
/// shim uses it so the page's worker can post the count while a run is going.
pub fn set_progress(hook: Option<Box<dyn Fn(u64, usize)>>) {
    PROGRESS.with(|p| *p.borrow_mut() = hook);
}

/// How often the progress hook is called, in cells.
pub const PROGRESS_EVERY: u64 = 64;

pub(crate) fn report_progress(before: u64, after: u64, level: usize) {
    if before / PROGRESS_EVERY != after / PROGRESS_EVERY {
        PROGRESS.with(|p| {
            if let Some(h) = p.borrow().as_ref() {
                h(after, level);
            }
        });
    }
}

/// Rounds of Brown's derivative refinement before the solution formula gives up.
const SOLUTION_ROUNDS: usize = 3;

/// A prepared problem: free variables, quantifier blocks over the variables that occur, the
/// simplified quantifier-free matrix.
#[derive(Clone, Debug)]
pub struct Prepared {
    pub free: Vec<Var>,
    pub blocks: Vec<(Quantifier, Vec<Var>)>,
    pub matrix: Formula,
}

/// Prenex form, simplified matrix, unused variables dropped, equal neighbours merged.
pub fn prepare(f: &Formula, budget: &Budget) -> Result<Prepared> {
    let p = prenex(f);
    let matrix = super::simplify::simplify(&p.matrix.fold_constants(), budget)?;
    let used = matrix.all_vars();
    let bound: Vec<Var> = p.blocks.iter().flat_map(|b| b.1.iter().copied()).collect();
    let free: Vec<Var> = used.iter().copied().filter(|v| !bound.contains(v)).collect();
    let mut blocks: Vec<(Quantifier, Vec<Var>)> = Vec::new();
    for (q, vs) in p.blocks {
        let vs: Vec<Var> = vs.into_iter().filter(|v| used.contains(v)).collect();
        if vs.is_empty() {
            continue;
        }
        match blocks.last_mut() {
            Some((lq, lvs)) if *lq == q => lvs.extend(vs),
            _ => blocks.push((q, vs)),
        }
    }
    Ok(Prepared { free, blocks, matrix })
}

/// The polynomials of the matrix's atoms (distinct).
pub(super) fn matrix_polys(m: &Formula) -> Vec<MPoly> {
    let mut out: Vec<MPoly> = Vec::new();
    for a in m.atoms() {
        if !out.contains(&a.poly) {
            out.push(a.poly.clone());
        }
    }
    out
}

/// The first level decided on sectors only ([`lifting::sectors_suffice`]), `n` for none.
fn sectors_from(prep: &Prepared, n: usize) -> usize {
    match prep.blocks.last() {
        Some((q, vs)) if lifting::sectors_suffice(&prep.matrix, *q) => n - vs.len(),
        _ => n,
    }
}

/// A CAD run's result at the root: the formula, the point, the stats.
pub struct Run {
    pub result: Formula,
    pub point: Option<Vec<(Var, Real)>>,
    pub stats: CadStats,
}

/// Run the CAD on a prepared problem with a given order.
pub fn run(prep: &Prepared, order: &[Var], budget: &Budget) -> Result<Run> {
    run_with(prep, order, budget, &projection::Memo::default())
}

/// [`run`], finding the projection's polynomial operations in `memo` when the order choice
/// already did them.
pub fn run_with(prep: &Prepared, order: &[Var], budget: &Budget, memo: &projection::Memo) -> Result<Run> {
    Ok(run_mode(prep, order, budget, memo, false, true)?.expect("invariant: with the fallback every run ends in a result or an error"))
}

/// [`run_with`], starting with Hong's projection if `hong`; when McCallum's set turns out not
/// well-oriented, Hong's projection follows if `fallback`, else `Ok(None)`.
fn run_mode(prep: &Prepared, order: &[Var], budget: &Budget, memo: &projection::Memo, mut hong: bool, fallback: bool) -> Result<Option<Run>> {
    let n = order.len();
    let free = prep.free.len();
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let mut polys = matrix_polys(&prep.matrix);
    let eq = if n > free { order::equational_constraint(&prep.matrix, order[n - 1], quants[quants.len() - 1]) } else { None };
    let mut round = 0;
    loop {
        let proj = if hong { projection::project_hong(&polys, order, budget) } else { projection::project_with(&polys, order, eq.as_ref(), 1, budget, memo) };
        let proj = proj.map_err(|e| reached(e, format!("CAD projection in the order {}", names(order))))?;
        let projection_name = operator_name(&proj);
        let mut atoms = Vec::new();
        let matrix = Matrix::build(&prep.matrix, &proj, &mut atoms, budget)?;
        let mut lifter = Lifter { proj: &proj, free, quants: quants.clone(), matrix, atoms, cells: vec![0; n], budget, not_well_oriented: false, sectors_from: sectors_from(prep, n), want_path: free == 0, support: Default::default() };
        let root = Cell::root();
        let stats = |l: &Lifter<'_>| CadStats {
            order: order.to_vec(),
            factors: proj.counts(),
            cells: l.cells.clone(),
            projection: projection_name.clone(),
        };
        if free == 0 {
            let d = match lifter.decide(&root) {
                Err(_) if lifter.not_well_oriented && !fallback => return Ok(None),
                Err(_) if lifter.not_well_oriented => {
                    hong = true;
                    continue;
                }
                Err(e) => return Err(reached(e, lifter.reached())),
                Ok(d) => d,
            };
            let outer = prep.blocks.first().map(|b| b.0);
            let point = match outer {
                Some(q) if (q == Quantifier::Exists) == d.truth => {
                    let len = prep.blocks[0].1.len();
                    let mut pt = Vec::with_capacity(len);
                    for (i, v) in order.iter().take(len).enumerate() {
                        pt.push((*v, d.path.get(i).cloned().unwrap_or_else(Real::zero)));
                    }
                    Some(pt)
                }
                _ => None,
            };
            return Ok(Some(Run { result: Formula::constant(d.truth), point, stats: stats(&lifter) }));
        }
        let mut cells = Vec::new();
        match lifter.free_cells(&root, &mut cells) {
            Err(_) if lifter.not_well_oriented && !fallback => return Ok(None),
            Err(_) if lifter.not_well_oriented => {
                hong = true;
                continue;
            }
            Err(e) => return Err(reached(e, lifter.reached())),
            Ok(()) => {}
        }
        let built = solution::build(&cells, &proj, free, budget).map_err(|e| reached(e, format!("CAD solution formula from {} cells", cells.len())))?;
        match built {
            solution::Built::Formula(f) => {
                let result = super::simplify::simplify(&f, budget)?;
                return Ok(Some(Run { result, point: None, stats: stats(&lifter) }));
            }
            solution::Built::Conflict { level } => {
                if round == SOLUTION_ROUNDS {
                    break;
                }
                round += 1;
                // Brown's method: the derivatives of the factors up to the conflict's level.
                for l in 0..=level.min(free - 1) {
                    for f in &proj.levels[l] {
                        let d = f.derivative(order[l]);
                        if d.as_constant().is_none() && !polys.contains(&d) {
                            polys.push(d);
                        }
                    }
                }
            }
        }
    }
    Err(Error::unsupported(
        "CAD solution formula: the projection factors and their derivatives do not separate the true cells from the false ones",
        None,
    ))
}

/// The cells of the free levels with their truth values (for the view), the projection and
/// the stats, for a problem with free variables. Derivatives are not added here: the view
/// shows the decomposition as it is.
pub fn run_cells(prep: &Prepared, order: &[Var], budget: &Budget) -> Result<(Vec<(Cell, bool)>, projection::Projection, CadStats)> {
    let n = order.len();
    let free = prep.free.len();
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let polys = matrix_polys(&prep.matrix);
    let eq = if n > free { order::equational_constraint(&prep.matrix, order[n - 1], quants[quants.len() - 1]) } else { None };
    let mut hong = false;
    loop {
        let proj = if hong { projection::project_hong(&polys, order, budget)? } else { projection::project(&polys, order, eq.as_ref(), budget)? };
        let mut atoms = Vec::new();
        let matrix = Matrix::build(&prep.matrix, &proj, &mut atoms, budget)?;
        let mut lifter = Lifter { proj: &proj, free, quants: quants.clone(), matrix, atoms, cells: vec![0; n], budget, not_well_oriented: false, sectors_from: sectors_from(prep, n), want_path: free == 0, support: Default::default() };
        let mut cells = Vec::new();
        match lifter.free_cells(&Cell::root(), &mut cells) {
            Err(_) if lifter.not_well_oriented && !hong => {
                hong = true;
                continue;
            }
            other => other?,
        }
        let stats = CadStats { order: order.to_vec(), factors: proj.counts(), cells: lifter.cells.clone(), projection: operator_name(&proj) };
        drop(lifter);
        return Ok((cells, proj, stats));
    }
}

/// Check a witness (true `ex`) or counterexample (false `all`) for the outermost block
/// independently of the decomposition: a quantifier-free rest is evaluated exactly at the point
/// (signs at algebraic coordinates, [`sample::sign_at`]); a rest with quantifiers is decided
/// again with the point's values substituted (rational points only). `Err(why)` when it cannot
/// be checked; an internal error if the check fails.
fn verify_point(prep: &Prepared, pt: &[(Var, Real)], opts: &QeOptions, budget: &Budget) -> Result<std::result::Result<(), String>> {
    let want = prep.blocks[0].0 == Quantifier::Exists;
    let rest = Prepared { free: Vec::new(), blocks: prep.blocks[1..].to_vec(), matrix: prep.matrix.clone() };
    let got = if rest.blocks.is_empty() {
        let vars: Vec<Var> = pt.iter().map(|(v, _)| *v).collect();
        let coords: Vec<Real> = pt.iter().map(|(_, r)| r.clone()).collect();
        let at = sample::Point::new(&vars, &coords);
        let mut err = None;
        let mut atom = |a: &crate::logic::Atom| -> std::result::Result<bool, ()> {
            match sample::sign_at(&a.poly, at, budget) {
                Ok(s) => Ok(a.rel.holds(s)),
                Err(e) => {
                    err = Some(e);
                    Err(())
                }
            }
        };
        match prep.matrix.eval_with(&mut atom) {
            Ok(t) => t,
            Err(()) => return Err(err.expect("set with the error")),
        }
    } else {
        let mut vals = std::collections::HashMap::new();
        for (v, r) in pt {
            match r.as_rat() {
                Some(q) => {
                    vals.insert(*v, q.clone());
                }
                None => return Ok(Err("the point has an irrational coordinate and inner quantifiers (not re-checked)".to_string())),
            }
        }
        let inner = rest.to_formula().subst_free_budgeted(&vals, budget)?;
        let o = QeOptions { order: None, answers: false, ..opts.clone() };
        eliminate(&inner, &o, budget)?.result == Formula::True
    };
    if got != want {
        return Err(Error::invalid("cad", "internal: the decomposition's witness point failed its exact check"));
    }
    Ok(Ok(()))
}

impl Prepared {
    /// The formula `blocks: matrix`.
    pub fn to_formula(&self) -> Formula {
        super::normal::Prenex { blocks: self.blocks.clone(), matrix: self.matrix.clone() }.to_formula()
    }
}

/// A budget error renamed to CAD's phase (`CAD projection`, `CAD lifting`, `CAD solution
/// formula`), with the operation that ran out and what CAD had reached in `reached`.
fn reached(e: Error, what: String) -> Error {
    match e {
        Error::Budget(b) if b.reached.is_none() && !b.is_size_limit() => {
            let phase = if what.starts_with("CAD projection") {
                "CAD projection"
            } else if what.starts_with("CAD lifting") {
                "CAD lifting"
            } else {
                "CAD solution formula"
            };
            let inner = b.stage;
            Error::Budget(crate::budget::BudgetExceeded { stage: phase, ..b }.with_reached(format!("{what}; it ran out in {inner}")))
        }
        Error::Budget(b) => Error::Budget(b.with_reached(what)),
        other => other,
    }
}

fn names(vs: &[Var]) -> String {
    vs.iter().map(|v| v.name()).collect::<Vec<_>>().join(", ")
}

fn operator_name(p: &projection::Projection) -> String {
    if p.hong {
        "Hong (McCallum's set was not well-oriented)".to_string()
    } else if p.eq.is_some() {
        "McCallum, with the top level's equational constraint (reduced projection)".to_string()
    } else {
        "McCallum".to_string()
    }
}

/// The run in the order CAD chose. If that order's McCallum projection has factors that might
/// be nullified over a cell of positive dimension ([`order::nullification_risks`]; McCallum's
/// set is then likely not well-oriented, and Hong's projection, complete but far larger, would
/// follow), first McCallum's projection in another order whose factors show no such risk
/// ([`order::well_oriented_alternative`]), in half of what is left; then, as for a given
/// order, McCallum's projection in the chosen order with Hong's as its fallback.
fn chosen_run(prep: &Prepared, order: &[Var], budget: &Budget, memo: &projection::Memo) -> Result<Run> {
    let n = order.len();
    let free = prep.free.len();
    let quants: Vec<Quantifier> = prep.blocks.iter().flat_map(|(q, vs)| vs.iter().map(move |_| *q)).collect();
    let eq = if n > free { order::equational_constraint(&prep.matrix, order[n - 1], quants[quants.len() - 1]) } else { None };
    // The chosen order's projection (the run below finds its work in the memo).
    let polys = matrix_polys(&prep.matrix);
    let probe = Budget::new(budget.remaining() / 4);
    let risky = projection::project_with(&polys, order, eq.as_ref(), 1, &probe, memo);
    budget.spend("CAD variable order", probe.spent().max(1))?;
    if let Ok(p) = risky {
        let risks = order::nullification_risks(&p);
        if risks > 0 {
            // What the chosen order's projection costs on its own is what each alternative's
            // may cost: an order whose projection takes more is unlikely to be the better one
            // (in some orders a gcd or resultant swells and the projection explodes).
            let fresh = Budget::new(budget.remaining() / 4);
            let _ = projection::project_with(&polys, order, eq.as_ref(), 1, &fresh, &projection::Memo::default());
            budget.spend("CAD variable order", fresh.spent().max(1))?;
            let half = Budget::new(budget.remaining() / 2);
            let cap = fresh.spent().max(50_000);
            let tried = match order::well_oriented_alternative(prep, order, cap, &half, memo) {
                Ok(Some(alt)) => run_mode(prep, &alt, &half, memo, false, false),
                Ok(None) => Ok(None),
                Err(e) => Err(e),
            };
            budget.spend("CAD variable order", half.spent().max(1))?;
            match tried {
                Ok(Some(run)) => return Ok(run),
                Ok(None) => {}
                // Out of its half (or a case the lifting does not handle in that order): the
                // chosen order gets the rest.
                Err(Error::Budget(b)) if !b.is_size_limit() => {}
                Err(Error::Unsupported { .. }) => {}
                Err(e) => return Err(e),
            }
        }
    }
    run_with(prep, order, budget, memo)
}

/// Eliminate the quantifiers of `f` by CAD.
///
/// # Errors
/// [`Error::Invalid`] for an `order` that is not a permutation of the formula's variables
/// allowed by its quantifier blocks (field `order`); [`Error::Budget`] naming the stage;
/// [`Error::Unsupported`] for the rare cases documented in [`lifting`] and [`sample`].
pub fn eliminate(f: &Formula, opts: &QeOptions, budget: &Budget) -> Result<QeOutput> {
    let prep = prepare(f, budget)?;
    if prep.blocks.is_empty() {
        return Ok(QeOutput {
            result: prep.matrix,
            answers: Vec::new(),
            assumptions: Vec::new(),
            point: None,
            method: "simplification (no quantified variable occurs after simplification)".to_string(),
            decided_by: DecidedBy::Elimination,
            cad: None,
            exists_forall: None,
        });
    }
    let memo = projection::Memo::default();
    let order = match &opts.order {
        Some(o) => order::check(&prep, o)?,
        None => order::choose_with(&prep, budget, &memo)?,
    };
    let mut run = match &opts.order {
        Some(_) => run_with(&prep, &order, budget, &memo)?,
        None => chosen_run(&prep, &order, budget, &memo)?,
    };
    let names: Vec<&str> = run.stats.order.iter().map(|v| v.name()).collect();
    let cells: u64 = run.stats.cells.iter().sum();
    let mut method = format!(
        "cylindrical algebraic decomposition (order {}; projection: {}; {} cells)",
        names.join(", "),
        run.stats.projection,
        cells
    );
    if let Some(pt) = run.point.take() {
        match verify_point(&prep, &pt, opts, budget)? {
            Ok(()) => run.point = Some(pt),
            Err(why) => method.push_str(&format!("; no point: {why}")),
        }
    }
    Ok(QeOutput {
        result: run.result,
        answers: Vec::new(),
        assumptions: Vec::new(),
        point: run.point,
        method,
        decided_by: DecidedBy::Elimination,
        cad: Some(run.stats),
        exists_forall: None,
    })
}
