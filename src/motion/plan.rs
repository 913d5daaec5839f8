//! The planner: decide each segment (see [`super::segment`]), assemble the trajectory, certify
//! it with [`super::verify`], and explain infeasibility.
//!
//! In the spirit of Ruckig's input / output / trajectory split: the input is the validated
//! [`Problem`], the output a [`PlanOutput`] in exact values (the verdict, one [`PlannedSegment`]
//! per segment around its [`SegmentPlan`], the [`Infeasibility`], the certificate), and
//! [`PlanOutput::trajectory`] the [`Trajectory`] that [`verify::verify`] reads. The wire shape
//! (strings, field names) is `api`'s (`api::PlanReply`).

use super::model::{Problem, State};
use super::segment::{self as sg, MinDuration};
use super::trajectory::{Segment, Trajectory};
use super::verify::{self, position_at, Along};
use crate::algebraic::Real;
use crate::arith::{Interval, Rat};
use crate::budget::Budget;
use crate::error::Result;
use crate::logic::Formula;
use crate::poly::{UPoly, Var};
use crate::qe::{decide_interval, Quantifier};

/// Simple free-coefficient choices certified before the curved search ([`super::curved`]) runs.
const GRID_BEFORE_CURVED: usize = 16;

/// The verdict on one segment.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Feasible,
    Infeasible,
    Unknown,
}

impl Verdict {
    /// The wire word: `feasible`, `infeasible`, `unknown`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Verdict::Feasible => "feasible",
            Verdict::Infeasible => "infeasible",
            Verdict::Unknown => "unknown",
        }
    }
}

/// The first place a path fails, in normalised or local time.
#[derive(Debug, Clone)]
pub struct Failure {
    pub constraint: String,
    pub message: String,
    pub time: Option<Real>,
    pub position: Option<Vec<String>>,
}

/// One planned segment.
#[derive(Debug, Clone)]
pub struct SegmentPlan {
    pub index: usize,
    pub verdict: Verdict,
    pub reason: String,
    pub method: String,
    pub duration: Option<Rat>,
    pub duration_choice: Option<String>,
    pub min_duration: Option<MinDuration>,
    pub position: Option<Vec<UPoly>>,
    pub parameter_set: String,
    pub parameter_set_exact: bool,
    pub failure: Option<Failure>,
    /// Whether no duration can fix a failure (the path does not depend on the duration).
    pub duration_independent: bool,
    /// What the curved-family decision reached (when it ran), see [`super::curved`].
    pub curved: Option<super::curved::CurvedReport>,
    /// The exact feasible-parameter set of a family of one or two parameters
    /// ([`super::region`]), when the segment has one.
    pub parameter_region: Option<super::region::ParameterRegion>,
}

fn fmt_point(p: &[Rat]) -> String {
    let s: Vec<String> = p.iter().map(|x| x.to_string()).collect();
    format!("({})", s.join(", "))
}

/// Check the workspace and obstacles along `positions` (polynomials in local time) for
/// `t in [0, T]`; the first failure if any.
pub fn path_failure(p: &Problem, positions: &[UPoly], t_end: &Rat, budget: &Budget) -> Result<Option<Failure>> {
    let t = Var::new("t");
    let iv = Interval::closed(Real::from_rat(Rat::zero()), Real::from_rat(t_end.clone()));
    let mut best: Option<Failure> = None;
    let consider = |f: Failure, best: &mut Option<Failure>| {
        let earlier = match (&f.time, best.as_ref().and_then(|b| b.time.as_ref())) {
            (Some(a), Some(b)) => a.cmp_budgeted(b, budget)?.is_lt(),
            (_, None) => true,
            _ => false,
        };
        if best.is_none() || earlier {
            *best = Some(f);
        }
        Ok::<(), crate::budget::BudgetExceeded>(())
    };
    let mut shared = Along::new(&p.variables, positions, t, budget)?;
    if let Some(w) = &p.workspace {
        let phi = shared.region(&w.formula, budget)?;
        let d = decide_interval(Quantifier::Forall, t, &phi, &iv, budget)?;
        if !d.holds {
            let first = d.cell.and_then(|c| c.infimum()).unwrap_or_else(|| Real::from_rat(Rat::zero()));
            consider(Failure {
                constraint: "workspace".into(),
                message: format!("leaves the workspace ({})", w.source),
                position: Some(position_at(positions, &first, budget)?),
                time: Some(first),
            }, &mut best)?;
        }
    }
    for (i, ob) in p.obstacles.iter().enumerate() {
        budget.spend("obstacle check", 1)?;
        let phi = Formula::Not(Box::new(shared.region(&ob.formula, budget)?));
        let d = decide_interval(Quantifier::Forall, t, &phi, &iv, budget)?;
        if !d.holds {
            let first = d.cell.and_then(|c| c.infimum()).unwrap_or_else(|| Real::from_rat(Rat::zero()));
            consider(Failure {
                constraint: format!("obstacles[{i}] \"{}\"", ob.name),
                message: format!("meets obstacle \"{}\" ({})", ob.name, ob.source),
                position: Some(position_at(positions, &first, budget)?),
                time: Some(first),
            }, &mut best)?;
        }
    }
    Ok(best)
}

/// Plan one segment: its decision, then the exact parameter region of its family (when it has
/// one or two parameters), with the planned member as the witness. A segment chosen by
/// `family_parameters` is planned with that member only.
///
/// # Errors
/// Budget errors naming the stage; [`crate::Error::Invalid`] naming `family_parameters[i]` when
/// the chosen values do not fit the segment's family.
pub fn plan_segment(p: &Problem, index: usize, from: &State, to: &State, budget: &Budget) -> Result<SegmentPlan> {
    if let Some((entry, choice)) = p.family_parameters.iter().enumerate().find(|(_, c)| c.segment == index) {
        return plan_chosen(p, index, entry, &choice.values, from, to, budget);
    }
    let mut out = decide_segment(p, index, from, to, budget)?;
    let planned = match (&out.verdict, &out.position, &out.duration) {
        (Verdict::Feasible, Some(pos), Some(t)) => Some((pos.as_slice(), t)),
        _ => None,
    };
    out.parameter_region = super::region::region(p, index, from, to, planned, budget)?;
    Ok(out)
}

fn empty_plan(p: &Problem, index: usize, from: &State, to: &State) -> SegmentPlan {
    SegmentPlan {
        index,
        verdict: Verdict::Unknown,
        reason: String::new(),
        method: String::new(),
        duration: None,
        duration_choice: None,
        min_duration: None,
        position: None,
        parameter_set: sg::boundary_formula(p, from, to).to_string(),
        parameter_set_exact: false,
        failure: None,
        duration_independent: false,
        curved: None,
        parameter_region: None,
    }
}

/// The segment planned with the family member chosen by `family_parameters[entry]`.
fn plan_chosen(p: &Problem, index: usize, entry: usize, values: &[Rat], from: &State, to: &State, budget: &Budget) -> Result<SegmentPlan> {
    use super::region::{chosen_member, Chosen};
    let mut out = empty_plan(p, index, from, to);
    out.method = "the family member chosen by family_parameters, certified by the exact one-variable decision".into();
    match chosen_member(p, index, entry, values, from, to, budget)? {
        Chosen::Feasible(t, how, md, pos) => {
            out.verdict = Verdict::Feasible;
            out.reason = "the chosen family member avoids every obstacle and stays in the workspace for all times, within the bounds (certified exactly)".into();
            out.duration = Some(t);
            out.duration_choice = Some(how);
            out.min_duration = md;
            out.position = Some(pos);
        }
        Chosen::Fails(reason, failure) => {
            out.verdict = Verdict::Infeasible;
            out.reason = reason;
            out.failure = failure;
        }
    }
    let mut region = super::region::region(p, index, from, to, None, budget)?;
    if let Some(r) = region.as_mut() {
        r.set_witness(values.to_vec());
    }
    out.parameter_region = region;
    Ok(out)
}

fn decide_segment(p: &Problem, index: usize, from: &State, to: &State, budget: &Budget) -> Result<SegmentPlan> {
    let fixed = p.durations[index].clone();
    let boundary = sg::boundary_formula(p, from, to);
    let mut out = SegmentPlan {
        index,
        verdict: Verdict::Unknown,
        reason: String::new(),
        method: String::new(),
        duration: None,
        duration_choice: None,
        min_duration: None,
        position: None,
        parameter_set: boundary.to_string(),
        parameter_set_exact: false,
        failure: None,
        duration_independent: false,
        curved: None,
        parameter_region: None,
    };
    if sg::is_scalable(from, to) {
        return plan_scalable(p, from, to, fixed, boundary, out, budget);
    }
    // Non-scalable: exact search over durations and free coefficients.
    out.method = "search over candidate durations and coefficients, each candidate certified exactly".into();
    let durations = match &fixed {
        Some(t) => vec![t.clone()],
        None => sg::duration_candidates(),
    };
    let mut tried = 0usize;
    for t in &durations {
        let mut sets = Vec::with_capacity(p.dimension);
        for axis in 0..p.dimension {
            let f: Vec<Rat> = from.derivs.iter().map(|d| d[axis].clone()).collect();
            let g: Vec<Rat> = to.derivs.iter().map(|d| d[axis].clone()).collect();
            sets.push(sg::solve_axis(p, &f, &g, t));
        }
        if sets.iter().any(|s| s.is_none()) {
            continue;
        }
        let sets: Vec<_> = sets.into_iter().map(|s| s.expect("checked")).collect();
        let dims: Vec<usize> = sets.iter().map(|s| s.directions.len()).collect();
        for combo in sg::combinations(&dims) {
            tried += 1;
            budget.spend("coefficient search", 1)?;
            let positions: Vec<UPoly> = (0..p.dimension)
                .map(|axis| {
                    let c = sg::affine_point(&sets[axis], &combo[axis]);
                    let init: Vec<Rat> = from.derivs.iter().map(|d| d[axis].clone()).collect();
                    sg::position_from_input(p.integrators, &c, &init)
                })
                .collect();
            let seg = Segment { duration: t.clone(), position: positions.clone(), claimed_pattern: None, claimed_velocity: None, claimed_input: None };
            if !bounds_hold_t(p, &seg, budget)? {
                continue;
            }
            if path_failure(p, &positions, t, budget)?.is_none() {
                out.verdict = Verdict::Feasible;
                out.reason = format!("a certified trajectory was found (duration {t}); the minimal duration is not computed for segments whose shape depends on the duration");
                out.duration = Some(t.clone());
                out.duration_choice = Some(if fixed.is_some() { "fixed by the problem".into() } else { "the first candidate duration (1, 2, 4, ..., 1/2, 1/4, ...) with a certified trajectory".into() });
                out.position = Some(positions);
                return Ok(out);
            }
        }
    }
    out.verdict = Verdict::Unknown;
    out.reason = format!(
        "unknown: the boundary velocities are not all zero, so the segment's shape depends on its duration; {tried} candidate (duration, coefficient) choices were certified exactly and none avoided every obstacle within the bounds; this is not a proof of infeasibility"
    );
    // Curved families: numerical clearance proposes, the exact decision certifies.
    let mode = match &fixed { Some(t) => super::curved::Mode::Fixed(t.clone()), None => super::curved::Mode::DurationSearch };
    let outcome = super::curved::decide(p, from, to, mode, budget)?;
    super::curved::apply(&mut out, outcome, tried, false);
    Ok(out)
}

pub(crate) fn bounds_hold_t(p: &Problem, seg: &Segment, budget: &Budget) -> Result<bool> {
    use crate::arith::Rel;
    use crate::logic::Atom;
    use crate::poly::MPoly;
    let t = Var::new("t");
    let iv = Interval::closed(Real::from_rat(Rat::zero()), Real::from_rat(seg.duration.clone()));
    for (j, bounds) in [(1usize, &p.velocity_bounds), (2usize, &p.acceleration_bounds)] {
        let ds = seg.derivative(j);
        for (axis, b) in bounds.iter().enumerate() {
            let Some((lo, hi)) = b else { continue };
            let g = MPoly::from_upoly(&ds[axis], t);
            let phi = Formula::And(vec![
                Formula::Atom(Atom { poly: &g - &MPoly::constant(hi.clone()), rel: Rel::Le }),
                Formula::Atom(Atom { poly: &g - &MPoly::constant(lo.clone()), rel: Rel::Ge }),
            ]);
            if !decide_interval(Quantifier::Forall, t, &phi, &iv, budget)?.holds {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

fn plan_scalable(
    p: &Problem,
    from: &State,
    to: &State,
    fixed: Option<Rat>,
    boundary: Formula,
    mut out: SegmentPlan,
    budget: &Budget,
) -> Result<SegmentPlan> {
    let one = Rat::one();
    // Step 1: the boundary conditions at T = 1 (scaling carries them to every T).
    let mut sets = Vec::with_capacity(p.dimension);
    for axis in 0..p.dimension {
        let f: Vec<Rat> = from.derivs.iter().map(|d| d[axis].clone()).collect();
        let g: Vec<Rat> = to.derivs.iter().map(|d| d[axis].clone()).collect();
        match sg::solve_axis(p, &f, &g, &one) {
            Some(s) => sets.push(s),
            None => {
                out.verdict = Verdict::Infeasible;
                out.duration_independent = true;
                out.method = "exact boundary-value solution (scaling argument)".into();
                out.reason = format!(
                    "no input of degree {} (with {} initial acceleration) steers axis {} from {} to {} at rest, for any duration (the time change t = T s carries solutions between durations, and there is none for T = 1)",
                    p.input_degree,
                    if matches!(p.initial_acceleration, super::model::InitialAcceleration::Zero) { "zero" } else { "free" },
                    p.variables[axis], from.derivs[0][axis], to.derivs[0][axis]
                );
                out.parameter_set = "false".into();
                out.parameter_set_exact = true;
                return Ok(out);
            }
        }
    }
    let dims: Vec<usize> = sets.iter().map(|s| s.directions.len()).collect();
    let determined = dims.iter().all(|&d| d == 0);
    out.method = if determined {
        "closed form: the boundary conditions determine the input for each duration; the path does not depend on the duration".into()
    } else {
        "scaling: path fixed by the free coefficients, minimal duration exact for each; free coefficients searched, each candidate certified exactly".into()
    };
    let mut first_failure: Option<(Failure, Option<MinDuration>, Vec<UPoly>)> = None;
    let mut tried = 0usize;
    // With free coefficients only the simplest grid choices come before the curved search:
    // each costs a full exact certification, and 121-400 of them took ~90% of the plan's time.
    let grid = if determined { usize::MAX } else { GRID_BEFORE_CURVED };
    for combo in sg::combinations(&dims).into_iter().take(grid) {
        tried += 1;
        budget.spend("coefficient search", 1)?;
        // Profiles P (per axis) with x(t) = x0 + P(t/T).
        let profiles: Vec<UPoly> = (0..p.dimension)
            .map(|axis| {
                let c = sg::affine_point(&sets[axis], &combo[axis]);
                let init: Vec<Rat> = from.derivs.iter().map(|d| d[axis].clone()).collect();
                let pos = sg::position_from_input(p.integrators, &c, &init);
                &pos - &UPoly::constant(from.derivs[0][axis].clone())
            })
            .collect();
        let unit_path: Vec<UPoly> = (0..p.dimension).map(|a| sg::scaled(&from.derivs[0][a], &profiles[a], &one, budget)).collect::<Result<_>>()?;
        // Step 2: the path (independent of T) against the workspace and obstacles.
        let failure = path_failure(p, &unit_path, &one, budget)?;
        // Step 3: the minimal duration under the bounds.
        let md = sg::min_duration(p, &profiles, budget)?;
        if let Some(f) = failure {
            if first_failure.is_none() {
                first_failure = Some((f, Some(md), unit_path));
            }
            continue;
        }
        let chosen = match (&md, &fixed) {
            (MinDuration::Impossible(why), _) => {
                if first_failure.is_none() {
                    first_failure = Some((Failure { constraint: "bounds".into(), message: why.clone(), time: None, position: None }, Some(md.clone()), unit_path));
                }
                continue;
            }
            (_, Some(t)) => {
                let ok = match &md {
                    MinDuration::Unconstrained => true,
                    MinDuration::Exact(tm) => tm.cmp_rat_budgeted(t, budget)?.is_le(),
                    MinDuration::Bracket { lower, upper } => {
                        if t >= upper {
                            true
                        } else if t < lower {
                            false
                        } else {
                            bounds_hold_t(p, &Segment { duration: t.clone(), position: (0..p.dimension).map(|a| sg::scaled(&from.derivs[0][a], &profiles[a], t, budget)).collect::<Result<_>>()?, claimed_pattern: None, claimed_velocity: None, claimed_input: None }, budget)?
                        }
                    }
                    MinDuration::Impossible(_) => false,
                };
                if !ok {
                    if first_failure.is_none() {
                        first_failure = Some((Failure {
                            constraint: "durations".into(),
                            message: format!("the fixed duration {t} is below the minimal duration {}", describe_min(&md).0),
                            time: None,
                            position: None,
                        }, Some(md.clone()), unit_path));
                    }
                    continue;
                }
                (t.clone(), "fixed by the problem".to_string())
            }
            (_, None) => sg::choose_duration(&md, budget)?.expect("possible"),
        };
        let (t, how) = chosen;
        out.verdict = Verdict::Feasible;
        out.duration = Some(t.clone());
        out.duration_choice = Some(how);
        out.position = Some((0..p.dimension).map(|a| sg::scaled(&from.derivs[0][a], &profiles[a], &t, budget)).collect::<Result<_>>()?);
        let df = sg::duration_formula(p, &profiles, budget)?;
        if determined {
            out.parameter_set = Formula::And(vec![boundary.clone(), df]).to_string();
            out.parameter_set_exact = true;
            out.reason = "the straight path between the waypoints avoids every obstacle and stays in the workspace; every duration at or above the minimal one keeps the bounds".into();
        } else {
            out.parameter_set = boundary.to_string();
            out.reason = format!("a certified trajectory was found with free coefficients {}; parameter_set lists the boundary conditions only; the exact feasible set of the family, when it has one or two parameters, is parameter_region", fmt_combo(&combo));
        }
        out.min_duration = Some(md);
        return Ok(out);
    }
    // Nothing worked.
    let (f, md, unit_path) = first_failure.expect("at least one combination was tried");
    out.min_duration = md.clone();
    if determined {
        out.verdict = Verdict::Infeasible;
        out.duration_independent = f.time.is_some();
        out.reason = if f.time.is_some() {
            format!(
                "the path of this segment does not depend on its duration (x(t) = x0 + P(t/T)): it {} first at the fraction s = t/T = {} of the segment, position {}; so no duration can fix it",
                f.message,
                f.time.as_ref().map(sg::nice_real).unwrap_or_default(),
                f.position.as_ref().map(|v| format!("({})", v.join(", "))).unwrap_or_default()
            )
        } else {
            f.message.clone()
        };
        out.parameter_set = "false".into();
        out.parameter_set_exact = true;
        // Show the would-be trajectory at the minimal duration, for drawing.
        let chosen = match md.as_ref() {
            Some(m) => sg::choose_duration(m, budget)?,
            None => None,
        };
        if let Some((t, how)) = chosen {
            out.duration = Some(t.clone());
            out.duration_choice = Some(how);
            let scale = t.clone();
            out.position = Some(unit_path.iter().enumerate().map(|(a, q)| {
                let prof = q - &UPoly::constant(from.derivs[0][a].clone());
                sg::scaled(&from.derivs[0][a], &prof, &scale, budget)
            }).collect::<Result<_>>()?);
            if let Some(time) = &f.time {
                out.failure = Some(Failure { time: Some(scale_real(time, &scale, budget)?), ..f.clone() });
            }
        }
        if out.failure.is_none() {
            out.failure = Some(f);
        }
    } else {
        out.verdict = Verdict::Unknown;
        out.reason = format!(
            "unknown: the family has {} free coefficient(s); {tried} simple choices were certified exactly and none gave a path clear of every obstacle within the bounds (first problem: {}); this is not a proof of infeasibility",
            dims.iter().sum::<usize>(),
            f.message
        );
        out.failure = Some(f);
        // Curved families: numerical clearance proposes, the exact decision certifies.
        let mode = match &fixed { Some(t) => super::curved::Mode::Fixed(t.clone()), None => super::curved::Mode::Scaled };
        let outcome = super::curved::decide(p, from, to, mode, budget)?;
        super::curved::apply(&mut out, outcome, tried, true);
    }
    let _ = to;
    Ok(out)
}

fn scale_real(r: &Real, k: &Rat, budget: &Budget) -> Result<Real> {
    if let Some(q) = r.as_rat() {
        return Ok(Real::from_rat(q * k));
    }
    // r * k: defining polynomial p(x / k)
    let p = r.defining_poly().expect("irrational");
    let inv = k.recip().expect("non-zero");
    sg::charge_scale(&UPoly::from(p), &inv, budget)?;
    let q = UPoly::from(p).scale_var(&inv).to_primitive_z_budgeted("planning", budget)?.1;
    let (lo, hi) = r.enclosure();
    Ok(Real::from_root_budgeted(&q, lo * k.clone(), hi * k.clone(), budget)?)
}

fn fmt_combo(c: &[Vec<Rat>]) -> String {
    let parts: Vec<String> = c.iter().map(|v| fmt_point(v)).collect();
    parts.join(" ")
}

/// `(exact, approx)` strings for a minimal duration.
pub fn describe_min(m: &MinDuration) -> (String, String) {
    match m {
        MinDuration::Unconstrained => ("0 (not attained: every T > 0 meets the bounds)".into(), "0".into()),
        MinDuration::Exact(t) => (sg::nice_real(t), t.to_decimal(12)),
        MinDuration::Bracket { lower, upper } => (format!("in [{lower}, {upper}]"), Rat::midpoint(lower, upper).to_decimal(6)),
        MinDuration::Impossible(why) => (format!("none: {why}"), "none".into()),
    }
}

/// The planner's output (Ruckig's output parameter, in exact values): the verdict and its
/// reason, the per-segment plans, the infeasibility explanation and the certificate. The wire
/// shape (strings for exact numbers, field names) is `api`'s, see `api::PlanReply`.
#[derive(Debug, Clone)]
pub struct PlanOutput {
    /// `Some(true)` feasible (and certified, when certified at all), `Some(false)` some segment
    /// is infeasible, `None` unknown.
    pub feasible: Option<bool>,
    pub reason: String,
    /// The sum of the durations, when every segment has one.
    pub total_duration: Option<Rat>,
    /// One per segment, in order.
    pub segments: Vec<PlannedSegment>,
    /// Why the first infeasible segment is infeasible.
    pub infeasibility: Option<Infeasibility>,
    /// The [`verify::verify`] report of the whole trajectory (feasible and certified plans).
    pub certificate: Option<verify::Report>,
}

/// One segment of a [`PlanOutput`]: its plan, where it runs, and the observed velocity pattern.
#[derive(Debug, Clone)]
pub struct PlannedSegment {
    pub plan: SegmentPlan,
    /// The positions of its end states.
    pub from: Vec<Rat>,
    pub to: Vec<Rat>,
    /// The velocity sign pattern of the planned path ([`verify::pattern`]), or the signs of the
    /// displacement when there is no path.
    pub pattern: String,
}

/// The first infeasible segment, explained. Its first contact (time and position) is that
/// segment's [`SegmentPlan::failure`] (one value: an algebraic time refined for printing once).
#[derive(Debug, Clone)]
pub struct Infeasibility {
    pub segment: usize,
    /// The constraint that fails (`obstacles[0] "disk"`, `bounds`, ...), when known.
    pub constraint: Option<String>,
    /// No duration fixes it: the path is the same curve for every duration.
    pub duration_independent: bool,
    pub message: String,
}

impl PlanOutput {
    /// The planned trajectory (the shape [`verify::verify`] reads), when every segment has a
    /// duration and a path (feasible plans; infeasible ones drawn at their minimal duration).
    pub fn trajectory(&self) -> Option<Trajectory> {
        trajectory_of(self.segments.iter().map(|s| &s.plan))
    }
}

fn trajectory_of<'a>(plans: impl Iterator<Item = &'a SegmentPlan>) -> Option<Trajectory> {
    let segments = plans
        .map(|s| {
            Some(Segment {
                duration: s.duration.clone()?,
                position: s.position.clone()?,
                claimed_pattern: None,
                claimed_velocity: None,
                claimed_input: None,
            })
        })
        .collect::<Option<Vec<_>>>()?;
    Some(Trajectory { segments })
}

/// Plan the whole problem: every segment, then the verdict and its certificate.
///
/// With `"continuity"` and waypoint derivatives left out, those are shared unknowns of their two
/// segments: the planner proposes values (first all zero, which keeps rest-to-rest segments on
/// the paper's fast path; then the central differences `(x_{i+1} - x_{i-1}) / 2` for velocities,
/// exact rationals; then, under a free initial acceleration, the central second differences for
/// the shared accelerations), plans each segment with them (certified exactly as always), and
/// `verify` checks the continuity exactly. With two integrators the shared acceleration is the
/// input's value at the waypoint ([`Problem::shares_input`]), given to the segment as one more
/// entry of its boundary states ([`with_inputs`]). A segment that fails with the proposed values proves nothing
/// about the coupled family: it is `infeasible` only when the segment alone, with its shared
/// velocities free, is refuted over a finite time set (two integrators), else `unknown`.
pub fn plan(p: &Problem, budget: &Budget) -> Result<PlanOutput> {
    let given: Vec<State> = p.states().into_iter().cloned().collect();
    let mut plans = plan_states(p, &with_inputs(p, &given, false), budget)?;
    if p.coupled() && plans.iter().any(|s| s.verdict != Verdict::Feasible) {
        for proposed in proposals(p, &given) {
            let next = plan_states(p, &proposed, budget)?;
            if next.iter().all(|s| s.verdict == Verdict::Feasible) {
                plans = next;
                break;
            }
        }
    }
    if p.coupled() {
        for s in plans.iter_mut() {
            let shared = p.segment_coupled(s.index);
            let chosen = p.family_parameters.iter().any(|c| c.segment == s.index);
            if s.verdict != Verdict::Feasible && shared && !chosen {
                // A certificate for the coupled problem: this segment alone, its shared
                // waypoint velocities (and accelerations) free, the neighbours' constraints
                // dropped, refuted over a finite time set or over the whole segment.
                let tried = match coupled_certificate(p, &given, s.index, budget)? {
                    Ok(cert) => {
                        *s = cert;
                        continue;
                    }
                    Err(why) => why,
                };
                s.verdict = Verdict::Unknown;
                s.reason = format!(
                    "unknown: with the proposed values of the waypoint {} shared under continuity \"{}\" ({}) this segment was not feasible ({}); other shared values may work; the relaxation (this segment alone, its shared states free): {}; this is not a proof of infeasibility",
                    if p.continuity.shared_orders() >= 2 { "velocities and accelerations" } else { "velocities" },
                    p.continuity.as_str(),
                    if second_differences(p, &given).is_some() { "zero, then central differences, then central second differences for the accelerations" } else { "zero, then central differences" },
                    s.reason,
                    tried
                );
                s.duration_independent = false;
            }
        }
    }
    report(p, plans, true, budget)
}

/// Segment `i` of a coupled problem proved infeasible with its shared waypoint states free (the
/// segment alone, its neighbours' constraints dropped: a relaxation of the coupled problem), as
/// its plan; else what the attempts reached. First the refinement over fractions
/// ([`super::freeduration::refine_with`], two integrators), then the whole-segment sentence with
/// the shared states as unknowns ([`super::wholesegment`], decided by CAD under its share).
/// Only a false relaxation is a verdict: a true one proves nothing about the coupled problem.
fn coupled_certificate(p: &Problem, given: &[State], i: usize, budget: &Budget) -> Result<std::result::Result<SegmentPlan, String>> {
    use super::curved::{Clearance, CurvedReport, Outcome, WholeSegmentReport};
    use super::freeduration::{refine_with, Freedom};
    use super::wholesegment::{self as ws, Decided, Shared};
    let (from, to) = (&given[i], &given[i + 1]);
    let mut report = CurvedReport { times_are_fractions: true, ..CurvedReport::default() };
    let infeasible = |reason: String, method: &str, report: CurvedReport| {
        let mut out = empty_plan(p, i, from, to);
        out.verdict = Verdict::Infeasible;
        out.method = method.into();
        out.reason = format!("{reason}; this segment alone (its neighbours' constraints dropped) is a relaxation of the coupled problem, so no choice of the shared waypoint states helps");
        out.parameter_set = "false".into();
        out.parameter_set_exact = true;
        out.failure = Some(Failure { constraint: "curved family".into(), message: out.reason.clone(), time: None, position: None });
        out.curved = Some(report);
        out
    };
    let tried = if p.integrators != 2 {
        format!("the refinement over fractions is built for chains of two integrators only (not for {})", p.integrators)
    } else if let Some(cl) = Clearance::new(p, from, to, true) {
        let freedom = Freedom { free_from: p.shares(i, 1), free_to: p.shares(i + 1, 1), fixed_t: p.durations[i].clone() };
        match refine_with(p, from, to, &cl, report.clone(), freedom, budget)? {
            Outcome::Infeasible { reason, report } => {
                let method = "counterexample-guided refinement over times with the shared waypoint velocities and the duration as unknowns (a relaxation of the coupled problem)";
                return Ok(Ok(infeasible(reason, method, report)));
            }
            Outcome::Unknown { report: r, .. } | Outcome::Feasible { report: r, .. } => {
                report = r;
                format!(
                    "the refinement over fractions was not refuted ({} round(s), |S| = {}: {{{}}})",
                    report.rounds,
                    report.times.len(),
                    report.times.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ")
                )
            }
        }
    } else {
        "the refinement over fractions was not tried (a region has quantifiers)".to_string()
    };
    // The complete fallback on the relaxation: every time of the segment, the shared states free.
    let fixed = p.durations[i].as_ref();
    let whatever = if fixed.is_some() { "at its fixed duration" } else { "whatever its duration" };
    match ws::decide(p, from, to, fixed, &Shared::of(p, i), budget)? {
        Decided::Infeasible { sentence, method, with_bounds } => {
            let has_bounds = with_bounds && p.velocity_bounds.iter().chain(&p.acceleration_bounds).any(|b| b.is_some());
            let reason = format!(
                "every path of this segment meets {}{}{} at some time of the segment, {whatever} and whatever its shared waypoint states: the whole-segment sentence 'ex {}shared waypoint states and free coefficients: for every fraction s in [0, 1] the path avoids every obstacle{}{}' is false (decided exactly by {method}; the shared states enter as W_m = T^m x^(m), so the boundary equations stay linear); before it: {tried}",
                p.obstacles_phrase(),
                if p.workspace.is_some() { " or leaves the workspace" } else { "" },
                if has_bounds { " or breaks a bound" } else { "" },
                if fixed.is_some() { "" } else { "duration T > 0, " },
                if p.workspace.is_some() { " and stays in the workspace" } else { "" },
                if has_bounds { " within the bounds" } else { "" },
            );
            report.whole_segment = Some(WholeSegmentReport { sentence, method });
            let method = "the whole-segment sentence with the shared waypoint states as unknowns, decided by CAD (a relaxation of the coupled problem)";
            Ok(Ok(infeasible(reason, method, report)))
        }
        Decided::NoMember { sentence } => {
            report.whole_segment = Some(WholeSegmentReport { sentence, method: "exact linear algebra over Q (the boundary equations are inconsistent)".into() });
            let reason = format!("the boundary equations, with the shared waypoint states as unknowns, have no solution: no input of this degree joins the two positions {whatever}; before it: {tried}");
            Ok(Ok(infeasible(reason, "exact linear algebra on the boundary equations with the shared waypoint states as unknowns (a relaxation of the coupled problem)", report)))
        }
        Decided::Feasible { .. } => Ok(Err(format!("{tried}; the whole-segment relaxation is true, which proves nothing about the coupled problem"))),
        Decided::Open(why) => Ok(Err(format!("{tried}; the whole-segment relaxation (every time of the segment, the shared states free) was not decided: {why}"))),
    }
}

fn plan_states(p: &Problem, states: &[State], budget: &Budget) -> Result<Vec<SegmentPlan>> {
    let mut plans = Vec::with_capacity(p.segment_count());
    for i in 0..p.segment_count() {
        budget.spend("planning", 1)?;
        plans.push(plan_segment(p, i, &states[i], &states[i + 1], budget)?);
    }
    Ok(plans)
}

/// The states a segment is planned between: under acceleration continuity with two integrators
/// each waypoint's state gets one more entry, the shared acceleration (the input's value at the
/// end of one segment and the start of the next, [`Problem::shares_input`]): 0, or with
/// `second` the central second difference `x_{i+1} - 2 x_i + x_{i-1}` (unit steps, matching the
/// central-difference velocities; only under a free initial acceleration, as "zero" starts every
/// segment's input at 0).
fn with_inputs(p: &Problem, states: &[State], second: bool) -> Vec<State> {
    let mut out = states.to_vec();
    for i in 1..p.segment_count() {
        if p.shares_input(i) {
            let a = if second && p.initial_acceleration == super::model::InitialAcceleration::Free {
                second_difference(p, states, i)
            } else {
                vec![Rat::zero(); p.dimension]
            };
            out[i].derivs.push(a);
        }
    }
    out
}

fn second_difference(p: &Problem, states: &[State], i: usize) -> Vec<Rat> {
    let two = Rat::from_i64(2);
    (0..p.dimension).map(|a| &(&states[i + 1].derivs[0][a] - &(&two * &states[i].derivs[0][a])) + &states[i - 1].derivs[0][a]).collect()
}

/// The shared values proposed after the first (all zero): central differences for the
/// velocities (accelerations 0), then, when shared waypoint accelerations may be non-zero (a
/// free initial acceleration), the same velocities with central second differences for them.
fn proposals(p: &Problem, given: &[State]) -> Vec<Vec<State>> {
    let central = central_differences(p, given);
    let mut out = vec![with_inputs(p, &central, false)];
    if let Some(second) = second_differences(p, &central) {
        out.push(second);
    }
    out
}

/// The states of [`proposals`]' last step, when some shared waypoint acceleration may be
/// non-zero (a free initial acceleration) and the second differences change something.
fn second_differences(p: &Problem, states: &[State]) -> Option<Vec<State>> {
    if p.initial_acceleration != super::model::InitialAcceleration::Free {
        return None;
    }
    let mut out = with_inputs(p, states, true);
    let mut changed = (1..p.segment_count()).any(|i| p.shares_input(i));
    for i in 1..p.segment_count() {
        if p.integrators >= 3 && p.shares(i, 2) {
            out[i].derivs[2] = second_difference(p, states, i);
            changed = true;
        }
    }
    (changed && out.iter().zip(&with_inputs(p, states, false)).any(|(a, b)| a != b)).then_some(out)
}

/// The states with each shared waypoint velocity set to the central difference
/// `(x_{i+1} - x_{i-1}) / 2` and each shared higher derivative to 0 (exact).
fn central_differences(p: &Problem, given: &[State]) -> Vec<State> {
    let mut out = given.to_vec();
    let half = Rat::frac(1, 2);
    for i in 1..p.segment_count() {
        if p.shares(i, 1) {
            out[i].derivs[1] = (0..p.dimension).map(|a| &(&given[i + 1].derivs[0][a] - &given[i - 1].derivs[0][a]) * &half).collect();
        }
    }
    out
}

/// The plan output for the segment plans of `p` (`plans[i]` of segment `i`, in order). With
/// `certify` a feasible plan is certified by [`verify::verify`] as a whole; without it (a live
/// preview, `api::Replanner`) `certificate` is `None` and the reason says so.
pub fn report(p: &Problem, plans: Vec<SegmentPlan>, certify: bool, budget: &Budget) -> Result<PlanOutput> {
    let states = p.states();
    let all_feasible = plans.iter().all(|s| s.verdict == Verdict::Feasible);
    let infeasible = plans.iter().find(|s| s.verdict == Verdict::Infeasible);
    let mut feasible = if all_feasible { Some(true) } else if infeasible.is_some() { Some(false) } else { None };
    // Certify the assembled trajectory.
    let mut certificate = None;
    let verdict_reason;
    if all_feasible && !certify {
        verdict_reason = format!(
            "feasible: a trajectory of {} segment(s), each decided exactly (a live preview: the whole-problem certificate is not run)",
            plans.len()
        );
    } else if all_feasible {
        let traj = trajectory_of(plans.iter()).expect("invariant: feasible segments have a duration and a path");
        let report = verify::verify(p, &traj, budget)?;
        if report.ok {
            verdict_reason = format!(
                "feasible: a trajectory of {} segment(s) with exact rational coefficients; the certificate checks every bound, the workspace and every obstacle for all times exactly",
                plans.len()
            );
        } else {
            // A failed certificate is a bug in the planner; never report such a plan as feasible.
            verdict_reason = format!("internal inconsistency: the planned trajectory failed its certificate ({})", report.violations[0].message);
            feasible = None;
        }
        certificate = Some(report);
    } else if let Some(s) = infeasible {
        verdict_reason = format!("infeasible: segment {} ({} -> {}): {}", s.index, fmt_point(states[s.index].position()), fmt_point(states[s.index + 1].position()), s.reason);
    } else {
        let s = plans.iter().find(|s| s.verdict == Verdict::Unknown).expect("some unknown");
        verdict_reason = format!("unknown: segment {}: {}", s.index, s.reason);
    }
    let infeasibility = infeasible.map(|s| Infeasibility {
        segment: s.index,
        constraint: s.failure.as_ref().map(|f| f.constraint.clone()),
        duration_independent: s.duration_independent,
        message: s.reason.clone(),
    });
    let mut total = Some(Rat::zero());
    let mut segments = Vec::with_capacity(plans.len());
    for s in plans {
        let from = states[s.index];
        let to = states[s.index + 1];
        let pattern = match (&s.position, &s.duration) {
            (Some(pos), Some(t)) => {
                let vel: Vec<UPoly> = pos.iter().map(|q| q.derivative()).collect();
                verify::pattern(&vel, t, budget)?
            }
            _ => to.position().iter().zip(from.position()).map(|(b, a)| match (b - a).sign() {
                crate::arith::Sign::Positive => '+',
                crate::arith::Sign::Negative => '-',
                crate::arith::Sign::Zero => '0',
            }).collect(),
        };
        total = match (total, &s.duration) {
            (Some(sum), Some(t)) => Some(sum + t),
            _ => None,
        };
        segments.push(PlannedSegment { from: from.position().to_vec(), to: to.position().to_vec(), pattern, plan: s });
    }
    Ok(PlanOutput { feasible, reason: verdict_reason, total_duration: total, segments, infeasibility, certificate })
}
