//! Curved segments (issue 12, paper formula (10)): segment families that keep free input
//! coefficients after the boundary equations, decided by "numerics propose, exact arithmetic
//! decides".
//!
//! **The family.** Per axis the boundary equations are linear in the input coefficients
//! (see [`super::segment::solve_axis`]); their exact solution over Q is a particular solution
//! plus a null-space basis, so the positions are affine in the parameters `z` (one per null-space
//! direction, axes concatenated): `x(z, t) = x_p(t) + sum_i z_i q_i(t)`.
//!
//! Two modes, matching the planner's two branches:
//! - [`Mode::Scaled`]: a scalable segment (both ends at rest) with a free duration. The family is
//!   taken at `T = 1`; every duration's family is its time change (`x0 + P(t/T)`), so the path and
//!   the obstacle decision do not depend on `T`, and the minimal duration follows exactly from the
//!   bounds ([`super::segment::min_duration`]). Times are fractions `s = t/T` of the segment.
//! - [`Mode::Fixed`]: a fixed duration (given, or one candidate of a duration search). Times are
//!   the segment's local time `t in [0, T]`; the bounds are part of the constraints.
//!
//! **Feasible side.** Nelder–Mead in f64 maximises the clearance: the minimum over sampled times
//! of the obstacle and workspace margins (each atom's value over its gradient's length, an
//! approximate signed distance, normalised by the scene's size) and of the bound margins
//! (normalised by the bound), multi-started from the straight line pushed sideways both ways.
//! Each optimum is rounded to simple rationals (continued fractions with increasing denominator
//! bounds), and each rounded candidate is certified by the planner's exact one-variable decision
//! ([`super::plan::path_failure`], [`super::plan::bounds_hold_t`]). Only a certified witness
//! answers feasible; floats never decide.
//!
//! **Infeasible side.** Counterexample-guided refinement over a finite set of times `S`: for
//! fixed times the constraints are polynomial in `z` (quadratic for a disk), so
//! `ex z: and_{s in S} (outside every obstacle and inside the workspace at x(z, s))` is a
//! sentence for the exact QE engine ([`crate::qe::eliminate`]). If it is false no path of the
//! family avoids the obstacles (the bounds are dropped: a relaxation, so false is still a proof),
//! and `S` is the certificate. If it is true, the engine's witness is checked exactly along the
//! whole segment, and a rational time inside its first violating cell joins `S`.
//!
//! Budget stages: "curved search" (one step per sampled time of the numerical search),
//! "curved certification" (per exact certification), "curved refinement" (the QE calls).

use super::linear::Affine;
use super::numeric::{deriv_f, eval_f, nelder_mead, to_f64s, FFormula};
pub use crate::qe::numeric::round_rational;
use super::model::{Problem, State};
use super::plan::{bounds_hold_t, path_failure, Failure, SegmentPlan, Verdict};
use super::segment::{self as sg, MinDuration};
use super::trajectory::Segment;
use crate::algebraic::Real;
use crate::arith::{Interval, Rat};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};
use crate::qe::{decide_interval, eliminate, QeOptions, Quantifier};

/// Samples per segment in the numerical clearance.
const SAMPLES: usize = 48;
/// Rounds of counterexample-guided refinement.
const ROUNDS: usize = 8;
/// Steps one QE call of the refinement may use (it is charged to the plan's budget afterwards).
const QE_STEPS: u64 = 1_000_000;
/// Denominator bounds tried when rounding an optimum, simplest first.
const DENOMINATORS: [i64; 12] = [1, 2, 4, 8, 16, 32, 64, 128, 256, 1024, 4096, 65536];
/// Durations tried when the family depends on the duration and none is fixed.
const DURATIONS: [(i64, i64); 10] = [(1, 1), (2, 1), (4, 1), (1, 2), (3, 1), (8, 1), (3, 2), (16, 1), (1, 4), (32, 1)];

/// How the family's duration is handled (see the module header).
#[derive(Debug, Clone, PartialEq)]
pub enum Mode {
    /// Scalable segment, free duration: the family at `T = 1`, the duration chosen afterwards.
    Scaled,
    /// The duration is this number.
    Fixed(Rat),
    /// The family depends on the duration and none is fixed: search over candidate durations.
    DurationSearch,
}

/// What the curved decision reached, for the plan's report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CurvedReport {
    /// Rounded candidates certified exactly (each a full one-variable decision).
    pub candidates: usize,
    /// The certified witness: input coefficients per axis, lowest degree first.
    pub witness: Option<Vec<Vec<Rat>>>,
    /// The time set `S` of the refinement (fractions `s = t/T` in scaled mode, else local time).
    pub times: Vec<Rat>,
    /// Whether `times` are fractions of the segment (`s = t/T`) or local times.
    pub times_are_fractions: bool,
    /// Refinement rounds run.
    pub rounds: usize,
    /// The QE engine's method on the last refinement sentence.
    pub refinement_method: Option<String>,
    /// When the whole-segment sentence (every time, no finite set) decided the family
    /// infeasible: that certificate ([`super::wholesegment`]).
    pub whole_segment: Option<WholeSegmentReport>,
}

/// The whole-segment certificate: the sentence decided false, and the method that decided it.
#[derive(Debug, Clone, PartialEq)]
pub struct WholeSegmentReport {
    /// The sentence in qeplan syntax, as [`super::wholesegment::build`] makes it from the problem.
    pub sentence: String,
    pub method: String,
}

/// The outcome of [`decide`].
#[derive(Debug, Clone)]
pub enum Outcome {
    Feasible {
        duration: Rat,
        duration_choice: String,
        min_duration: Option<MinDuration>,
        position: Vec<UPoly>,
        report: CurvedReport,
    },
    Infeasible {
        reason: String,
        report: CurvedReport,
    },
    Unknown {
        reason: String,
        report: CurvedReport,
    },
}

/// The affine family of one segment for one duration.
pub(crate) struct Family {
    /// Per axis: the exact solution set of the boundary equations.
    pub(crate) sets: Vec<Affine>,
    /// Per axis: the initial state (derivatives 0..k-1).
    pub(crate) init: Vec<Vec<Rat>>,
    /// The duration the family was solved for (1 in scaled mode).
    pub(crate) t_end: Rat,
    /// Axis of each parameter.
    pub(crate) owner: Vec<usize>,
    /// f64 copies: per axis the particular position's coefficients, per parameter its
    /// direction's position coefficients (zero initial state).
    base_f: Vec<Vec<f64>>,
    dir_f: Vec<Vec<f64>>,
}

impl Family {
    pub(crate) fn new(p: &Problem, from: &State, to: &State, t_end: &Rat, budget: &Budget) -> Result<Option<Family>> {
        // The boundary system per axis: about n^3 products of numbers of up to n bits(T) bits
        // (powers of T up to n), charged before it is solved.
        let n = (p.input_degree + 1 + p.integrators) as u64;
        let b = n.saturating_mul(t_end.bit_len() as u64 + 1).saturating_add(64);
        budget.charge_words("curved search", u128::from(p.dimension as u64) * u128::from(n.pow(3)) * crate::budget::cost::mul(b, b))?;
        Ok(Self::solve(p, from, to, t_end))
    }

    fn solve(p: &Problem, from: &State, to: &State, t_end: &Rat) -> Option<Family> {
        let mut sets = Vec::with_capacity(p.dimension);
        let mut init = Vec::with_capacity(p.dimension);
        for axis in 0..p.dimension {
            let f: Vec<Rat> = from.derivs.iter().map(|d| d[axis].clone()).collect();
            let g: Vec<Rat> = to.derivs.iter().map(|d| d[axis].clone()).collect();
            sets.push(sg::solve_axis(p, &f, &g, t_end)?);
            init.push(f);
        }
        let k = p.integrators;
        let mut owner = Vec::new();
        let mut dir_f = Vec::new();
        let zero = vec![Rat::zero(); k];
        for (axis, s) in sets.iter().enumerate() {
            for d in &s.directions {
                owner.push(axis);
                dir_f.push(to_f64s(&sg::position_from_input(k, d, &zero)));
            }
        }
        let base_f = (0..p.dimension).map(|a| to_f64s(&sg::position_from_input(k, &sets[a].particular, &init[a]))).collect();
        Some(Family { sets, init, t_end: t_end.clone(), owner, base_f, dir_f })
    }

    pub(crate) fn params(&self) -> usize {
        self.owner.len()
    }

    /// The input coefficients per axis for parameters `z`.
    pub(crate) fn inputs(&self, z: &[Rat]) -> Vec<Vec<Rat>> {
        let mut at = 0;
        self.sets
            .iter()
            .map(|s| {
                let n = s.directions.len();
                let c = sg::affine_point(s, &z[at..at + n]);
                at += n;
                c
            })
            .collect()
    }

    pub(crate) fn positions(&self, k: usize, z: &[Rat]) -> Vec<UPoly> {
        self.inputs(z).iter().zip(&self.init).map(|(c, i)| sg::position_from_input(k, c, i)).collect()
    }

    /// f64 position coefficients per axis for parameters `z`.
    fn positions_f(&self, z: &[f64]) -> Vec<Vec<f64>> {
        let mut out = self.base_f.clone();
        for (i, zi) in z.iter().enumerate() {
            let row = &mut out[self.owner[i]];
            let d = &self.dir_f[i];
            if row.len() < d.len() {
                row.resize(d.len(), 0.0);
            }
            for (r, di) in row.iter_mut().zip(d) {
                *r += zi * di;
            }
        }
        out
    }

    /// Positions at time `s` as polynomials in the parameter variables `zs` (exact).
    fn positions_at(&self, k: usize, s: &Rat, zs: &[Var]) -> Vec<MPoly> {
        let zero = vec![Rat::zero(); k];
        let mut out: Vec<MPoly> = (0..self.sets.len())
            .map(|a| MPoly::constant(sg::position_from_input(k, &self.sets[a].particular, &self.init[a]).eval(s)))
            .collect();
        let mut i = 0;
        for (axis, set) in self.sets.iter().enumerate() {
            for d in &set.directions {
                let c = sg::position_from_input(k, d, &zero).eval(s);
                if !c.is_zero() {
                    out[axis] = &out[axis] + &MPoly::var(zs[i]).scale(&c);
                }
                i += 1;
            }
        }
        out
    }
}

/// The numerical clearance of a family.
pub(crate) struct Clearance<'a> {
    p: &'a Problem,
    /// Positive where free: `not obstacle` for each obstacle, and the workspace.
    free: Vec<FFormula>,
    /// The scene's size (for normalising position margins).
    scale: f64,
    /// Whether the bounds count (not in scaled mode, where the duration takes care of them).
    with_bounds: bool,
}

impl<'a> Clearance<'a> {
    pub(crate) fn new(p: &'a Problem, from: &State, to: &State, with_bounds: bool) -> Option<Clearance<'a>> {
        let mut free = Vec::new();
        for ob in &p.obstacles {
            free.push(FFormula::Not(Box::new(FFormula::of(&ob.formula, &p.variables)?)));
        }
        if let Some(w) = &p.workspace {
            free.push(FFormula::of(&w.formula, &p.variables)?);
        }
        let d: f64 = from.position().iter().zip(to.position()).map(|(a, b)| (b.to_f64_approx() - a.to_f64_approx()).powi(2)).sum::<f64>().sqrt();
        Some(Clearance { p, free, scale: d.max(1.0), with_bounds })
    }

    /// Steps one [`Self::value`] costs: every sample evaluates every region's terms and the
    /// path's coordinates (charged before each evaluation).
    fn cost(&self, fam: &Family) -> u64 {
        let terms: u64 = self.free.iter().map(FFormula::terms).sum();
        let path = fam.dir_f.iter().map(|d| d.len() as u64).sum::<u64>() + 1;
        (SAMPLES as u64 + 1) * (terms + path)
    }

    /// The minimum normalised margin over the samples, capped at 1/4 (beyond that clearance is
    /// plenty; the cap keeps the optimum near simple coefficients).
    fn value(&self, fam: &Family, z: &[f64]) -> f64 {
        let pos = self.positions_or_nan(fam, z);
        let Some(pos) = pos else { return f64::NEG_INFINITY };
        let vel: Vec<Vec<f64>> = pos.iter().map(|c| deriv_f(c)).collect();
        let acc: Vec<Vec<f64>> = vel.iter().map(|c| deriv_f(c)).collect();
        let te = fam.t_end.to_f64_approx();
        let mut worst: f64 = 0.25;
        let mut x = vec![0.0; pos.len()];
        for j in 0..=SAMPLES {
            let t = te * j as f64 / SAMPLES as f64;
            for (xi, c) in x.iter_mut().zip(&pos) {
                *xi = eval_f(c, t);
            }
            for f in &self.free {
                worst = worst.min(f.margin(&x) / self.scale);
            }
            if self.with_bounds {
                for (ds, bounds) in [(&vel, &self.p.velocity_bounds), (&acc, &self.p.acceleration_bounds)] {
                    for (axis, b) in bounds.iter().enumerate() {
                        let Some((lo, hi)) = b else { continue };
                        let (lo, hi) = (lo.to_f64_approx(), hi.to_f64_approx());
                        let v = eval_f(&ds[axis], t);
                        let n = lo.abs().max(hi.abs()).max(1e-9);
                        worst = worst.min((hi - v) / n).min((v - lo) / n);
                    }
                }
            }
        }
        if worst.is_finite() { worst } else { f64::NEG_INFINITY }
    }

    fn positions_or_nan(&self, fam: &Family, z: &[f64]) -> Option<Vec<Vec<f64>>> {
        if z.iter().any(|v| !v.is_finite()) {
            return None;
        }
        Some(fam.positions_f(z))
    }
}

/// The duration `2^u` as a rational with denominator at most 1024, for `u` in [-6, 6]: longer
/// durations let fast excursions slip between the clearance's samples.
fn duration_of(u: f64) -> Option<Rat> {
    if !u.is_finite() || !(-6.0..=6.0).contains(&u) {
        return None;
    }
    round_rational(2f64.powf(u), 1024).filter(|t| t.is_positive())
}


/// Starting points: zero, and the straight line pushed sideways both ways (the mid-time
/// displacement perpendicular to the motion, of a few sizes), and along each parameter.
fn starts(fam: &Family, from: &State, to: &State, scale: f64) -> Vec<(Vec<f64>, f64)> {
    let n = fam.params();
    let dim = from.position().len();
    let te = fam.t_end.to_f64_approx();
    let mid: Vec<f64> = fam.dir_f.iter().map(|d| eval_f(d, te / 2.0)).collect();
    let d: Vec<f64> = (0..dim).map(|a| to.position()[a].to_f64_approx() - from.position()[a].to_f64_approx()).collect();
    // Sideways directions in the workspace.
    let mut sides: Vec<Vec<f64>> = Vec::new();
    match dim {
        2 => sides.push(vec![-d[1], d[0]]),
        3 => {
            let e = if d[0].abs() <= d[1].abs() && d[0].abs() <= d[2].abs() { [1.0, 0.0, 0.0] } else if d[1].abs() <= d[2].abs() { [0.0, 1.0, 0.0] } else { [0.0, 0.0, 1.0] };
            let c = [d[1] * e[2] - d[2] * e[1], d[2] * e[0] - d[0] * e[2], d[0] * e[1] - d[1] * e[0]];
            let c2 = [d[1] * c[2] - d[2] * c[1], d[2] * c[0] - d[0] * c[2], d[0] * c[1] - d[1] * c[0]];
            sides.push(c.to_vec());
            sides.push(c2.to_vec());
        }
        _ => sides.push(vec![1.0; dim]),
    }
    let mut out = vec![(vec![0.0; n], 1.0)];
    for side in &sides {
        let norm = side.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-12 {
            continue;
        }
        // z_i = h * side[owner_i] / mid_i spread over the parameters of each axis.
        for h in [0.5, 1.0, 2.0] {
            for sign in [1.0, -1.0] {
                let mut z = vec![0.0; n];
                let mut ok = false;
                for axis in 0..dim {
                    let ps: Vec<usize> = (0..n).filter(|&i| fam.owner[i] == axis && mid[i].abs() > 1e-12).collect();
                    if let Some(&i) = ps.first() {
                        z[i] = sign * h * scale * side[axis] / norm / mid[i];
                        ok = true;
                    }
                }
                if ok {
                    let step = z.iter().map(|v| v.abs()).fold(0.0, f64::max).max(1.0) / 4.0;
                    out.push((z, step));
                }
            }
        }
    }
    for i in 0..n {
        if mid[i].abs() > 1e-12 {
            for sign in [1.0, -1.0] {
                let mut z = vec![0.0; n];
                z[i] = sign * scale / mid[i];
                let step = z[i].abs() / 4.0;
                out.push((z, step));
            }
        }
    }
    out
}

/// The numerical search on one family: optima from each start, best first. `stop` sees each
/// optimum as it is found (to round and certify it at once) and ends the search by returning
/// true; the later starts then do not run.
fn optimise(
    fam: &Family,
    cl: &Clearance,
    from: &State,
    to: &State,
    budget: &Budget,
    stop: &mut dyn FnMut(&[f64], f64) -> Result<bool>,
) -> Result<Vec<(Vec<f64>, f64)>> {
    let n = fam.params();
    if n == 0 {
        let v = cl.value(fam, &[]);
        stop(&[], v)?;
        return Ok(vec![(vec![], v)]);
    }
    let mut found = Vec::new();
    for (z0, step) in starts(fam, from, to, cl.scale) {
        let mut objective = |z: &[f64]| -> Result<f64> {
            budget.spend("curved search", cl.cost(fam))?;
            Ok(-cl.value(fam, z))
        };
        let (z, v) = nelder_mead(&mut objective, &z0, step, 120 * n)?;
        let done = stop(&z, -v)?;
        found.push((z, -v));
        if done {
            break;
        }
    }
    found.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap_or(std::cmp::Ordering::Equal));
    Ok(found)
}

/// Certify the parameters `z` of `fam` exactly; the feasible outcome's data if it passes.
pub(crate) fn certify(p: &Problem, fam: &Family, mode: &Mode, z: &[Rat], budget: &Budget) -> Result<Option<(Rat, String, Option<MinDuration>, Vec<UPoly>)>> {
    budget.spend("curved certification", 1)?;
    let k = p.integrators;
    let positions = fam.positions(k, z);
    match mode {
        Mode::Scaled => {
            let one = Rat::one();
            if path_failure(p, &positions, &one, budget)?.is_some() {
                return Ok(None);
            }
            let profiles: Vec<UPoly> = positions.iter().zip(&fam.init).map(|(q, i)| q - &UPoly::constant(i[0].clone())).collect();
            let md = sg::min_duration(p, &profiles, budget)?;
            let Some((t, how)) = sg::choose_duration(&md, budget)? else { return Ok(None) };
            let pos = (0..p.dimension).map(|a| sg::scaled(&fam.init[a][0], &profiles[a], &t, budget)).collect::<Result<Vec<_>>>()?;
            Ok(Some((t, how, Some(md), pos)))
        }
        Mode::Fixed(_) | Mode::DurationSearch => {
            let t = fam.t_end.clone();
            let seg = Segment { duration: t.clone(), position: positions.clone(), claimed_pattern: None, claimed_velocity: None, claimed_input: None };
            if !bounds_hold_t(p, &seg, budget)? || path_failure(p, &positions, &t, budget)?.is_some() {
                return Ok(None);
            }
            let how = if matches!(mode, Mode::Fixed(_)) { "fixed by the problem".to_string() } else { "the candidate duration (1, 2, 4, 1/2, 3, 8, ...) with the best numerical clearance that was certified".to_string() };
            Ok(Some((t, how, None, positions)))
        }
    }
}

/// Round the optima to simple rationals and certify them, simplest first.
fn round_and_certify(
    p: &Problem,
    fam: &Family,
    cl: &Clearance,
    mode: &Mode,
    optima: &[(Vec<f64>, f64)],
    report: &mut CurvedReport,
    budget: &Budget,
) -> Result<Option<(Rat, String, Option<MinDuration>, Vec<UPoly>)>> {
    let mut seen: Vec<Vec<Rat>> = Vec::new();
    for (z, v) in optima.iter().take(6) {
        if *v <= 0.0 {
            continue;
        }
        for &den in &DENOMINATORS {
            let Some(zr) = z.iter().map(|x| round_rational(*x, den)).collect::<Option<Vec<Rat>>>() else { break };
            if seen.contains(&zr) {
                continue;
            }
            seen.push(zr.clone());
            let zf: Vec<f64> = zr.iter().map(|q| q.to_f64_approx()).collect();
            budget.spend("curved search", cl.cost(fam))?;
            if cl.value(fam, &zf) <= 0.0 {
                continue;
            }
            report.candidates += 1;
            if let Some(ok) = certify(p, fam, mode, &zr, budget)? {
                report.witness = Some(fam.inputs(&zr));
                return Ok(Some(ok));
            }
        }
    }
    Ok(None)
}

/// Decide a segment family with free coefficients (see the module header).
///
/// Given: the problem, the segment's boundary states, the mode (scaled, fixed duration, or a
/// duration search), a budget.
/// Returns: a certified feasible trajectory, an infeasibility certificate (the time set `S`), or
/// unknown with what was reached.
///
/// # Errors
/// [`Error::Budget`] naming the stage ("curved search", "curved certification", ...).
pub fn decide(p: &Problem, from: &State, to: &State, mode: Mode, budget: &Budget) -> Result<Outcome> {
    let mut report = CurvedReport { times_are_fractions: mode == Mode::Scaled, ..CurvedReport::default() };
    let Some(cl) = Clearance::new(p, from, to, mode != Mode::Scaled) else {
        return Ok(Outcome::Unknown { reason: "a region has quantifiers, which the numerical clearance does not evaluate".into(), report });
    };
    // Step 1: the families (one per duration tried).
    let durations: Vec<Rat> = match &mode {
        Mode::Scaled => vec![Rat::one()],
        Mode::Fixed(t) => vec![t.clone()],
        Mode::DurationSearch => DURATIONS.iter().map(|&(n, d)| Rat::frac(n, d)).collect(),
    };
    let mut families: Vec<(Family, Vec<(Vec<f64>, f64)>)> = Vec::new();
    for t in &durations {
        let Some(fam) = Family::new(p, from, to, t, budget)? else { continue };
        // Step 2: numerical optimisation of the clearance; with one duration each optimum
        // is rounded and certified as soon as it is found (Step 3 for that family).
        let mut certified = None;
        let optima = {
            let mut stop = |z: &[f64], v: f64| -> Result<bool> {
                if mode == Mode::DurationSearch || v <= 0.0 {
                    return Ok(false);
                }
                certified = round_and_certify(p, &fam, &cl, &mode, &[(z.to_vec(), v)], &mut report, budget)?;
                Ok(certified.is_some())
            };
            optimise(&fam, &cl, from, to, budget, &mut stop)?
        };
        if let Some((duration, duration_choice, min_duration, position)) = certified {
            return Ok(Outcome::Feasible { duration, duration_choice, min_duration, position, report });
        }
        families.push((fam, optima));
    }
    if families.is_empty() {
        // For one duration (or the scaled family, which stands for all) this is a proof; for a
        // duration search it is only the durations tried.
        return Ok(if mode == Mode::DurationSearch {
            // Not a proof yet: the refinement with the duration as an unknown (and the
            // whole-segment sentence) decide whether some other duration has a solution.
            super::freeduration::refine(p, from, to, &cl, report, budget)?
        } else {
            Outcome::Infeasible { reason: "the boundary equations have no solution for this duration".into(), report }
        });
    }
    // Step 3: round and certify, families with the best clearance first.
    families.sort_by(|a, b| {
        let va = a.1.first().map(|x| x.1).unwrap_or(f64::NEG_INFINITY);
        let vb = b.1.first().map(|x| x.1).unwrap_or(f64::NEG_INFINITY);
        vb.partial_cmp(&va).unwrap_or(std::cmp::Ordering::Equal)
    });
    for (fam, optima) in &families {
        let m = if mode == Mode::DurationSearch { Mode::DurationSearch } else { mode.clone() };
        if let Some((duration, duration_choice, min_duration, position)) = round_and_certify(p, fam, &cl, &m, optima, &mut report, budget)? {
            return Ok(Outcome::Feasible { duration, duration_choice, min_duration, position, report });
        }
    }
    // Step 3b: a free duration the family depends on: optimise the duration with the
    // parameters (log2 T and z together), from the best few listed durations.
    if mode == Mode::DurationSearch {
        let starts: Vec<(f64, Vec<f64>)> = families.iter().take(3).filter_map(|(f, o)| o.first().map(|(z, _)| (f.t_end.to_f64_approx().log2(), z.clone()))).collect();
        let step_cost = families.first().map_or(SAMPLES as u64 + 1, |(f, _)| cl.cost(f));
        for (u0, z0) in starts {
            let mut x0 = vec![u0];
            x0.extend(z0);
            let mut objective = |x: &[f64]| -> Result<f64> {
                budget.spend("curved search", step_cost)?;
                let Some(t) = duration_of(x[0]) else { return Ok(f64::INFINITY) };
                Ok(match Family::new(p, from, to, &t, budget)? {
                    Some(f) if f.params() == x.len() - 1 => -cl.value(&f, &x[1..]),
                    _ => f64::INFINITY,
                })
            };
            let step = x0[1..].iter().map(|v| v.abs()).fold(0.0, f64::max).max(1.0) / 4.0;
            let (x, v) = nelder_mead(&mut objective, &x0, step.max(0.5), 120 * x0.len())?;
            if -v <= 0.0 {
                continue;
            }
            // Round the duration (simplest first), then the parameters of its family.
            for &den in &DENOMINATORS[..8] {
                let Some(t) = duration_of(x[0]).and_then(|t| round_rational(t.to_f64_approx(), den)).filter(|t| t.is_positive()) else { continue };
                let Some(fam) = Family::new(p, from, to, &t, budget)? else { continue };
                if fam.params() != x.len() - 1 {
                    continue;
                }
                let optima = vec![(x[1..].to_vec(), cl.value(&fam, &x[1..]))];
                if let Some((duration, duration_choice, min_duration, position)) = round_and_certify(p, &fam, &cl, &Mode::DurationSearch, &optima, &mut report, budget)? {
                    let duration_choice = format!("{duration_choice}; the duration optimised with the coefficients and rounded");
                    return Ok(Outcome::Feasible { duration, duration_choice, min_duration, position, report });
                }
            }
        }
    }
    // Step 4: the infeasible side. A free duration the family depends on is one more unknown
    // of the refinement ([`super::freeduration`]).
    if mode == Mode::DurationSearch {
        return super::freeduration::refine(p, from, to, &cl, report, budget);
    }
    let (fam, _) = &families[0];
    refine(p, from, to, fam, &cl, &mode, report, budget)
}

/// The counterexample-guided refinement over a finite time set (module header, infeasible side).
/// When it does not close (its sentence out of its share, or 8 rounds without a proof), the
/// whole-segment sentence decides ([`super::freeduration::whole_segment`]): at the fixed
/// duration, or at `T = 1` for a rest-to-rest family with a free duration.
#[allow(clippy::too_many_arguments)]
fn refine(p: &Problem, from: &State, to: &State, fam: &Family, cl: &Clearance, mode: &Mode, mut report: CurvedReport, budget: &Budget) -> Result<Outcome> {
    let fixed = match mode {
        Mode::Fixed(t) => Some(t.clone()),
        _ => None,
    };
    let k = p.integrators;
    let n = fam.params();
    let zs: Vec<Var> = (0..n).map(|i| Var::new(&format!("c_{i}"))).collect();
    let mut times = vec![Rat::midpoint(&Rat::zero(), &fam.t_end)];
    let unit = if report.times_are_fractions { "fractions s = t/T of the segment" } else { "local time" };
    for round in 0..ROUNDS {
        report.rounds = round + 1;
        report.times = times.clone();
        // Step 4a: the sentence ex z: and_{s in S} free(x(z, s)).
        let mut parts = Vec::new();
        for s in &times {
            let xs = fam.positions_at(k, s, &zs);
            for ob in &p.obstacles {
                parts.push(Formula::Not(Box::new(substitute(&ob.formula, &p.variables, &xs))));
            }
            if let Some(w) = &p.workspace {
                parts.push(substitute(&w.formula, &p.variables, &xs));
            }
        }
        let body = Formula::And(parts);
        let sentence = if n == 0 { body } else { Formula::Exists(zs.clone(), Box::new(body)) };
        let sub = Budget::new(QE_STEPS.min(budget.remaining()));
        let out = eliminate(&sentence, &QeOptions::default(), &sub);
        budget.spend("curved refinement", sub.spent().max(1))?;
        let out = match out {
            Ok(o) => o,
            Err(Error::Budget(_)) | Err(Error::Unsupported { .. }) => {
                let why = match out { Err(Error::Budget(b)) => format!("ran out of its share of the budget ({b})"), Err(e) => format!("is not handled yet ({e})"), Ok(_) => unreachable!() };
                let reached = format!(
                    "{} rounded candidate(s) were certified exactly and none passed; the refinement's sentence over {} time(s) {} ({} {})",
                    report.candidates, times.len(), why, unit, fmt_times(&times)
                );
                return super::freeduration::whole_segment(p, from, to, fixed.as_ref(), &reached, report, budget);
            }
            Err(e) => return Err(e),
        };
        report.refinement_method = Some(out.method.clone());
        if out.result == Formula::False {
            let reason = format!(
                "every path of this family meets {}{} at some time in {{{}}} ({}): the sentence 'ex free coefficients: the path avoids every obstacle{} at each of these times' is false (decided exactly by {}); {} rounded candidate(s) were certified before",
                p.obstacles_phrase(),
                if p.workspace.is_some() { " or leaves the workspace" } else { "" },
                fmt_times(&times),
                unit,
                if p.workspace.is_some() { " and stays in the workspace" } else { "" },
                out.method,
                report.candidates
            );
            let reason = if report.times_are_fractions {
                format!("{reason}; by the time change t = T s the family of every duration is this one, so no duration fixes it")
            } else {
                reason
            };
            return Ok(Outcome::Infeasible { reason, report });
        }
        // Step 4b: a candidate satisfying S, and its earliest violating time (exact).
        let Some(point) = out.point.filter(|pt| pt.len() == n) else { break };
        let z: Vec<Rat> = point.iter().map(|(_, r)| simple_rational(r)).collect();
        report.candidates += 1;
        if let Some(ok) = certify(p, fam, mode, &z, budget)? {
            report.witness = Some(fam.inputs(&z));
            let (duration, duration_choice, min_duration, position) = ok;
            return Ok(Outcome::Feasible { duration, duration_choice, min_duration, position, report });
        }
        let positions = fam.positions(k, &z);
        let deepest = deepest_violation(p, cl, &positions, &fam.t_end, budget)?;
        let t = match deepest {
            Some(t) => t,
            None => match first_violation(p, &positions, &fam.t_end, budget)? {
                Some(t) => t,
                None => break,
            },
        };
        if times.contains(&t) {
            break;
        }
        times.push(t);
        times.sort();
    }
    let reached = format!(
        "{} rounded candidate(s) were certified exactly and none passed; the refinement reached |S| = {} time(s) ({} {}) in {} round(s) without a proof either way",
        report.candidates,
        times.len(),
        unit,
        fmt_times(&times),
        report.rounds
    );
    report.times = times;
    // The complete fallback: the sentence over every time of the segment, decided by CAD.
    super::freeduration::whole_segment(p, from, to, fixed.as_ref(), &reached, report, budget)
}

/// A rational inside the isolating interval of `r` (r itself when rational).
pub(crate) fn simple_rational(r: &Real) -> Rat {
    match r.as_rat() {
        Some(q) => q.clone(),
        None => {
            let (lo, hi) = r.enclosure();
            Rat::simplest_between(&lo, &hi)
        }
    }
}

/// The time where the path is deepest inside an obstacle (or outside the workspace), found on
/// a fine f64 grid, rounded to the simplest rational (increasing denominators) at which the
/// violation holds exactly. Deep counterexamples make the refinement converge in few rounds
/// (the first violating instant of a witness that grazes the last time set would only creep).
pub(crate) fn deepest_violation(p: &Problem, cl: &Clearance, positions: &[UPoly], t_end: &Rat, budget: &Budget) -> Result<Option<Rat>> {
    const FINE: usize = 512;
    budget.spend("curved refinement", FINE as u64)?;
    let pos: Vec<Vec<f64>> = positions.iter().map(to_f64s).collect();
    let te = t_end.to_f64_approx();
    let mut best: Option<(f64, f64)> = None;
    let mut x = vec![0.0; pos.len()];
    for j in 1..FINE {
        let t = te * j as f64 / FINE as f64;
        for (xi, c) in x.iter_mut().zip(&pos) {
            *xi = eval_f(c, t);
        }
        let m = cl.free.iter().map(|f| f.margin(&x)).fold(f64::INFINITY, f64::min);
        if m < 0.0 && best.is_none_or(|(bm, _)| m < bm) {
            best = Some((m, t));
        }
    }
    let Some((_, t)) = best else { return Ok(None) };
    for &den in &DENOMINATORS {
        let Some(q) = round_rational(t, den) else { return Ok(None) };
        if !q.is_positive() || &q >= t_end {
            continue;
        }
        let xs: Vec<Rat> = positions.iter().map(|c| c.eval(&q)).collect();
        let value = |v: Var| p.variables.iter().position(|w| *w == v).map(|i| xs[i].clone());
        let inside_obstacle = p.obstacles.iter().any(|o| o.formula.eval(&value) == Some(true));
        let outside = p.workspace.as_ref().is_some_and(|w| w.formula.eval(&value) == Some(false));
        if inside_obstacle || outside {
            return Ok(Some(q));
        }
    }
    Ok(None)
}

/// A rational time inside the first cell of `[0, T]` where the path is not free (inside an
/// obstacle or outside the workspace); `None` when there is none or the cell is an irrational
/// point.
pub(crate) fn first_violation(p: &Problem, positions: &[UPoly], t_end: &Rat, budget: &Budget) -> Result<Option<Rat>> {
    let t = Var::new("t");
    let iv = Interval::closed(Real::from_rat(Rat::zero()), Real::from_rat(t_end.clone()));
    let mut free = Vec::new();
    let mut shared = super::verify::Along::new(&p.variables, positions, t, budget)?;
    for ob in &p.obstacles {
        free.push(Formula::Not(Box::new(shared.region(&ob.formula, budget)?)));
    }
    if let Some(w) = &p.workspace {
        free.push(shared.region(&w.formula, budget)?);
    }
    let mut best: Option<Rat> = None;
    for phi in free {
        let d = decide_interval(Quantifier::Forall, t, &phi, &iv, budget)?;
        if d.holds {
            continue;
        }
        let Some(s) = d.cell.map(|c| c.sample()) else { continue };
        let Some(q) = s.as_rat().cloned() else { continue };
        if best.as_ref().is_none_or(|b| q < *b) {
            best = Some(q);
        }
    }
    Ok(best)
}

/// The region with the position variables replaced by polynomials.
pub(crate) fn substitute(region: &Formula, vars: &[Var], xs: &[MPoly]) -> Formula {
    region.map_atoms(&mut |a: &Atom| {
        let mut q = a.poly.clone();
        for (v, x) in vars.iter().zip(xs) {
            if q.contains_var(*v) {
                q = q.subst(*v, x);
            }
        }
        Formula::Atom(Atom { poly: q, rel: a.rel })
    })
}

pub(crate) fn fmt_times(ts: &[Rat]) -> String {
    ts.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ")
}

/// Put a curved outcome into the segment's plan (`grid` simple choices were tried before).
pub(crate) fn apply(out: &mut SegmentPlan, outcome: Outcome, grid: usize, scalable: bool) {
    out.method = "curved family: exact boundary solution, numerical clearance proposes, exact one-variable decision certifies; counterexample-guided refinement over times for infeasibility".into();
    match outcome {
        Outcome::Feasible { duration, duration_choice, min_duration, position, report } => {
            out.verdict = Verdict::Feasible;
            out.reason = format!(
                "a certified curved trajectory was found after {grid} simple choice(s) failed: {} rounded candidate(s) of the numerical clearance search certified exactly, witness input coefficients {}; parameter_set lists the boundary conditions only; the exact feasible set of the family, when it has one or two parameters, is parameter_region",
                report.candidates,
                report.witness.as_ref().map(|w| fmt_witness(w)).unwrap_or_default()
            );
            out.duration = Some(duration);
            out.duration_choice = Some(duration_choice);
            out.min_duration = min_duration;
            out.position = Some(position);
            out.failure = None;
            out.curved = Some(report);
        }
        Outcome::Infeasible { reason, report } => {
            out.verdict = Verdict::Infeasible;
            out.reason = reason.clone();
            out.duration_independent = scalable;
            out.parameter_set = "false".into();
            out.parameter_set_exact = true;
            out.duration = None;
            out.duration_choice = None;
            out.position = None;
            out.failure = Some(Failure { constraint: "curved family".into(), message: reason, time: None, position: None });
            out.curved = Some(report);
        }
        Outcome::Unknown { reason, report } => {
            out.verdict = Verdict::Unknown;
            out.reason = format!("{reason} ({grid} simple choice(s) were tried first)");
            out.curved = Some(report);
        }
    }
}

fn fmt_witness(w: &[Vec<Rat>]) -> String {
    w.iter().map(|c| format!("({})", c.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(", "))).collect::<Vec<_>>().join(" ")
}

