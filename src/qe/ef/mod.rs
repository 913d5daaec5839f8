//! Exists-forall sentences (issue 12): `ex c1..cn: all t: M(c, t)` with one universal variable,
//! decided by "numerics propose, exact arithmetic decides".
//!
//! # Shape
//! After [`super::normal::prenex`] the sentence must be closed with exactly two blocks, `ex C`
//! then `all t` (one variable). The matrix's top-level conjuncts without `t` form `A(c)`; every
//! conjunct with `t` must be a disjunction containing *guard atoms* `k*t + r(c) rel 0` (`k` a
//! non-zero rational, `rel` an inequality): the negation normal form of `lo(c) <= t <= hi(c)
//! ==> phi(c, t)` is `t < lo or t > hi or phi`. Each such conjunct needs at least one lower and
//! one upper bound. Anything else is not recognised and the caller's dispatch runs unchanged.
//! The recognition only steers the numerics and the choice of instance times: soundness never
//! depends on it (see below).
//!
//! Equations among `A`'s conjuncts are solved, not searched: a set `D` of existential variables
//! (one per equation) in which every equation is affine, with a non-singular coefficient matrix
//! at a generic point, becomes dependent; the other variables `F` are searched, and for every
//! proposal the square linear system gives `D` (in f64 to search, over Q to certify).
//!
//! # Feasible side
//! Nelder–Mead maximises the clearance: the minimum of the margins of `A`'s inequalities and of
//! every timed conjunct's body sampled on its guard range `[max lo, min hi]` (margins are values
//! over gradient lengths, [`super::numeric::FFormula::margin`]). Each optimum is rounded to simple
//! rationals (continued fractions with growing denominator bounds), `D` is solved exactly, and the
//! candidate is certified: the matrix with the rationals substituted is a formula in `t` alone,
//! and `all t: M(c*, t)` is decided exactly by [`super::decide_interval`] over the whole line (the
//! guard is part of the formula). A certified witness is then re-checked independently on the
//! sentence as written (its body with the values substituted, decided by
//! [`super::decide_closed`]) before it is reported. Floats never decide.
//!
//! # Infeasible side
//! Counterexample-guided refinement over a finite set `S` of instances. `all t: M(c, t)` implies
//! `M(c, tau(c))` for *every* term `tau` in the existential variables (universal instantiation),
//! and `all t: (C1 and C2)` is `(all t: C1) and (all t: C2)`, so each timed conjunct `j` may be
//! instantiated with its own terms. We use `tau = lo_j + sigma*(hi_j - lo_j)` for rationals
//! `sigma` in `[0, 1]`: whenever the guard range is non-empty these times lie inside it, so the
//! instances constrain `c` instead of being vacuous (fixed times would fall outside `[0, T]` for a
//! free `T`); but whatever `sigma` is, the relaxation `ex c: A(c) and and_{(j, sigma) in S}
//! C_j(c, tau_j(c))` is implied by the sentence, so when the QE engine ([`super::eliminate`]:
//! linear equations, virtual substitution, CAD) decides it false, the sentence is false and `S`
//! is the certificate. When it is true, its witness point is a candidate: certified as above it
//! ends the search; otherwise its earliest violating time (exact, the first failing cell of the
//! one-variable decision, when rational) gives a new `sigma` per failing conjunct, and the round
//! repeats. No new instance, or [`ROUNDS`] rounds, end the attempt without a verdict: the caller
//! then runs CAD on the whole formula (the complete fallback).
//!
//! Budget stages: "exists-forall search" (the f64 evaluations, charged by their term counts
//! before each), "exists-forall certification" (exact solving and substitution; the one-variable
//! decision charges its own stages), "exists-forall refinement" (the QE calls). A budget error
//! keeps its stage and says in `reached` what the exists-forall decision had reached.

use std::collections::HashMap;

use crate::algebraic::Real;
use crate::arith::{Interval, Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};

mod refine;
mod search;

use super::normal::prenex;
use super::{decide_closed, decide_interval, DecidedBy, QeOutput, Quantifier};

/// Samples of each guard range in the numerical clearance.
const SAMPLES: usize = 32;
/// Nelder–Mead iterations per start.
const ITERS: usize = 250;
/// The clearance's cap (in the variables' units: margins are values over gradient lengths).
const CAP: f64 = 1.0;
/// Rounds of counterexample-guided refinement.
pub const ROUNDS: usize = 12;
/// Denominator bounds tried when rounding an optimum, simplest first.
const DENOMINATORS: [i64; 10] = [1, 2, 3, 4, 8, 16, 64, 256, 1024, 65536];
/// The most existential variables the dependent-variable search tries subsets of.
const MAX_VARS: usize = 16;

/// One instance of the finite time set `S`: timed conjunct `conjunct` at `t = time`, with
/// `time = lo + fraction*(hi - lo)` in the existential variables.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeInstance {
    pub conjunct: usize,
    /// The fraction when rational; for an algebraic fraction a rational inside its isolating
    /// interval (display only: [`TimeInstance::algebraic`] is exact).
    pub fraction: Rat,
    /// An irrational fraction (a tangency at an irrational time): the auxiliary existential
    /// variable `var` of the relaxation standing for it, pinned by `poly(var) = 0` and
    /// `lo < var < hi` (the unique root of `poly` there); `time` then mentions `var`.
    pub algebraic: Option<AlgebraicFraction>,
    pub time: MPoly,
}

/// An algebraic fraction of a guard range: the unique root of `poly` in `(lo, hi)`.
#[derive(Debug, Clone, PartialEq)]
pub struct AlgebraicFraction {
    pub var: Var,
    pub poly: UPoly,
    pub lo: Rat,
    pub hi: Rat,
}

impl TimeInstance {
    /// The exact fraction in words: `1/2`, or `the root of 4*w^3 - ... in (1/2, 3/4)`.
    pub fn fraction_text(&self) -> String {
        match &self.algebraic {
            None => self.fraction.to_string(),
            Some(a) => format!("{} where {} is the root of {} in ({}, {})", self.fraction_display(), a.var, MPoly::from_upoly(&a.poly, a.var), a.lo, a.hi),
        }
    }

    fn fraction_display(&self) -> String {
        match &self.algebraic {
            None => self.fraction.to_string(),
            Some(a) => a.var.to_string(),
        }
    }

    /// The constraints pinning the auxiliary variable (none for a rational fraction).
    fn side(&self) -> Vec<Formula> {
        let Some(a) = &self.algebraic else { return Vec::new() };
        let w = MPoly::var(a.var);
        vec![
            Formula::atom(MPoly::from_upoly(&a.poly, a.var), Rel::Eq),
            Formula::atom(&w - &MPoly::constant(a.lo.clone()), Rel::Gt),
            Formula::atom(&w - &MPoly::constant(a.hi.clone()), Rel::Lt),
        ]
    }

    fn same(&self, o: &TimeInstance) -> bool {
        self.conjunct == o.conjunct
            && match (&self.algebraic, &o.algebraic) {
                (None, None) => self.fraction == o.fraction,
                (Some(a), Some(b)) => a.poly == b.poly && a.lo < b.hi && b.lo < a.hi,
                _ => false,
            }
    }
}

/// What an exists-forall decision found: the certificate either way.
#[derive(Debug, Clone, PartialEq)]
pub struct EfReport {
    /// The universally quantified variable.
    pub var: Var,
    /// True: exact rational values of the existential variables (outermost first), re-checked.
    pub witness: Vec<(Var, Rat)>,
    /// False: the instances of the finite relaxation shown false (empty when true).
    pub times: Vec<TimeInstance>,
    /// False: the relaxation sentence the QE engine decided false, and its method.
    pub relaxation: Option<Formula>,
    pub relaxation_method: Option<String>,
    /// Rounded candidates certified exactly (each a full one-variable decision).
    pub candidates: usize,
    /// Refinement rounds run.
    pub rounds: usize,
}

/// A timed conjunct: the whole disjunction, its body without the guard atoms, its bounds.
#[derive(Debug, Clone)]
struct Timed {
    formula: Formula,
    body: Formula,
    lo: Vec<MPoly>,
    hi: Vec<MPoly>,
}

/// A recognised sentence.
#[derive(Debug, Clone)]
struct Shape {
    /// The existential variables as written (prenex order), and those presolved by equations
    /// with a constant pivot, in order of elimination, with their values.
    written: Vec<Var>,
    presolved: Vec<(Var, MPoly)>,
    /// The existential variables left.
    outer: Vec<Var>,
    t: Var,
    matrix: Formula,
    plain: Vec<Formula>,
    timed: Vec<Timed>,
}

/// The equations solved for dependent variables: `eq_k = sum_j lin[k][j] * outer[dep[j]] + rhs[k]`.
#[derive(Debug, Clone, Default)]
struct Param {
    free: Vec<usize>,
    dep: Vec<usize>,
    lin: Vec<Vec<MPoly>>,
    rhs: Vec<MPoly>,
    /// Indices into `Shape::plain` of the equations solved.
    solved: Vec<usize>,
}

/// Decide `f` if it has the exists-forall shape.
///
/// Returns `Ok(None)` when the shape is not recognised or the attempt ended without a verdict
/// (then `notes` says how far it got); `Ok(Some(out))` with [`DecidedBy::ExistsForall`] and
/// [`QeOutput::exists_forall`] set otherwise.
///
/// # Errors
/// [`Error::Budget`] naming the stage (with what was reached).
pub fn decide(f: &Formula, budget: &Budget, notes: &mut Vec<String>) -> Result<Option<QeOutput>> {
    let Some(shape) = recognise(f, budget)? else { return Ok(None) };
    let param = parametrise(&shape, budget)?;
    let mut report = EfReport { var: shape.t, witness: Vec::new(), times: Vec::new(), relaxation: None, relaxation_method: None, candidates: 0, rounds: 0 };
    let reached = |r: &EfReport, what: &str| format!("exists-forall decision: {what}; {} candidate(s) certified, {} refinement round(s)", r.candidates, r.rounds);
    // Feasible side, in half of the budget: when it runs out the refinement still runs.
    let search_budget = Budget::new(budget.remaining() / 2);
    let found = search::search(&shape, &param, &mut report, &search_budget);
    budget.spend("exists-forall search", search_budget.spent().max(1)).map_err(|b| Error::Budget(b.with_reached(reached(&report, "search"))))?;
    let found = match found {
        Ok(w) => w,
        Err(Error::Budget(_)) => {
            notes.push(format!("exists-forall search ran out of its half of the budget after {} candidate(s)", report.candidates));
            None
        }
        Err(e) => return Err(e),
    };
    let witness = match found {
        Some(w) => Some(w),
        None => match refine::refine(&shape, &param, &mut report, budget) {
            Ok(refine::Refined::False) => return Ok(Some(output(&shape, report, false))),
            Ok(refine::Refined::True(w)) => Some(w),
            Ok(refine::Refined::Undecided(why)) => {
                notes.push(format!("exists-forall decision undecided: {why} ({} candidate(s), {} round(s))", report.candidates, report.rounds));
                None
            }
            Err(Error::Budget(b)) => return Err(Error::Budget(b.with_reached(reached(&report, "refinement")))),
            Err(e) => return Err(e),
        },
    };
    let Some(w) = witness else { return Ok(None) };
    // The witness is re-checked on the sentence as written before it is reported.
    let w = shape.expand(&w);
    if !recheck(f, &shape, &w, budget)? {
        // Never expected (both checks are exact); if it happens, no verdict is claimed.
        notes.push(format!("exists-forall: the certified witness {} failed the independent re-check", fmt_values(&shape.written, &w)));
        return Ok(None);
    }
    report.witness = shape.written.iter().copied().zip(w).collect();
    Ok(Some(output(&shape, report, true)))
}

fn output(shape: &Shape, report: EfReport, truth: bool) -> QeOutput {
    let method = if truth {
        format!(
            "exists-forall: a witness proposed by Nelder-Mead on the clearance (or by the refinement), rounded to rationals and certified by the one-variable decision on all {} ({} candidate(s) certified), re-checked on the sentence",
            shape.t, report.candidates
        )
    } else {
        format!(
            "exists-forall: the finite relaxation over {} instance(s) of {} ({}) is false (decided exactly by {}); {} candidate(s) certified before, {} refinement round(s)",
            report.times.len(),
            shape.t,
            fmt_times(shape.t, &report.times),
            report.relaxation_method.as_deref().unwrap_or("quantifier elimination"),
            report.candidates,
            report.rounds
        )
    };
    let point = truth.then(|| report.witness.iter().map(|(v, r)| (*v, Real::from_rat(r.clone()))).collect());
    QeOutput {
        result: Formula::constant(truth),
        answers: Vec::new(),
        assumptions: Vec::new(),
        point,
        method,
        decided_by: DecidedBy::ExistsForall,
        cad: None,
        exists_forall: Some(report),
    }
}

/// `t = 1/2*T` style list of the instances.
pub fn fmt_times(t: Var, times: &[TimeInstance]) -> String {
    let parts: Vec<String> = times.iter().map(|i| format!("{t} = {} (conjunct {}, fraction {})", i.time, i.conjunct + 1, i.fraction_text())).collect();
    parts.join("; ")
}

fn fmt_values(vars: &[Var], vals: &[Rat]) -> String {
    let parts: Vec<String> = vars.iter().zip(vals).map(|(v, r)| format!("{v} = {r}")).collect();
    parts.join(", ")
}

// ---------------------------------------------------------------------------------------------
// Recognition.

fn recognise(f: &Formula, budget: &Budget) -> Result<Option<Shape>> {
    if !f.is_closed() {
        return Ok(None);
    }
    let p = prenex(f);
    let [(Quantifier::Exists, outer), (Quantifier::Forall, inner)] = p.blocks.as_slice() else { return Ok(None) };
    let [t] = inner.as_slice() else { return Ok(None) };
    let t = *t;
    let mut conjuncts = match &p.matrix {
        Formula::And(cs) => cs.clone(),
        m => vec![m.clone()],
    };
    let written = outer.clone();
    let mut outer = outer.clone();
    let mut presolved = Vec::new();
    // Equations with a constant pivot first: `ex v: all t: (a*v + b = 0 and R)` is
    // `ex: all t: R[v := -b/a]` when `a` is a non-zero constant and the equation has no `t`
    // (it commutes with `all t`); `v` is recovered from the others at the end.
    while let Some((i, v, value)) = conjuncts.iter().enumerate().find_map(|(i, c)| pivot(c, &outer, t).map(|(v, q)| (i, v, q))) {
        conjuncts.remove(i);
        let mut next = Vec::with_capacity(conjuncts.len());
        for c in &conjuncts {
            let mut failed = None;
            let g = c.map_atoms(&mut |a: &Atom| match a.poly.subst_budgeted(v, &value, "exists-forall certification", budget) {
                Ok(q) => Formula::atom(q, a.rel),
                Err(e) => {
                    failed = Some(e);
                    Formula::True
                }
            });
            if let Some(e) = failed {
                return Err(Error::Budget(e));
            }
            match g.fold_constants() {
                Formula::True => {}
                // The matrix is false whatever the values: leave it to the general dispatch.
                Formula::False => return Ok(None),
                g => next.push(g),
            }
        }
        conjuncts = next;
        outer.retain(|w| *w != v);
        presolved.push((v, value));
    }
    if outer.is_empty() || outer.len() > MAX_VARS {
        return Ok(None);
    }
    let mut plain = Vec::new();
    let mut timed = Vec::new();
    for c in &conjuncts {
        if c.all_vars().contains(&t) {
            let Some(tm) = guarded(c, t) else { return Ok(None) };
            timed.push(tm);
        } else {
            plain.push(c.clone());
        }
    }
    if timed.is_empty() {
        return Ok(None);
    }
    Ok(Some(Shape { written, presolved, outer, t, matrix: Formula::And(conjuncts), plain, timed }))
}

/// A conjunct `a*v + b = 0` with `v` existential, `a` a non-zero constant and no `t`: `(v, -b/a)`.
fn pivot(c: &Formula, outer: &[Var], t: Var) -> Option<(Var, MPoly)> {
    let Formula::Atom(a) = c else { return None };
    if a.rel != Rel::Eq || a.poly.contains_var(t) {
        return None;
    }
    outer.iter().find_map(|&v| {
        if a.poly.degree_in(v) != 1 {
            return None;
        }
        let cs = a.poly.coeffs_in(v);
        let k = cs[1].as_constant()?;
        Some((v, cs[0].scale(&(-(k.recip()?)))))
    })
}

impl Shape {
    /// The values of the written existential variables from those of the remaining ones (the
    /// presolved ones recomputed, last eliminated first: each value may mention later ones).
    fn expand(&self, full: &[Rat]) -> Vec<Rat> {
        let mut map: HashMap<Var, Rat> = self.outer.iter().copied().zip(full.iter().cloned()).collect();
        for (v, q) in self.presolved.iter().rev() {
            let val = q.eval(&|w| map.get(&w).cloned()).unwrap_or_else(Rat::zero);
            map.insert(*v, val);
        }
        self.written.iter().map(|v| map.get(v).cloned().unwrap_or_else(Rat::zero)).collect()
    }
}

/// A timed conjunct `t < lo or t > hi or body...` (guard atoms anywhere in the disjunction).
fn guarded(c: &Formula, t: Var) -> Option<Timed> {
    let Formula::Or(ds) = c else { return None };
    let (mut lo, mut hi, mut rest) = (Vec::new(), Vec::new(), Vec::new());
    for d in ds {
        if let Formula::Atom(a) = d {
            match bound(a, t) {
                Some((true, b)) => {
                    lo.push(b);
                    continue;
                }
                Some((false, b)) => {
                    hi.push(b);
                    continue;
                }
                None => {}
            }
        }
        rest.push(d.clone());
    }
    if lo.is_empty() || hi.is_empty() {
        return None;
    }
    Some(Timed { formula: c.clone(), body: Formula::Or(rest), lo, hi })
}

/// For a disjunct `k*t + r rel 0` of a guarded implication: `(true, b)` when it says `t < b`
/// (so the guard's lower bound is `b`), `(false, b)` when it says `t > b` (an upper bound).
fn bound(a: &Atom, t: Var) -> Option<(bool, MPoly)> {
    if a.poly.degree_in(t) != 1 || matches!(a.rel, Rel::Eq | Rel::Ne) {
        return None;
    }
    let cs = a.poly.coeffs_in(t);
    let k = cs.get(1)?.as_constant()?;
    if k.is_zero() {
        return None;
    }
    let b = cs[0].scale(&(-(k.recip()?)));
    let below = matches!(a.rel, Rel::Lt | Rel::Le) == k.is_positive();
    Some((below, b))
}

// ---------------------------------------------------------------------------------------------
// Equations: dependent variables.

fn parametrise(shape: &Shape, budget: &Budget) -> Result<Param> {
    let n = shape.outer.len();
    let eqs: Vec<(usize, MPoly)> = shape
        .plain
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            Formula::Atom(a) if a.rel == Rel::Eq => Some((i, a.poly.clone())),
            _ => None,
        })
        .collect();
    let m = eqs.len();
    let none = Param { free: (0..n).collect(), ..Param::default() };
    if m == 0 || m > n {
        return Ok(none);
    }
    // Subsets of size m in lexicographic order; the first affine, generically non-singular one.
    let mut idx: Vec<usize> = (0..m).collect();
    loop {
        budget.spend("exists-forall certification", 1 + (m * m) as u64)?;
        if let Some(p) = try_dependents(shape, &eqs, &idx, budget)? {
            return Ok(p);
        }
        // Next combination.
        let mut i = m;
        loop {
            if i == 0 {
                return Ok(none);
            }
            i -= 1;
            if idx[i] < n - m + i {
                idx[i] += 1;
                for j in i + 1..m {
                    idx[j] = idx[j - 1] + 1;
                }
                break;
            }
        }
    }
}

fn try_dependents(shape: &Shape, eqs: &[(usize, MPoly)], dep: &[usize], budget: &Budget) -> Result<Option<Param>> {
    let dvars: Vec<Var> = dep.iter().map(|&i| shape.outer[i]).collect();
    let mut lin = Vec::with_capacity(eqs.len());
    let mut rhs = Vec::with_capacity(eqs.len());
    for (_, e) in eqs {
        let mut row = vec![MPoly::zero(); dep.len()];
        let mut r = MPoly::zero();
        for (mono, c) in e.terms() {
            let degs: Vec<u32> = dvars.iter().map(|&v| mono.degree_in(v)).collect();
            let total: u32 = degs.iter().sum();
            let term = MPoly::term(c.clone(), mono.clone());
            match total {
                0 => r = &r + &term,
                1 => {
                    let j = degs.iter().position(|&d| d == 1).unwrap_or(0);
                    row[j] = &row[j] + &MPoly::term(c.clone(), mono.without(dvars[j]));
                }
                _ => return Ok(None),
            }
        }
        lin.push(row);
        rhs.push(r);
    }
    let free: Vec<usize> = (0..shape.outer.len()).filter(|i| !dep.contains(i)).collect();
    let p = Param { free, dep: dep.to_vec(), lin, rhs, solved: eqs.iter().map(|(i, _)| *i).collect() };
    // Generically non-singular: the system solves at one of two fixed points of the free
    // variables (a singular matrix there is either singular everywhere or unlucky).
    for shift in [0i64, 5] {
        let vals: Vec<Rat> = (0..p.free.len()).map(|i| Rat::frac(2 * (i as i64) + 3 + shift, 2 * (i as i64) + 5)).collect();
        if solve_exact(shape, &p, &vals, budget)?.is_some() {
            return Ok(Some(p));
        }
    }
    Ok(None)
}

/// The full point (all existential variables) for exact values of the free ones, `None` when the
/// system is singular there.
fn solve_exact(shape: &Shape, p: &Param, free_vals: &[Rat], budget: &Budget) -> Result<Option<Vec<Rat>>> {
    let n = shape.outer.len();
    let mut full = vec![Rat::zero(); n];
    for (i, v) in p.free.iter().zip(free_vals) {
        full[*i] = v.clone();
    }
    if p.dep.is_empty() {
        return Ok(Some(full));
    }
    let map: HashMap<Var, Rat> = p.free.iter().map(|&i| (shape.outer[i], full[i].clone())).collect();
    let bits: u64 = free_vals.iter().map(|r| r.bit_len() as u64).sum::<u64>() + 64;
    let m = p.dep.len() as u128;
    let terms: u128 = p.lin.iter().flatten().chain(&p.rhs).map(|q| q.len() as u128 * u128::from(q.max_exponent() + 1)).sum();
    budget.charge_words("exists-forall certification", (terms + m * m * m) * crate::budget::cost::mul(bits * 8, bits * 8))?;
    let val = |q: &MPoly| q.eval(&|v| map.get(&v).cloned()).unwrap_or_else(Rat::zero);
    let a: Vec<Vec<Rat>> = p.lin.iter().map(|row| row.iter().map(val).collect()).collect();
    let b: Vec<Rat> = p.rhs.iter().map(|r| -val(r)).collect();
    let Some(x) = solve_rat(a, b) else { return Ok(None) };
    for (j, &i) in p.dep.iter().enumerate() {
        full[i] = x[j].clone();
    }
    Ok(Some(full))
}

/// Gaussian elimination over Q; `None` when singular.
#[allow(clippy::needless_range_loop)] // row operations index two rows of the same matrix
fn solve_rat(mut a: Vec<Vec<Rat>>, mut b: Vec<Rat>) -> Option<Vec<Rat>> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n).find(|&r| !a[r][col].is_zero())?;
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            if a[r][col].is_zero() {
                continue;
            }
            let k = a[r][col].clone() / a[col][col].clone();
            for c in col..n {
                let d = k.clone() * a[col][c].clone();
                a[r][c] = a[r][c].clone() - d;
            }
            let d = k * b[col].clone();
            b[r] = b[r].clone() - d;
        }
    }
    let mut x = vec![Rat::zero(); n];
    for r in (0..n).rev() {
        let mut s = b[r].clone();
        for c in r + 1..n {
            s -= a[r][c].clone() * x[c].clone();
        }
        x[r] = s / a[r][r].clone();
    }
    Some(x)
}

// ---------------------------------------------------------------------------------------------
// Certification.

/// Whether `all t: M(c*, t)` holds, decided exactly.
fn certify(shape: &Shape, full: &[Rat], budget: &Budget) -> Result<bool> {
    let map: HashMap<Var, Rat> = shape.outer.iter().copied().zip(full.iter().cloned()).collect();
    let inst = shape.matrix.subst_free_budgeted(&map, budget)?.fold_constants();
    match inst {
        Formula::True => Ok(true),
        Formula::False => Ok(false),
        g => Ok(decide_interval(Quantifier::Forall, shape.t, &g, &Interval::whole(), budget)?.holds),
    }
}

/// The independent re-check on the sentence as written: peel its leading `ex` blocks down to
/// the existential variables, substitute the witness, decide the closed rest. When the written
/// sentence does not start with exactly those blocks, the prenex matrix is checked again.
fn recheck(f: &Formula, shape: &Shape, written: &[Rat], budget: &Budget) -> Result<bool> {
    let map: HashMap<Var, Rat> = shape.written.iter().copied().zip(written.iter().cloned()).collect();
    let mut g = f;
    let mut seen: Vec<Var> = Vec::new();
    while let Formula::Exists(vs, body) = g {
        seen.extend(vs.iter().copied());
        g = body;
        if seen.len() >= shape.written.len() {
            break;
        }
    }
    let mut a = seen.clone();
    let mut b = shape.written.clone();
    a.sort_by_key(|v| v.name());
    b.sort_by_key(|v| v.name());
    let inst = if a == b { Some(g.subst_free_budgeted(&map, budget)?) } else { None };
    match inst {
        Some(inst) if inst.free_vars().is_empty() && inst.all_vars().len() <= 1 => Ok(decide_closed(&inst, budget)?.truth),
        // Not peelable as written: the prenex matrix with every written value substituted.
        _ => {
            let inst = prenex(f).matrix.subst_free_budgeted(&map, budget)?.fold_constants();
            match inst {
                Formula::True => Ok(true),
                Formula::False => Ok(false),
                g => Ok(decide_interval(Quantifier::Forall, shape.t, &g, &Interval::whole(), budget)?.holds),
            }
        }
    }
}
