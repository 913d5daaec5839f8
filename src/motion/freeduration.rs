//! The refinement over times for a segment whose family depends on a free duration (non-zero
//! boundary velocities, no fixed duration), issue 12.
//!
//! For a chain of two integrators the duration becomes one more unknown without leaving linear
//! algebra: write the input `u(t) = sum_j c_j t^j` through scaled coefficients
//! `c'_j = c_j T^(j+2)`. At the fraction `s = t/T` of the segment
//!
//! `x(sT) = x0 + v0 s T + sum_j c'_j s^(j+2) / ((j+1)(j+2))`,
//!
//! and the boundary conditions `x(T) = x1`, `T v(T) = T v1` and `a(0) = 0` (`c'_0 = 0`) are
//! linear in `(c', T)`. Their exact solution is an affine set in the parameters `z`, and the
//! position at a fixed fraction is affine in `z` too. So for a finite set `S` of fractions
//!
//! `ex z: T(z) > 0 and and_{s in S} (outside every obstacle and inside the workspace at x(z, s))`
//!
//! is a polynomial sentence for the QE engine. False is a proof for every duration at once (the
//! bounds are left out: a relaxation); true gives a candidate, certified exactly at its duration
//! `T(z)`, whose deepest violation joins `S`.
//!
//! Budget stage: "curved refinement".

use super::curved::{deepest_violation, first_violation, fmt_times, simple_rational, substitute, Clearance, CurvedReport, Outcome, WholeSegmentReport};
use super::wholesegment::{self, Decided};
use super::linear;
use super::model::{InitialAcceleration, Problem, State};
use super::plan::{bounds_hold_t, path_failure};
use super::segment as sg;
use super::trajectory::Segment;
use crate::arith::{Rat, Rel};
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::{Atom, Formula};
use crate::poly::{MPoly, UPoly, Var};
use crate::qe::{eliminate, QeOptions};

/// Rounds of refinement.
const ROUNDS: usize = 8;
/// Steps one QE call may use (charged to the plan's budget afterwards).
const QE_STEPS: u64 = 1_000_000;

/// Which boundary quantities of the segment are unknowns besides the scaled coefficients and
/// the duration: shared waypoint velocities (continuity) at either end, through `w = v T` (so
/// the equations stay linear), and whether the duration is fixed.
#[derive(Debug, Clone, Default)]
pub(crate) struct Freedom {
    pub free_from: bool,
    pub free_to: bool,
    pub fixed_t: Option<Rat>,
}

/// The joint affine family in `(c'_{axis, j}, T[, w0_axis][, w1_axis])`.
struct Joint {
    set: linear::Affine,
    /// Unknowns per axis (`r + 1`); `T` follows the coefficients.
    per_axis: usize,
    dim: usize,
    x0: Vec<Rat>,
    v0: Vec<Rat>,
    v1: Vec<Rat>,
    freedom: Freedom,
}

impl Joint {
    fn t_index(&self) -> usize {
        self.dim * self.per_axis
    }
    fn w0_index(&self, axis: usize) -> Option<usize> {
        self.freedom.free_from.then(|| self.t_index() + 1 + axis)
    }
    fn w1_index(&self, axis: usize) -> Option<usize> {
        self.freedom.free_to.then(|| self.t_index() + 1 + if self.freedom.free_from { self.dim } else { 0 } + axis)
    }

    fn new(p: &Problem, from: &State, to: &State, freedom: Freedom) -> Option<Joint> {
        let (dim, r) = (p.dimension, p.input_degree);
        let per_axis = r + 1;
        let n = dim * per_axis + 1 + dim * (usize::from(freedom.free_from) + usize::from(freedom.free_to));
        let mut j = Joint { set: linear::Affine { particular: Vec::new(), directions: Vec::new() }, per_axis, dim, x0: from.derivs[0].clone(), v0: from.derivs[1].clone(), v1: to.derivs[1].clone(), freedom };
        let ti = j.t_index();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for axis in 0..dim {
            let (x0, x1) = (&from.derivs[0][axis], &to.derivs[0][axis]);
            let mut pos = vec![Rat::zero(); n];
            let mut vel = vec![Rat::zero(); n];
            for jj in 0..per_axis {
                pos[axis * per_axis + jj] = Rat::frac(1, ((jj + 1) * (jj + 2)) as i64);
                vel[axis * per_axis + jj] = Rat::frac(1, (jj + 1) as i64);
            }
            // v0 T (or w0) in both rows; - v1 T (or - w1) in the velocity row.
            match j.w0_index(axis) {
                Some(w) => {
                    pos[w] = Rat::one();
                    vel[w] = Rat::one();
                }
                None => {
                    pos[ti] = &pos[ti] + &j.v0[axis];
                    vel[ti] = &vel[ti] + &j.v0[axis];
                }
            }
            match j.w1_index(axis) {
                Some(w) => vel[w] = -Rat::one(),
                None => vel[ti] = &vel[ti] - &j.v1[axis],
            }
            a.push(pos);
            b.push(x1 - x0);
            a.push(vel);
            b.push(Rat::zero());
            if p.initial_acceleration == InitialAcceleration::Zero {
                let mut row = vec![Rat::zero(); n];
                row[axis * per_axis] = Rat::one();
                a.push(row);
                b.push(Rat::zero());
            }
            // The input's given values at the ends (acceleration continuity, two integrators):
            // T^2 u(0) = c'_0 and T^2 u(T) = sum_j c'_j; the caller admits only values that keep
            // these linear (zero, or a fixed duration).
            for (at_end, state) in [(false, from), (true, to)] {
                if let Some(u) = state.derivs.get(2) {
                    let mut row = vec![Rat::zero(); n];
                    for jj in 0..per_axis {
                        if at_end || jj == 0 {
                            row[axis * per_axis + jj] = Rat::one();
                        }
                    }
                    let rhs = match &j.freedom.fixed_t {
                        Some(t) => &u[axis] * &(t * t),
                        None => {
                            debug_assert!(u[axis].is_zero(), "invariant: non-zero input values need a fixed duration here");
                            Rat::zero()
                        }
                    };
                    a.push(row);
                    b.push(rhs);
                }
            }
        }
        if let Some(t) = &j.freedom.fixed_t {
            let mut row = vec![Rat::zero(); n];
            row[ti] = Rat::one();
            a.push(row);
            b.push(t.clone());
        }
        j.set = linear::solve(&a, &b, n)?;
        Some(j)
    }

    fn params(&self) -> usize {
        self.set.directions.len()
    }

    /// Unknown `i` as a polynomial in the parameters.
    fn unknown(&self, i: usize, zs: &[Var]) -> MPoly {
        let mut q = MPoly::constant(self.set.particular[i].clone());
        for (d, z) in self.set.directions.iter().zip(zs) {
            if !d[i].is_zero() {
                q = &q + &MPoly::var(*z).scale(&d[i]);
            }
        }
        q
    }

    fn duration(&self, zs: &[Var]) -> MPoly {
        self.unknown(self.t_index(), zs)
    }

    /// `v0 T` of one axis (the unknown `w0` when the start velocity is shared).
    fn start_term(&self, axis: usize, zs: &[Var]) -> MPoly {
        match self.w0_index(axis) {
            Some(w) => self.unknown(w, zs),
            None => self.duration(zs).scale(&self.v0[axis]),
        }
    }

    /// The position of each axis at the fraction `s`, in the parameters.
    fn positions_at(&self, s: &Rat, zs: &[Var]) -> Vec<MPoly> {
        (0..self.dim)
            .map(|axis| {
                let mut x = &MPoly::constant(self.x0[axis].clone()) + &self.start_term(axis, zs).scale(s);
                for j in 0..self.per_axis {
                    let k = &s.pow_u(j as u32 + 2) * &Rat::frac(1, ((j + 1) * (j + 2)) as i64);
                    x = &x + &self.unknown(axis * self.per_axis + j, zs).scale(&k);
                }
                x
            })
            .collect()
    }

    /// The velocity and acceleration bounds at the fraction `s`, multiplied out by the positive
    /// `T` and `T^2`: `lo T <= T v(sT) = v0 T + sum_j c'_j s^(j+1) / (j+1) <= hi T` and
    /// `lo T^2 <= T^2 a(sT) = sum_j c'_j s^j <= hi T^2` (polynomial in the parameters).
    fn bounds_at(&self, p: &Problem, s: &Rat, zs: &[Var]) -> Vec<Formula> {
        let t = self.duration(zs);
        let t2 = &t * &t;
        let mut out = Vec::new();
        for axis in 0..self.dim {
            let mut tv = self.start_term(axis, zs);
            let mut t2a = MPoly::zero();
            for j in 0..self.per_axis {
                let c = self.unknown(axis * self.per_axis + j, zs);
                tv = &tv + &c.scale(&(&s.pow_u(j as u32 + 1) * &Rat::frac(1, (j + 1) as i64)));
                t2a = &t2a + &c.scale(&s.pow_u(j as u32));
            }
            for (b, g, scale) in [(&p.velocity_bounds[axis], &tv, &t), (&p.acceleration_bounds[axis], &t2a, &t2)] {
                let Some((lo, hi)) = b else { continue };
                out.push(Formula::Atom(Atom { poly: g - &scale.scale(hi), rel: Rel::Le }));
                out.push(Formula::Atom(Atom { poly: g - &scale.scale(lo), rel: Rel::Ge }));
            }
        }
        out
    }

    /// The duration, the input coefficients `c_j = c'_j / T^(j+2)` per axis and the start
    /// velocity per axis at rational parameters; `None` unless the duration is positive.
    fn member(&self, z: &[Rat]) -> Option<(Rat, Vec<Vec<Rat>>, Vec<Rat>)> {
        let u = sg::affine_point(&self.set, z);
        let t = u.get(self.t_index())?.clone();
        if !t.is_positive() {
            return None;
        }
        let inv = t.recip().expect("T > 0");
        let inputs = (0..self.dim)
            .map(|axis| (0..self.per_axis).map(|j| &u[axis * self.per_axis + j] * &t.pow_u(j as u32 + 2).recip().expect("T > 0")).collect())
            .collect();
        let v0 = (0..self.dim).map(|axis| self.w0_index(axis).map_or_else(|| self.v0[axis].clone(), |w| &u[w] * &inv)).collect();
        Some((t, inputs, v0))
    }
}

/// The refinement of the module header; `report` carries what the search reached before.
///
/// # Errors
/// Budget errors naming the stage ("curved refinement", ...).
pub(crate) fn refine(p: &Problem, from: &State, to: &State, cl: &Clearance, report: CurvedReport, budget: &Budget) -> Result<Outcome> {
    refine_with(p, from, to, cl, report, Freedom::default(), budget)
}

/// [`refine`] with shared waypoint velocities and a fixed duration as `freedom` says. With a
/// shared end the family is a relaxation of the coupled problem (the neighbour's constraints
/// are dropped): false still proves the coupled problem infeasible, and a candidate that passes
/// proves nothing (its end velocities need not suit the neighbours), so it stops the refinement.
pub(crate) fn refine_with(p: &Problem, from: &State, to: &State, cl: &Clearance, mut report: CurvedReport, freedom: Freedom, budget: &Budget) -> Result<Outcome> {
    let coupled = freedom.free_from || freedom.free_to;
    let fixed = freedom.fixed_t.clone();
    report.times_are_fractions = true;
    if p.integrators != 2 {
        // No refinement over fractions (its equations are built for two integrators); the
        // whole-segment sentence is linear in the scaled coordinates when the boundary
        // accelerations (and higher derivatives) are zero.
        let reached = format!(
            "the family's shape depends on its free duration; {} rounded candidate(s) were certified exactly and none passed; the refinement over fractions with the duration as an unknown is built for chains of two integrators only (not for {})",
            report.candidates, p.integrators
        );
        if coupled {
            return Ok(Outcome::Unknown { reason: format!("unknown: {reached}; this is not a proof of infeasibility"), report });
        }
        return whole_segment(p, from, to, fixed.as_ref(), &reached, report, budget);
    }
    let given_input = |st: &State| st.derivs.get(2).is_some_and(|u| u.iter().any(|x| !x.is_zero()));
    if fixed.is_none() && (given_input(from) || given_input(to)) {
        // T^2 u at a given non-zero input value is not linear in (c', T).
        let reached = format!(
            "the family's shape depends on its free duration; {} rounded candidate(s) were certified exactly and none passed; the refinement over fractions with the duration as an unknown needs the input's given end values (the shared waypoint accelerations) to be 0, as T^2 u(0) and T^2 u(T) are otherwise not linear in the scaled coefficients and T",
            report.candidates
        );
        return whole_segment(p, from, to, None, &reached, report, budget);
    }
    let Some(joint) = Joint::new(p, from, to, freedom) else {
        let reason = "the boundary equations, with the duration as an unknown, have no solution: no input of this degree joins the two states for any duration".to_string();
        return Ok(Outcome::Infeasible { reason, report });
    };
    let n = joint.params();
    let zs: Vec<Var> = (0..n).map(|i| Var::new(&format!("c_{i}"))).collect();
    let mut times = vec![Rat::frac(1, 2)];
    let unit = "fractions s = t/T of the segment";
    let has_bounds = p.velocity_bounds.iter().chain(&p.acceleration_bounds).any(|b| b.is_some());
    // The candidates' durations, for the reason when the refinement does not close.
    let mut durations: Vec<Rat> = Vec::new();
    for round in 0..ROUNDS {
        report.rounds = round + 1;
        report.times = times.clone();
        let mut parts = vec![Formula::Atom(Atom { poly: joint.duration(&zs), rel: Rel::Gt })];
        for s in &times {
            let xs = joint.positions_at(s, &zs);
            for ob in &p.obstacles {
                parts.push(Formula::Not(Box::new(substitute(&ob.formula, &p.variables, &xs))));
            }
            if let Some(w) = &p.workspace {
                parts.push(substitute(&w.formula, &p.variables, &xs));
            }
            parts.extend(joint.bounds_at(p, s, &zs));
        }
        let body = Formula::And(parts);
        let sentence = if n == 0 { body } else { Formula::Exists(zs.clone(), Box::new(body)) };
        let sub = Budget::new(QE_STEPS.min(budget.remaining()));
        let out = eliminate(&sentence, &QeOptions::default(), &sub);
        budget.spend("curved refinement", if out.is_err() { sub.limit().max(1) } else { sub.spent().max(1) })?;
        let out = match out {
            Ok(o) => o,
            Err(Error::Budget(_)) | Err(Error::Unsupported { .. }) => {
                let why = match out { Err(Error::Budget(b)) => format!("ran out of its share of the budget ({b})"), Err(e) => format!("is not handled yet ({e})"), Ok(_) => unreachable!() };
                let reason = format!(
                    "unknown: {} rounded candidate(s) were certified exactly and none passed; the refinement's sentence with the duration as an unknown over {} time(s) {} ({unit} {}); this is not a proof of infeasibility",
                    report.candidates, times.len(), why, fmt_times(&times)
                );
                return Ok(Outcome::Unknown { reason, report });
            }
            Err(e) => return Err(e),
        };
        report.refinement_method = Some(out.method.clone());
        if out.result == Formula::False {
            let reason = format!(
                "every path of this family meets {}{} at some time in {{{}}} ({unit}), {}: the sentence 'ex duration T > 0{} and free coefficients: the path avoids every obstacle{}{} at each of these fractions of T' is false (decided exactly by {}{}); {} rounded candidate(s) were certified before",
                p.obstacles_phrase(),
                if p.workspace.is_some() { " or leaves the workspace" } else { "" },
                fmt_times(&times),
                match (&fixed, coupled) {
                    (Some(t), false) => format!("at its fixed duration {t}"),
                    (Some(t), true) => format!("at its fixed duration {t} and whatever its shared waypoint velocities"),
                    (None, false) => "whatever its duration".to_string(),
                    (None, true) => "whatever its duration and its shared waypoint velocities".to_string(),
                },
                if coupled { ", shared waypoint velocities" } else { "" },
                if p.workspace.is_some() { " and stays in the workspace" } else { "" },
                if has_bounds { " within the bounds" } else { "" },
                out.method,
                if fixed.is_some() { "" } else { "; the duration is an unknown through the scaled coefficients c_j T^(j+2), so this covers every duration" },
                report.candidates
            );
            return Ok(Outcome::Infeasible { reason, report });
        }
        let Some(point) = out.point.filter(|pt| pt.len() == n) else { break };
        let z: Vec<Rat> = point.iter().map(|(_, r)| simple_rational(r)).collect();
        let Some((t, inputs, v0)) = joint.member(&z) else { break };
        report.candidates += 1;
        durations.push(t.clone());
        let positions: Vec<UPoly> = (0..p.dimension).map(|a| sg::position_from_input(2, &inputs[a], &[joint.x0[a].clone(), v0[a].clone()])).collect();
        let collision = path_failure(p, &positions, &t, budget)?;
        if collision.is_none() && coupled {
            // A member of the relaxation clears the obstacles: nothing more to learn here.
            break;
        }
        if collision.is_none() {
            let seg = Segment { duration: t.clone(), position: positions.clone(), claimed_pattern: None, claimed_velocity: None, claimed_input: None };
            if bounds_hold_t(p, &seg, budget)? {
                report.witness = Some(inputs);
                return Ok(Outcome::Feasible {
                    duration: t,
                    duration_choice: "the duration of the refinement's witness (the duration an unknown of the sentence), certified exactly".into(),
                    min_duration: None,
                    position: positions,
                    report,
                });
            }
            // Clear of every obstacle but outside the bounds: the time set cannot say more yet.
            break;
        }
        let local = match deepest_violation(p, cl, &positions, &t, budget)? {
            Some(x) => Some(x),
            None => first_violation(p, &positions, &t, budget)?,
        };
        let Some(local) = local else { break };
        let s = &local * &t.recip().expect("T > 0");
        if times.contains(&s) {
            break;
        }
        times.push(s);
        times.sort();
    }
    // Witnesses whose durations keep growing while their violations move towards the start
    // escape every finite set of fractions: say so.
    let growing = durations.len() >= 3 && durations.windows(2).filter(|w| w[1] > w[0]).count() * 2 > durations.len();
    let reached = format!(
        "{} rounded candidate(s) were certified exactly and none passed; the refinement with the duration as an unknown reached |S| = {} time(s) ({unit} {}) in {} round(s) without a proof either way (the candidates' durations: {}{})",
        report.candidates,
        times.len(),
        fmt_times(&times),
        report.rounds,
        fmt_times(&durations),
        if growing { "; they grow while the violations move towards the start, which no finite set of fractions excludes" } else { "" }
    );
    report.times = times;
    // The complete fallback: the sentence over every time of the segment, decided by CAD. The
    // coupled relaxation (shared velocities) keeps its time-set certificates only.
    if coupled {
        return Ok(Outcome::Unknown { reason: format!("unknown: {reached}; this is not a proof of infeasibility"), report });
    }
    whole_segment(p, from, to, fixed.as_ref(), &reached, report, budget)
}

/// The complete fallback (module [`super::wholesegment`]): the sentence over every time of the
/// segment, decided by CAD under its share; `reached` says what the refinement reached. Also the
/// fallback of a fixed duration's and a rest-to-rest family's refinement ([`super::curved`]).
pub(crate) fn whole_segment(p: &Problem, from: &State, to: &State, fixed: Option<&Rat>, reached: &str, mut report: CurvedReport, budget: &Budget) -> Result<Outcome> {
    let scaled = fixed.is_none() && sg::is_scalable(from, to);
    match wholesegment::decide(p, from, to, fixed, &wholesegment::Shared::default(), budget)? {
        Decided::Infeasible { sentence, method, with_bounds } => {
            let has_bounds = with_bounds && p.velocity_bounds.iter().chain(&p.acceleration_bounds).any(|b| b.is_some());
            let reason = format!(
                "every path of this family meets {}{}{} at some time of the segment, {}: the whole-segment sentence 'ex {}free coefficients: for every fraction s in [0, 1] the path avoids every obstacle{}{}' is false (decided exactly by {method}; with the scaled coefficients c_j T^(j+{k}) and s = t/T its degrees stay low{}); before it: {reached}",
                p.obstacles_phrase(),
                if p.workspace.is_some() { " or leaves the workspace" } else { "" },
                if has_bounds { " or breaks a bound" } else { "" },
                if fixed.is_some() { "at its fixed duration" } else { "whatever its duration" },
                if fixed.is_some() || scaled { "" } else { "duration T > 0 and " },
                if p.workspace.is_some() { " and stays in the workspace" } else { "" },
                if has_bounds { " within the bounds" } else { "" },
                if scaled { "; the segment is rest to rest, so the time change t = T s carries every duration's family to the one at T = 1, and the bounds, which a long enough duration keeps, are left out" } else { "" },
                k = p.integrators,
            );
            report.whole_segment = Some(WholeSegmentReport { sentence, method });
            Ok(Outcome::Infeasible { reason, report })
        }
        Decided::NoMember { sentence } => {
            report.whole_segment = Some(WholeSegmentReport { sentence, method: "exact linear algebra over Q (the boundary equations are inconsistent)".into() });
            let reason = format!(
                "the boundary equations{} have no solution: no input of this degree joins the two states {} (they are linear in the scaled coefficients c_j T^(j+{}) and T, and inconsistent); before it: {reached}",
                if fixed.is_some() || scaled { "" } else { ", with the duration as an unknown," },
                if fixed.is_some() { "at its fixed duration" } else { "for any duration" },
                p.integrators
            );
            Ok(Outcome::Infeasible { reason, report })
        }
        Decided::Feasible { duration, inputs, positions, method, min_duration, duration_choice } => {
            report.witness = Some(inputs);
            report.candidates += 1;
            Ok(Outcome::Feasible {
                duration,
                duration_choice: match (duration_choice, fixed) {
                    (_, Some(_)) => format!("fixed by the problem; the path is the whole-segment sentence's witness (decided true by {method}), certified exactly"),
                    (Some(how), None) => format!("{how}; the path is the whole-segment sentence's witness at T = 1 (decided true by {method}), certified exactly"),
                    (None, None) => format!("the duration of the whole-segment sentence's witness (decided true by {method}), certified exactly"),
                },
                min_duration,
                position: positions,
                report,
            })
        }
        Decided::Open(why) => Ok(Outcome::Unknown {
            reason: format!("unknown: {reached}; the whole-segment sentence (every time of the segment, no finite time set) was not decided: {why}; this is not a proof of infeasibility"),
            report,
        }),
    }
}
