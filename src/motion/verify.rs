//! Exact certification of a piecewise-polynomial trajectory against a problem: boundary
//! conditions, continuity, the input class, velocity and acceleration bounds, the workspace and
//! every obstacle, for **every** time (not at sample times).
//!
//! Every check is a one-variable decision `forall t in [0, T]: phi(t)` over exact polynomials
//! ([`crate::qe::decide_interval`]); a failed check reports its earliest violation as an exact
//! time (rational or algebraic, with a decimal), the position there, and the constraint.

use super::model::{InitialAcceleration, Problem, Region};
use super::trajectory::{Segment, Trajectory};
use crate::algebraic::Real;
use crate::arith::{Bound, Interval, Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{Composer, MPoly, UPoly, Var};
use crate::qe::driver::{enclose, value_at};
use crate::qe::{decide_interval, Decision, Quantifier};
use serde::Serialize;

/// Digits in decimal approximations.
const DIGITS: usize = 12;

/// An exact real with its decimal approximation, for the wire.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ExactValue {
    pub exact: String,
    pub approx: String,
}

impl ExactValue {
    pub fn of(r: &Real) -> ExactValue {
        ExactValue { exact: r.to_string(), approx: r.to_decimal(DIGITS) }
    }
    pub fn rat(r: &Rat) -> ExactValue {
        ExactValue { exact: r.to_string(), approx: r.to_decimal(DIGITS) }
    }
}

/// One failed constraint.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Violation {
    /// 0-based segment index.
    pub segment: usize,
    /// What was violated, e.g. `acceleration_bounds[1]`, `obstacles[0] "disk"`, `goal.velocity`.
    pub constraint: String,
    /// A sentence saying what happened.
    pub message: String,
    /// The earliest time of the violation in the segment's local time (exact), if it is about
    /// a time interval.
    pub time: Option<ExactValue>,
    /// The same time measured from the start of the motion.
    pub global_time: Option<ExactValue>,
    /// The position at `time` (decimal approximations; exact where the time is rational).
    pub position: Option<Vec<String>>,
    /// The worst value reached (e.g. the largest |acceleration|), exact where possible.
    pub worst: Option<ExactValue>,
}

impl Violation {
    /// A violation at the rational local time `time` of `seg` (segment `segment`, which starts
    /// at `start_time`), with the position there.
    fn at_time(segment: usize, seg: &Segment, start_time: &Rat, time: &Rat, constraint: String, message: String) -> Violation {
        Violation {
            segment,
            constraint,
            message,
            time: Some(ExactValue::rat(time)),
            global_time: Some(ExactValue::rat(&(start_time + time))),
            position: Some(seg.position.iter().map(|p| p.eval(time).to_string()).collect()),
            worst: None,
        }
    }
}

/// One passed or failed check, for the certificate.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Check {
    pub segment: usize,
    pub constraint: String,
    pub holds: bool,
}

/// The smallest value of an obstacle's defining polynomial along the trajectory.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Approach {
    pub obstacle: String,
    /// The polynomial `p` of a region `p rel 0`.
    pub polynomial: String,
    pub segment: usize,
    pub time: ExactValue,
    /// The value of `p` there, exactly (a rational, or `root(P, (lo, hi))`).
    pub value: ExactValue,
}

/// The outcome of [`verify`].
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Report {
    /// True when every check holds.
    pub ok: bool,
    pub violations: Vec<Violation>,
    pub checks: Vec<Check>,
    /// Observed velocity sign pattern per segment (`+`, `-`, `0` constant, `~` changes sign).
    pub patterns: Vec<String>,
    pub nearest_approach: Vec<Approach>,
    /// `"exact"`: every decision above used exact arithmetic.
    pub method: String,
}

fn closed_0_t(t: &Rat) -> Interval<Real> {
    Interval::closed(Real::from_rat(Rat::zero()), Real::from_rat(t.clone()))
}

/// The region's formula with the position variables replaced by the trajectory's polynomials
/// in `t`, each substitution charged first ([`MPoly::subst_budgeted`], stage "substitution").
///
/// # Errors
/// [`Error::Budget`].
pub fn along(region: &Formula, vars: &[Var], position: &[UPoly], t: Var, budget: &Budget) -> Result<Formula> {
    Along::new(vars, position, t, budget)?.region(region, budget)
}

/// Regions along one trajectory piece: [`along`] for many regions with the same position
/// polynomials, sharing the powers of the positions ([`Composer`]).
pub struct Along<'a> {
    vars: &'a [Var],
    position: &'a [UPoly],
    t: Var,
    composer: Composer,
}

impl<'a> Along<'a> {
    /// # Errors
    /// [`Error::Budget`].
    pub fn new(vars: &'a [Var], position: &'a [UPoly], t: Var, budget: &Budget) -> Result<Along<'a>> {
        let subs: Vec<(Var, &UPoly)> = vars.iter().copied().zip(position).collect();
        Ok(Along { vars, position, t, composer: Composer::new(&subs, "substitution", budget)? })
    }

    /// The region's formula with the position variables replaced by the positions in `t`.
    ///
    /// # Errors
    /// [`Error::Budget`].
    pub fn region(&mut self, region: &Formula, budget: &Budget) -> Result<Formula> {
        let t = self.t;
        let mut subs: Option<Vec<MPoly>> = None;
        let mut failed = None;
        let f = region.map_atoms(&mut |a: &Atom| {
            if failed.is_some() {
                return Formula::Atom(a.clone());
            }
            // Atoms in the position variables alone (every obstacle and workspace of a problem):
            // composed in dense integer arithmetic; anything else by the general substitution.
            match self.composer.compose(&a.poly, "substitution", budget) {
                Ok(Some(u)) => return Formula::Atom(Atom { poly: MPoly::from_upoly(&u, t), rel: a.rel }),
                Ok(None) => {}
                Err(e) => {
                    failed = Some(e);
                    return Formula::Atom(a.clone());
                }
            }
            let subs = subs.get_or_insert_with(|| self.position.iter().map(|p| MPoly::from_upoly(p, t)).collect());
            match a.poly.subst_all_budgeted(self.vars.iter().copied().zip(subs.iter()), "substitution", budget) {
                Ok(p) => Formula::Atom(Atom { poly: p, rel: a.rel }),
                Err(e) => {
                    failed = Some(e);
                    Formula::Atom(a.clone())
                }
            }
        });
        match failed {
            Some(e) => Err(e.into()),
            None => Ok(f),
        }
    }
}

fn time_var() -> Var {
    Var::new("t")
}

/// `r + c` for a real `r` and a rational `c`, the shift and its root's bracket charged first
/// ([`Real::add_rat_budgeted`]).
///
/// # Errors
/// [`Error::Budget`].
pub fn shift_real(r: &Real, c: &Rat, budget: &Budget) -> Result<Real> {
    Ok(r.add_rat_budgeted(c, budget)?)
}

/// Position at a real time, as decimal strings (exact fractions when the time is rational; for
/// an algebraic time `~` and the decimal of the exact value there).
pub(crate) fn position_at(position: &[UPoly], time: &Real, budget: &Budget) -> Result<Vec<String>> {
    // Horner (or interval Horner) at a point of `b` bits: n rational products growing to
    // bits(p) + n b bits, each normalised; charged before any of it.
    let at_bits = |b: u64| -> u128 {
        use crate::budget::cost;
        position.iter().map(|p| {
            let n = p.coeffs().len() as u64;
            let grown = p.max_bits().saturating_add(n.saturating_mul(b + 1));
            4 * u128::from(n) * (cost::mul(grown, b) + cost::mul(grown, grown))
        }).sum()
    };
    Ok(match time.as_rat() {
        Some(q) => {
            budget.charge_words("verification", at_bits(q.bit_len() as u64))?;
            position.iter().map(|p| p.eval(q).to_string()).collect()
        }
        None => {
            // Display only: the time's isolating interval is refined far below the printed
            // digits (charged by bits) and each coordinate bounded over it (no decimal is
            // parsed back).
            time.refine_budgeted(&Rat::new(crate::arith::Int::one(), crate::arith::Int::from(10u32).pow(DIGITS as u32 + 10)), budget)?;
            let (lo, hi) = time.enclosure();
            budget.charge_words("verification", 2 * at_bits(lo.bit_len().max(hi.bit_len()) as u64))?;
            position
                .iter()
                .map(|p| {
                    let (a, b) = enclose(p, &lo, &hi);
                    format!("~{}", ((a + b) / Rat::from_i64(2)).to_decimal(DIGITS))
                })
                .collect()
        }
    })
}

/// `|r|`, the sign found by a budgeted comparison.
fn abs_real(r: &Real, budget: &Budget) -> Result<Real> {
    Ok(if r.cmp_rat_budgeted(&Rat::zero(), budget)?.is_lt() { r.neg() } else { r.clone() })
}

/// Refine `r` (charged by bits) far enough that its display to [`DIGITS`] digits, by the
/// unbudgeted [`ExactValue::of`] and `to_decimal`, does no further work worth charging.
fn prerefine(r: &Real, budget: &Budget) -> Result<()> {
    r.to_decimal_budgeted(DIGITS, budget)?;
    Ok(())
}

/// The points of `[0, t]` where an extreme of `p` on it can be: both ends, then the critical
/// points strictly inside in increasing order. When Descartes' rule proves `p'` root-free on
/// `(0, t)` (the common case of an obstacle far from a segment) no root is isolated at all.
///
/// # Errors
/// [`Error::Budget`].
pub fn extreme_points(p: &UPoly, t: &Rat, budget: &Budget) -> Result<Vec<Real>> {
    let mut cands: Vec<Real> = vec![Real::from_rat(Rat::zero()), Real::from_rat(t.clone())];
    let dp = p.derivative();
    if !dp.is_zero() && t.is_positive() && !derivative_keeps_sign(&dp, t, budget)? && !crate::roots::no_root_between(&dp, &Rat::zero(), t, budget)? {
        for (r, _) in Real::roots_of(&dp, budget)? {
            if r.cmp_rat_budgeted(&Rat::zero(), budget)?.is_gt() && r.cmp_rat_budgeted(t, budget)?.is_lt() {
                cands.push(r);
            }
        }
    }
    Ok(cands)
}

/// Whether `dp` has a sign certified on all of `[0, t]` by its Bernstein enclosure (about
/// `n^2` interval operations, charged by [`crate::roots::bernstein::range_enclosure_words`]), so
/// `p` is monotone there.
fn derivative_keeps_sign(dp: &UPoly, t: &Rat, budget: &Budget) -> Result<bool> {
    budget.charge_words("verification", crate::roots::bernstein::range_enclosure_words(dp, &Rat::zero(), t))?;
    Ok(crate::roots::bernstein::sign_on(dp, &Rat::zero(), t).is_some())
}

/// A candidate for an extreme: `p(at)` lies in `[lo, hi]` (`lo == hi` is the exact value).
pub struct Candidate<'a> {
    pub p: &'a UPoly,
    pub at: Real,
    lo: Rat,
    hi: Rat,
}

impl<'a> Candidate<'a> {
    /// The candidate `p(at)` with a rational enclosure of its value: exact at a rational point;
    /// at an algebraic point, the point refined to a width of `2^-24 (1 + |scale|)` (charged) and
    /// `p` enclosed over its interval by a Taylor expansion (charged as two Taylor shifts).
    ///
    /// # Errors
    /// [`Error::Budget`].
    pub fn new(p: &'a UPoly, at: Real, scale: &Rat, budget: &Budget) -> Result<Candidate<'a>> {
        if at.as_rat().is_some() {
            let v = value_at(p, &at, budget)?.as_rat().cloned().expect("invariant: p at a rational is rational");
            return Ok(Candidate { p, at, lo: v.clone(), hi: v });
        }
        let width = (Rat::one() + scale.abs()) / Rat::from_i64(1 << 24);
        at.refine_budgeted(&width, budget)?;
        let (a, b) = at.enclosure();
        budget.charge_words("verification", 2 * p.shift_words(if a.bit_len() > b.bit_len() { &a } else { &b }))?;
        let (lo, hi) = enclose(p, &a, &b);
        Ok(Candidate { p, at, lo, hi })
    }
}

/// The first candidate where the largest (`max`) or smallest value is reached, and that value,
/// exact. Candidates whose enclosure lies strictly beyond another's are certainly not it and
/// get no exact value; the others are evaluated exactly ([`value_at`]: a resultant at an
/// algebraic point) and compared as exact reals in order, so the answer is the one the exact
/// comparison of every candidate would give.
///
/// # Errors
/// [`Error::Budget`].
///
/// # Panics
/// If `cands` is empty.
pub fn pick_extreme<'a>(cands: Vec<Candidate<'a>>, max: bool, budget: &Budget) -> Result<(Candidate<'a>, Real)> {
    use std::cmp::Ordering;
    assert!(!cands.is_empty(), "invariant: pick_extreme needs a candidate");
    // A value every extreme reaches: the best lower (upper) end for a max (min).
    let reached = cands.iter().map(|c| if max { &c.lo } else { &c.hi }).fold(None::<&Rat>, |acc, v| match acc {
        Some(a) if (max && a >= v) || (!max && a <= v) => Some(a),
        _ => Some(v),
    }).expect("non-empty").clone();
    let mut best: Option<(Candidate<'a>, Real)> = None;
    for c in cands {
        let hopeless = if max { c.hi < reached } else { c.lo > reached };
        if hopeless {
            continue;
        }
        budget.spend("verification", 1)?;
        let v = if c.lo == c.hi { Real::from_rat(c.lo.clone()) } else { value_at(c.p, &c.at, budget)? };
        let better = match &best {
            None => true,
            Some((_, bv)) => v.cmp_budgeted(bv, budget)? == if max { Ordering::Greater } else { Ordering::Less },
        };
        if better {
            best = Some((c, v));
        }
    }
    Ok(best.expect("the candidate reaching `reached` is never hopeless"))
}

/// The extreme (max if `max`) of `p` on `[0, t]`: where it is reached and the value, both
/// exact; candidates (the ends and the critical points inside) are compared as exact reals
/// ([`pick_extreme`]).
///
/// # Errors
/// [`Error::Budget`].
pub fn extreme(p: &UPoly, t: &Rat, max: bool, budget: &Budget) -> Result<(Real, Real)> {
    let mut cands = Vec::new();
    for at in extreme_points(p, t, budget)? {
        cands.push(Candidate::new(p, at, t, budget)?);
    }
    let (c, v) = pick_extreme(cands, max, budget)?;
    Ok((c.at, v))
}

struct Ctx<'a> {
    problem: &'a Problem,
    budget: &'a Budget,
    violations: Vec<Violation>,
    checks: Vec<Check>,
}

impl Ctx<'_> {
    fn check(&mut self, segment: usize, constraint: String, holds: bool) {
        self.checks.push(Check { segment, constraint, holds });
    }

    /// `forall t in [0, T]: phi`; on failure records a violation at the earliest failing time.
    fn forall(
        &mut self,
        seg_index: usize,
        seg: &Segment,
        start_time: &Rat,
        phi: &Formula,
        constraint: String,
        what: &dyn Fn(&Real) -> String,
        worst: Option<ExactValue>,
    ) -> Result<bool> {
        let d: Decision = decide_interval(Quantifier::Forall, time_var(), phi, &closed_0_t(&seg.duration), self.budget)?;
        self.check(seg_index, constraint.clone(), d.holds);
        if !d.holds {
            let cell = d.cell.expect("a failed forall has a cell");
            let first = cell.infimum().unwrap_or_else(|| Real::from_rat(Rat::zero()));
            prerefine(&first, self.budget)?;
            let message = what(&first);
            self.violations.push(Violation {
                segment: seg_index,
                constraint,
                message,
                time: Some(ExactValue::of(&first)),
                global_time: Some(ExactValue::of(&shift_real(&first, start_time, self.budget)?)),
                position: Some(position_at(&seg.position, &first, self.budget)?),
                worst,
            });
        }
        Ok(d.holds)
    }
}

fn fmt_vec(v: &[Rat]) -> String {
    let s: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    format!("({})", s.join(", "))
}

fn deriv_name(j: usize) -> &'static str {
    match j {
        0 => "position",
        1 => "velocity",
        2 => "acceleration",
        3 => "jerk",
        _ => "derivative",
    }
}

/// Certify `traj` against `problem` exactly.
///
/// # Errors
/// [`Error::Invalid`] when the trajectory has the wrong number of segments; [`Error::Budget`].
pub fn verify(problem: &Problem, traj: &Trajectory, budget: &Budget) -> Result<Report> {
    let n = problem.segment_count();
    if traj.segments.len() != n {
        return Err(Error::invalid(
            "trajectory.segments",
            format!("has {} segments, but the problem has {n} (start, {} waypoints, goal)", traj.segments.len(), problem.waypoints.len()),
        ));
    }
    let mut cx = Ctx { problem, budget, violations: Vec::new(), checks: Vec::new() };
    let t = time_var();
    let k = problem.integrators;
    let states = problem.states();
    let mut patterns = Vec::with_capacity(n);
    let mut start_time = Rat::zero();
    // Per obstacle, the polynomial along each segment (single-atom regions only), for the
    // nearest approach, decided once over all segments at the end.
    let mut along_polys: Vec<Vec<(usize, UPoly)>> = vec![Vec::new(); problem.obstacles.len()];
    for (i, seg) in traj.segments.iter().enumerate() {
        budget.spend("verification", 1)?;
        let zero = Rat::zero();
        // Step 1: boundary conditions (position and derivatives below the chain length).
        for (end, state, time) in [(false, states[i], &zero), (true, states[i + 1], &seg.duration)] {
            let si = if end { i + 1 } else { i };
            for j in 0..k {
                let got: Vec<Rat> = seg.derivative(j).iter().map(|p| p.eval(time)).collect();
                let next;
                let (want, name) = if problem.shares(si, j) {
                    // A shared waypoint derivative: continuity with the next segment (checked once,
                    // at this segment's end).
                    if !end {
                        continue;
                    }
                    next = traj.segments[i + 1].derivative(j).iter().map(|p| p.eval(&zero)).collect::<Vec<Rat>>();
                    (&next, format!("continuity of the {} at {}", deriv_name(j), problem.state_field(si)))
                } else {
                    (&state.derivs[j], format!("{}.{}", problem.state_field(si), deriv_name(j)))
                };
                let ok = got == *want;
                cx.check(i, name.clone(), ok);
                if !ok {
                    let message = format!(
                        "segment {i}: {} at t = {time} is {}, but {} requires {}",
                        deriv_name(j), fmt_vec(&got), if problem.shares(si, j) { format!("continuity with segment {}", i + 1) } else { problem.state_field(si) }, fmt_vec(want)
                    );
                    cx.violations.push(Violation::at_time(i, seg, &start_time, time, name, message));
                }
            }
        }
        // Step 1b: acceleration continuity with two integrators: the input (the acceleration)
        // at this segment's end equals the next segment's at its start, exactly.
        if problem.shares_input(i + 1) {
            let got: Vec<Rat> = seg.derivative(k).iter().map(|p| p.eval(&seg.duration)).collect();
            let want: Vec<Rat> = traj.segments[i + 1].derivative(k).iter().map(|p| p.eval(&zero)).collect();
            let name = format!("continuity of the acceleration at {}", problem.state_field(i + 1));
            let ok = got == want;
            cx.check(i, name.clone(), ok);
            if !ok {
                let message = format!(
                    "segment {i}: acceleration at t = {} is {}, but continuity with segment {} at {} requires {} (its acceleration at t = 0)",
                    seg.duration, fmt_vec(&got), i + 1, problem.state_field(i + 1), fmt_vec(&want)
                );
                cx.violations.push(Violation::at_time(i, seg, &start_time, &seg.duration, name, message));
            }
        }
        // Step 2: the input class (degree) and the zero initial acceleration.
        let input = seg.derivative(k);
        for (axis, u) in input.iter().enumerate() {
            let deg = u.degree().unwrap_or(0);
            let ok = deg <= problem.input_degree;
            let name = format!("input_degree (axis {})", problem.variables[axis]);
            cx.check(i, name.clone(), ok);
            if !ok {
                cx.violations.push(Violation {
                    segment: i, constraint: name,
                    message: format!("segment {i}: the input on axis {} has degree {deg}, more than input_degree {}", problem.variables[axis], problem.input_degree),
                    time: None, global_time: None, position: None, worst: None,
                });
            }
        }
        if problem.initial_acceleration == InitialAcceleration::Zero {
            let acc0: Vec<Rat> = seg.derivative(2).iter().map(|p| p.eval(&zero)).collect();
            let ok = acc0.iter().all(|a| a.is_zero());
            cx.check(i, "initial_acceleration".into(), ok);
            if !ok {
                let message = format!("segment {i}: acceleration at t = 0 is {}, but initial_acceleration is \"zero\"", fmt_vec(&acc0));
                cx.violations.push(Violation::at_time(i, seg, &start_time, &zero, "initial_acceleration".into(), message));
            }
        }
        // Claimed velocity and input must be the position's derivatives.
        for (label, claimed, j) in [("velocity", &seg.claimed_velocity, 1), ("input", &seg.claimed_input, k)] {
            if let Some(c) = claimed {
                let ok = *c == seg.derivative(j);
                cx.check(i, format!("trajectory.{label}"), ok);
                if !ok {
                    cx.violations.push(Violation {
                        segment: i, constraint: format!("trajectory.segments[{i}].{label}"),
                        message: format!("segment {i}: the given {label} polynomials are not derivative {j} of the position"),
                        time: None, global_time: None, position: None, worst: None,
                    });
                }
            }
        }
        // Step 3: velocity and acceleration bounds for every time.
        for (j, bounds, field) in [(1usize, &problem.velocity_bounds, "velocity_bounds"), (2usize, &problem.acceleration_bounds, "acceleration_bounds")] {
            let ds = seg.derivative(j);
            for (axis, b) in bounds.iter().enumerate() {
                let Some((lo, hi)) = b else { continue };
                let p = &ds[axis];
                let mp = MPoly::from_upoly(p, t);
                let phi = Formula::And(vec![
                    Formula::Atom(Atom { poly: &mp - &MPoly::constant(hi.clone()), rel: Rel::Le }),
                    Formula::Atom(Atom { poly: &mp - &MPoly::constant(lo.clone()), rel: Rel::Ge }),
                ]);
                let (_, vmax) = extreme(p, &seg.duration, true, budget)?;
                let (_, vmin) = extreme(p, &seg.duration, false, budget)?;
                // The worst value: the largest |value| on the segment, compared exactly.
                prerefine(&vmax, budget)?;
                prerefine(&vmin, budget)?;
                let (amax, amin) = (abs_real(&vmax, budget)?, abs_real(&vmin, budget)?);
                let larger = if amax.cmp_budgeted(&amin, budget)? == std::cmp::Ordering::Less { amin } else { amax };
                let worst_abs = Some(ExactValue::of(&larger));
                let var = problem.variables[axis];
                let name = format!("{field}[{axis}]");
                let (lo_s, hi_s) = (lo.to_string(), hi.to_string());
                let (maxs, mins) = (show(&vmax), show(&vmin));
                let what = move |first: &Real| {
                    format!(
                        "segment {i}: {} on axis {var} leaves [{lo_s}, {hi_s}] from t = {} (~{}); on this segment it ranges over [{}, {}]",
                        deriv_name(j), first, first.to_decimal(6), mins, maxs
                    )
                };
                cx.forall(i, seg, &start_time, &phi, name, &what, worst_abs)?;
            }
        }
        // Step 4: the workspace and the obstacles, for every time.
        let mut shared = Along::new(&problem.variables, &seg.position, t, budget)?;
        if let Some(w) = &problem.workspace {
            let phi = shared.region(&w.formula, budget)?;
            let src = w.source.clone();
            cx.forall(i, seg, &start_time, &phi, "workspace".into(), &|first: &Real| {
                format!("segment {i}: leaves the workspace ({src}) at t = {first} (~{})", first.to_decimal(6))
            }, None)?;
        }
        for (oi, ob) in problem.obstacles.iter().enumerate() {
            let inside = shared.region(&ob.formula, budget)?;
            let phi = Formula::Not(Box::new(inside));
            let (name, src) = (ob.name.clone(), ob.source.clone());
            cx.forall(i, seg, &start_time, &phi, format!("obstacles[{oi}] \"{}\"", ob.name), &|first: &Real| {
                format!("segment {i}: first contact with obstacle \"{name}\" ({src}) at t = {first} (~{})", first.to_decimal(6))
            }, None)?;
            if let Some(u) = along_single_atom(ob, &phi, budget)? {
                along_polys[oi].push((i, u));
            }
        }
        // Step 5: the velocity sign pattern.
        patterns.push(pattern(&seg.derivative(1), &seg.duration, budget)?);
        if let Some(claimed) = &seg.claimed_pattern {
            let ok = *claimed == patterns[i];
            cx.check(i, "pattern".into(), ok);
            if !ok {
                cx.violations.push(Violation {
                    segment: i, constraint: format!("trajectory.segments[{i}].pattern"),
                    message: format!("segment {i} is labelled \"{claimed}\", but its velocity pattern is \"{}\"", patterns[i]),
                    time: None, global_time: None, position: None, worst: None,
                });
            }
        }
        start_time += &seg.duration;
    }
    let _ = &cx.problem;
    let mut nearest = Vec::new();
    for (ob, polys) in problem.obstacles.iter().zip(&along_polys) {
        if let Some(a) = approach(ob, &traj.segments, polys, budget)? {
            nearest.push(a);
        }
    }
    Ok(Report {
        ok: cx.violations.is_empty(),
        violations: cx.violations,
        checks: cx.checks,
        patterns,
        nearest_approach: nearest,
        method: "exact: one-variable decisions by real root isolation and exact sign evaluation".into(),
    })
}

/// An exact value for a message: the rational itself, or `~` and its decimal.
fn show(v: &Real) -> String {
    match v.as_rat() {
        Some(q) => q.to_string(),
        None => format!("~{}", v.to_decimal(DIGITS)),
    }
}

/// A single-atom region's polynomial along one segment, in the segment's time, from the
/// check's formula `not (p(position(t)) rel 0)` (`None` for other regions).
fn along_single_atom(ob: &Region, not_inside: &Formula, budget: &Budget) -> Result<Option<UPoly>> {
    let (Formula::Atom(_), Formula::Not(inside)) = (&ob.formula, not_inside) else { return Ok(None) };
    let Formula::Atom(along_atom) = inside.as_ref() else { return Ok(None) };
    Ok(along_atom.poly.to_upoly_budgeted(time_var(), "verification", budget)?)
}

/// The nearest approach of a single-atom obstacle over all segments: the smallest value of its
/// polynomial along the trajectory (the largest for `p >= 0`-style regions, where the robot
/// stays at `p < 0`), exact, at the first segment and time it is reached. Every segment's
/// candidates (ends and critical points) are pooled and [`pick_extreme`] evaluates exactly only
/// those whose enclosure can still be the extreme, so the far segments cost an enclosure each.
fn approach(ob: &Region, segs: &[Segment], polys: &[(usize, UPoly)], budget: &Budget) -> Result<Option<Approach>> {
    let Formula::Atom(a) = &ob.formula else { return Ok(None) };
    if polys.is_empty() {
        return Ok(None);
    }
    let max = matches!(a.rel, Rel::Ge | Rel::Gt);
    // Certified f64 bounds first: each segment's range (Bernstein enclosure) and a value the
    // extreme surely reaches (its polynomial at t = 0, or an enclosure's far end at t = T).
    // A segment whose whole range lies strictly beyond that value cannot hold the extreme and
    // gets no exact work; on a long trajectory that is most of them.
    let mut ranges: Vec<Option<crate::arith::FIv>> = Vec::with_capacity(polys.len());
    let mut reached: Option<f64> = None;
    for (i, u) in polys {
        let duration = &segs[*i].duration;
        // The range and the value at T: two enclosures.
        budget.charge_words("verification", 2 * crate::roots::bernstein::range_enclosure_words(u, &Rat::zero(), duration))?;
        ranges.push(crate::roots::bernstein::range_enclosure(u, &Rat::zero(), duration));
        let at0 = u.coeffs().first().cloned().unwrap_or_else(Rat::zero);
        let end0 = if max { crate::arith::rat_down(&at0) } else { crate::arith::rat_up(&at0) };
        let end1 = crate::arith::FIv::of_rat(duration).map(|tt| crate::roots::bernstein::value_enclosure(u, tt)).filter(|v| v.is_finite()).map(|v| if max { v.lo } else { v.hi });
        for v in [end0, end1].into_iter().flatten() {
            reached = Some(match reached {
                None => v,
                Some(r) => if max { r.max(v) } else { r.min(v) },
            });
        }
    }
    let mut cands = Vec::new();
    for ((i, u), range) in polys.iter().zip(&ranges) {
        if let (Some(r), Some(v)) = (range, reached) {
            if (max && r.hi < v) || (!max && r.lo > v) {
                continue;
            }
        }
        let duration = &segs[*i].duration;
        for at in extreme_points(u, duration, budget)? {
            cands.push(Candidate::new(u, at, duration, budget)?);
        }
    }
    // The segment is the one whose polynomial the chosen candidate borrows.
    let (best, value) = pick_extreme(cands, max, budget)?;
    let i = polys.iter().find(|(_, u)| std::ptr::eq(u, best.p)).map(|(i, _)| *i).expect("the candidate's polynomial is one of polys");
    prerefine(&best.at, budget)?;
    prerefine(&value, budget)?;
    Ok(Some(Approach { obstacle: ob.name.clone(), polynomial: a.poly.to_string(), segment: i, time: ExactValue::of(&best.at), value: ExactValue::of(&value) }))
}

/// The velocity sign pattern of one segment: per axis `+` (v >= 0 throughout), `-` (v <= 0),
/// `0` (identically zero) or `~` (changes sign).
pub fn pattern(velocity: &[UPoly], duration: &Rat, budget: &Budget) -> Result<String> {
    let t = time_var();
    let iv = Interval::new(Bound::Closed(Real::from_rat(Rat::zero())), Bound::Closed(Real::from_rat(duration.clone())));
    let mut s = String::new();
    for v in velocity {
        if v.is_zero() {
            s.push('0');
            continue;
        }
        let mv = MPoly::from_upoly(v, t);
        let nonneg = decide_interval(Quantifier::Forall, t, &Formula::Atom(Atom { poly: mv.clone(), rel: Rel::Ge }), &iv, budget)?.holds;
        let nonpos = decide_interval(Quantifier::Forall, t, &Formula::Atom(Atom { poly: mv, rel: Rel::Le }), &iv, budget)?.holds;
        s.push(match (nonneg, nonpos) {
            (true, true) => '0',
            (true, false) => '+',
            (false, true) => '-',
            (false, false) => '~',
        });
    }
    Ok(s)
}
