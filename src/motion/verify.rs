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
use crate::poly::{MPoly, UPoly, Var};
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
    let subs: Vec<MPoly> = position.iter().map(|p| MPoly::from_upoly(p, t)).collect();
    let mut failed = None;
    let f = region.map_atoms(&mut |a: &Atom| {
        if failed.is_some() {
            return Formula::Atom(a.clone());
        }
        match a.poly.subst_all_budgeted(vars.iter().copied().zip(&subs), "substitution", budget) {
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

/// The extreme (max if `max`) of `p` on `[0, t]`: where it is reached and the value, both
/// exact; candidates (the ends and the critical points inside) are compared as exact reals.
///
/// # Errors
/// [`Error::Budget`].
pub fn extreme(p: &UPoly, t: &Rat, max: bool, budget: &Budget) -> Result<(Real, Real)> {
    use std::cmp::Ordering;
    let mut cands: Vec<Real> = vec![Real::from_rat(Rat::zero()), Real::from_rat(t.clone())];
    let dp = p.derivative();
    if !dp.is_zero() {
        for (r, _) in Real::roots_of(&dp, budget)? {
            if r.cmp_rat_budgeted(&Rat::zero(), budget)?.is_gt() && r.cmp_rat_budgeted(t, budget)?.is_lt() {
                cands.push(r);
            }
        }
    }
    let mut best: Option<(Real, Real)> = None;
    for c in cands {
        let v = value_at(p, &c, budget)?;
        let better = match &best {
            None => true,
            Some((_, bv)) => v.cmp_budgeted(bv, budget)? == if max { Ordering::Greater } else { Ordering::Less },
        };
        if better {
            best = Some((c, v));
        }
    }
    Ok(best.expect("two candidates at least"))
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
    let mut nearest: Vec<Option<Approach>> = vec![None; problem.obstacles.len()];
    // The exact value of each nearest approach, and whether larger is nearer.
    let mut nearest_value: Vec<Option<(Real, bool)>> = vec![None; problem.obstacles.len()];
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
                    cx.violations.push(Violation {
                        segment: i,
                        constraint: name,
                        message: format!(
                            "segment {i}: {} at t = {time} is {}, but {} requires {}",
                            deriv_name(j), fmt_vec(&got), if problem.shares(si, j) { format!("continuity with segment {}", i + 1) } else { problem.state_field(si) }, fmt_vec(want)
                        ),
                        time: Some(ExactValue::rat(time)),
                        global_time: Some(ExactValue::rat(&(&start_time + time))),
                        position: Some(seg.position.iter().map(|p| p.eval(time).to_string()).collect()),
                        worst: None,
                    });
                }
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
                cx.violations.push(Violation {
                    segment: i, constraint: "initial_acceleration".into(),
                    message: format!("segment {i}: acceleration at t = 0 is {}, but initial_acceleration is \"zero\"", fmt_vec(&acc0)),
                    time: Some(ExactValue::rat(&zero)), global_time: Some(ExactValue::rat(&start_time)),
                    position: Some(seg.position.iter().map(|p| p.eval(&zero).to_string()).collect()), worst: None,
                });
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
        if let Some(w) = &problem.workspace {
            let phi = along(&w.formula, &problem.variables, &seg.position, t, budget)?;
            let src = w.source.clone();
            cx.forall(i, seg, &start_time, &phi, "workspace".into(), &|first: &Real| {
                format!("segment {i}: leaves the workspace ({src}) at t = {first} (~{})", first.to_decimal(6))
            }, None)?;
        }
        for (oi, ob) in problem.obstacles.iter().enumerate() {
            let inside = along(&ob.formula, &problem.variables, &seg.position, t, budget)?;
            let phi = Formula::Not(Box::new(inside));
            let (name, src) = (ob.name.clone(), ob.source.clone());
            cx.forall(i, seg, &start_time, &phi, format!("obstacles[{oi}] \"{}\"", ob.name), &|first: &Real| {
                format!("segment {i}: first contact with obstacle \"{name}\" ({src}) at t = {first} (~{})", first.to_decimal(6))
            }, None)?;
            if let Some((a, v)) = approach(ob, &problem.variables, seg, i, budget)? {
                // The nearest approach over all segments: compared as exact reals (the max for
                // `p >= 0`-style regions, see `approach`).
                let replace = match &nearest_value[oi] {
                    None => true,
                    Some((b, max)) => v.cmp_budgeted(b, budget)? == if *max { std::cmp::Ordering::Greater } else { std::cmp::Ordering::Less },
                };
                if replace {
                    nearest[oi] = Some(a);
                    nearest_value[oi] = Some((v, matches!(ob.formula, Formula::Atom(ref at) if matches!(at.rel, Rel::Ge | Rel::Gt))));
                }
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
    Ok(Report {
        ok: cx.violations.is_empty(),
        violations: cx.violations,
        checks: cx.checks,
        patterns,
        nearest_approach: nearest.into_iter().flatten().collect(),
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

/// The minimum of a single-atom region's polynomial along one segment.
fn approach(ob: &Region, vars: &[Var], seg: &Segment, i: usize, budget: &Budget) -> Result<Option<(Approach, Real)>> {
    let Formula::Atom(a) = &ob.formula else { return Ok(None) };
    let t = time_var();
    let Formula::Atom(along_atom) = along(&ob.formula, vars, &seg.position, t, budget)? else { return Ok(None) };
    let Some(u) = along_atom.poly.to_upoly_budgeted(t, "verification", budget)? else { return Ok(None) };
    // For `p >= 0`-style regions the robot stays where p < 0: the interesting extreme is the max.
    let max = matches!(a.rel, Rel::Ge | Rel::Gt);
    let (time, value) = extreme(&u, &seg.duration, max, budget)?;
    prerefine(&time, budget)?;
    prerefine(&value, budget)?;
    let approach = Approach { obstacle: ob.name.clone(), polynomial: a.poly.to_string(), segment: i, time: ExactValue::of(&time), value: ExactValue::of(&value) };
    Ok(Some((approach, value)))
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
