//! The wire format of `plan`, `replan` and `verify`: serde reply types built from the planner's
//! typed output ([`crate::motion::plan::PlanOutput`]) and the certificate
//! ([`crate::motion::verify::Report`]).
//!
//! Exact numbers become strings here (`"51/16"`, `root(P, (lo, hi))`), beside decimals labelled
//! `approx`; polynomials become coefficient lists, lowest degree first. The field names and
//! their order are the documented shape (README, Planning) that the page and `verify` read
//! back: a trajectory is plan's output itself, so every number written here must be one
//! [`crate::motion::Trajectory::from_json`] accepts ([`MAX_COEFFICIENT_DIGITS`]).

use crate::arith::Rat;
use crate::error::{Error, Result};
use crate::motion::plan::{describe_min, PlanOutput, PlannedSegment};
use crate::motion::segment::nth_derivative;
use crate::motion::verify::{ExactValue, Report};
use crate::motion::Problem;
use crate::poly::UPoly;
use serde::Serialize;

pub use crate::motion::trajectory::MAX_COEFFICIENT_DIGITS;

/// `plan`'s reply (and `replan`'s, with `live` and `replanned`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct PlanReply {
    /// The problem file format's version.
    pub version: u64,
    /// `true` feasible and certified, `false` infeasible, `null` unknown.
    pub feasible: Option<bool>,
    pub reason: String,
    /// The sum of the durations (exact), when every segment has one.
    pub total_duration: Option<String>,
    pub segments: Vec<SegmentReply>,
    pub infeasibility: Option<InfeasibilityReply>,
    /// The `verify` report of the planned trajectory; `null` when not run (not feasible, or a
    /// live preview).
    pub certificate: Option<Report>,
    /// `replan` only: `true` (a live preview without the certificate).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub live: Option<bool>,
    /// `replan` only: the segments planned by this request (the others came from the cache).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replanned: Option<Vec<usize>>,
    /// Budget steps spent.
    pub steps: u64,
}

/// One segment of a plan.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SegmentReply {
    pub index: usize,
    pub from: Vec<String>,
    pub to: Vec<String>,
    /// `feasible`, `infeasible` or `unknown`.
    pub decision: &'static str,
    pub reason: String,
    pub method: String,
    pub pattern: String,
    pub duration: Option<String>,
    pub duration_approx: Option<String>,
    pub duration_choice: Option<String>,
    pub min_duration: Option<ExactValue>,
    /// Per axis, coefficients lowest degree first, in local time `t in [0, duration]`.
    pub input: Option<Vec<Vec<String>>>,
    pub velocity: Option<Vec<Vec<String>>>,
    pub position: Option<Vec<Vec<String>>>,
    pub parameter_set: ParameterSetReply,
    pub failure: Option<FailureReply>,
    pub duration_independent: bool,
    /// What the curved-family decision reached, when it ran.
    pub curved: Option<CurvedReply>,
    /// The exact feasible-parameter set of a family of one or two parameters; `null` when the
    /// segment has none (determined, more parameters, or a free duration its shape depends on).
    pub parameter_region: Option<ParameterRegionReply>,
}

/// The exact feasible-parameter set of a segment family ([`crate::motion::region`]).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParameterRegionReply {
    /// One or two names, in order.
    pub variables: Vec<String>,
    pub directions: String,
    /// Per axis, the particular input's coefficients (lowest degree first), exact strings.
    pub particular: Vec<Vec<String>>,
    /// Per variable, per axis.
    pub direction_inputs: Vec<Vec<Vec<String>>>,
    /// The quantifier-free formula in the variables (qeplan syntax), `null` when not computed.
    pub formula: Option<String>,
    /// `true`: the formula is exact (nothing here is approximated).
    pub exact: bool,
    pub witness: Option<Vec<String>>,
    pub window: Vec<[String; 2]>,
    pub times_are: &'static str,
    pub method: Option<String>,
    pub reason: String,
}

impl ParameterRegionReply {
    fn of(r: &crate::motion::region::ParameterRegion) -> ParameterRegionReply {
        let strs = |v: &[Rat]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
        let terms: Vec<String> = r.variables.iter().enumerate().map(|(i, v)| format!("{v}*D{}", i + 1)).collect();
        let mut directions = format!("input = particular + {} per axis (coefficients lowest degree first)", terms.join(" + "));
        if r.scaled {
            directions.push_str("; the family at T = 1: the planned input of duration T is u(t/T)/T^k (k integrators)");
        }
        ParameterRegionReply {
            variables: r.variables.clone(),
            directions,
            particular: r.particular.iter().map(|c| strs(c)).collect(),
            direction_inputs: r.direction_inputs.iter().map(|d| d.iter().map(|c| strs(c)).collect()).collect(),
            formula: r.formula.clone(),
            exact: true,
            witness: r.witness.as_ref().map(|w| strs(w)),
            window: r.window.iter().map(|(a, b)| [a.to_string(), b.to_string()]).collect(),
            times_are: if r.times_are_fractions { "fractions s = t/T of the segment" } else { "local time t in [0, T]" },
            method: r.method.clone(),
            reason: r.reason.clone(),
        }
    }
}

/// The curved-family decision of a segment ([`crate::motion::curved`]): candidates certified,
/// the exact witness input, and the time set `S` of the refinement.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct CurvedReply {
    pub candidates_tried: usize,
    /// Input coefficients per axis, lowest degree first.
    pub witness_input: Option<Vec<Vec<String>>>,
    pub times: Vec<String>,
    pub times_are: &'static str,
    pub refinement_rounds: usize,
    pub refinement_method: Option<String>,
    /// The whole-segment certificate (`null` unless it decided the segment): the sentence over
    /// every time of the segment decided false, and the method. `verify` re-checks it as
    /// `{"segment": i, "kind": "whole_segment", "sentence": ..., "method": ...}`.
    pub whole_segment: Option<WholeSegmentReply>,
}

/// The whole-segment certificate of a curved segment ([`crate::motion::wholesegment`]).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct WholeSegmentReply {
    pub sentence: String,
    pub method: String,
}

impl CurvedReply {
    fn of(r: &crate::motion::curved::CurvedReport) -> CurvedReply {
        CurvedReply {
            candidates_tried: r.candidates,
            witness_input: r.witness.as_ref().map(|w| w.iter().map(|c| c.iter().map(|x| x.to_string()).collect()).collect()),
            times: r.times.iter().map(|t| t.to_string()).collect(),
            times_are: if r.times_are_fractions { "fractions s = t/T of the segment" } else { "local time t in [0, T]" },
            refinement_rounds: r.rounds,
            refinement_method: r.refinement_method.clone(),
            whole_segment: r.whole_segment.as_ref().map(|w| WholeSegmentReply { sentence: w.sentence.clone(), method: w.method.clone() }),
        }
    }
}

/// The parameter set of a segment: a formula in `T` and the input coefficients.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParameterSetReply {
    pub formula: String,
    pub exact: bool,
    pub variables: &'static str,
}

const PARAMETER_VARIABLES: &str =
    "T is the segment's duration; a0, a1, ... (b..., c...) are the input coefficients of axis 0 (1, 2), lowest degree first";

/// Where a segment's path first fails.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct FailureReply {
    pub constraint: String,
    pub message: String,
    pub time: Option<ExactValue>,
    pub position: Option<Vec<String>>,
}

/// The first infeasible segment, explained.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct InfeasibilityReply {
    pub segment: usize,
    pub constraint: Option<String>,
    pub first_contact: Option<ContactReply>,
    pub why_no_duration_fixes_it: Option<String>,
    pub message: String,
}

/// The first contact with a constraint: local time and position.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ContactReply {
    pub time: ExactValue,
    pub position: Option<Vec<String>>,
}

/// `verify`'s reply: the report and the steps spent.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct VerifyReply {
    #[serde(flatten)]
    pub report: Report,
    pub steps: u64,
}

/// Coefficient list (lowest degree first) as exact strings, each readable back by `verify`.
///
/// # Errors
/// [`Error::Invalid`] naming the segment when a coefficient has more than
/// [`MAX_COEFFICIENT_DIGITS`] digits.
fn coeff_strings(p: &UPoly, segment: usize, what: &str) -> Result<Vec<String>> {
    if p.is_zero() {
        return Ok(vec!["0".to_string()]);
    }
    p.coeffs().iter().map(|c| exact_coefficient(c, segment, what)).collect()
}

fn exact_coefficient(c: &Rat, segment: usize, what: &str) -> Result<String> {
    let s = c.to_string();
    let digits = s.bytes().filter(u8::is_ascii_digit).count();
    if digits > MAX_COEFFICIENT_DIGITS {
        return Err(Error::invalid(
            "",
            format!("segment {segment}: the planned {what} has a coefficient of {digits} digits, more than the limit of {MAX_COEFFICIENT_DIGITS} a trajectory may have (verify could not read the plan back)"),
        )
        .with_hint("give the waypoints, bounds and durations with fewer digits"));
    }
    Ok(s)
}

impl PlanReply {
    /// The wire form of `out`, the plan of `p`.
    ///
    /// # Errors
    /// [`Error::Invalid`] when a coefficient has more than [`MAX_COEFFICIENT_DIGITS`] digits (`verify`
    /// could not read it back).
    pub fn new(p: &Problem, out: PlanOutput, steps: u64) -> Result<PlanReply> {
        // Segments first, then the infeasibility that repeats a segment's failure: an algebraic
        // time prints its isolating interval as refined by the segment's decimal, as before.
        let segments = out.segments.iter().map(|s| segment_reply(p, s)).collect::<Result<Vec<_>>>()?;
        let infeasibility = out.infeasibility.map(|inf| {
            let failure = out.segments[inf.segment].plan.failure.as_ref();
            InfeasibilityReply {
                segment: inf.segment,
                constraint: inf.constraint,
                first_contact: failure.and_then(|f| {
                    f.time.as_ref().map(|t| ContactReply { time: ExactValue::of(t), position: f.position.clone() })
                }),
                why_no_duration_fixes_it: inf.duration_independent.then(|| {
                    "the segment's path x(t) = x0 + P(t/T) is the same curve for every duration T; only the speed along it changes".to_string()
                }),
                message: inf.message,
            }
        });
        Ok(PlanReply {
            version: crate::motion::model::FORMAT_VERSION,
            feasible: out.feasible,
            reason: out.reason,
            total_duration: out.total_duration.map(|t| t.to_string()),
            segments,
            infeasibility,
            certificate: out.certificate,
            live: None,
            replanned: None,
            steps,
        })
    }
}

fn segment_reply(p: &Problem, s: &PlannedSegment) -> Result<SegmentReply> {
    let plan = &s.plan;
    let deriv = |j: usize, what: &str| -> Result<Option<Vec<Vec<String>>>> {
        match &plan.position {
            Some(pos) => Ok(Some(pos.iter().map(|q| coeff_strings(&nth_derivative(q, j), plan.index, what)).collect::<Result<_>>()?)),
            None => Ok(None),
        }
    };
    let min_duration = plan.min_duration.as_ref().map(|m| {
        let (exact, approx) = describe_min(m);
        ExactValue { exact, approx }
    });
    let failure = plan.failure.as_ref().map(|f| FailureReply {
        constraint: f.constraint.clone(),
        message: f.message.clone(),
        time: f.time.as_ref().map(ExactValue::of),
        position: f.position.clone(),
    });
    Ok(SegmentReply {
        index: plan.index,
        from: s.from.iter().map(|x| x.to_string()).collect(),
        to: s.to.iter().map(|x| x.to_string()).collect(),
        decision: plan.verdict.as_str(),
        reason: plan.reason.clone(),
        method: plan.method.clone(),
        pattern: s.pattern.clone(),
        duration: plan.duration.as_ref().map(|t| t.to_string()),
        duration_approx: plan.duration.as_ref().map(|t| t.to_decimal(12)),
        duration_choice: plan.duration_choice.clone(),
        min_duration,
        input: deriv(p.integrators, "input")?,
        velocity: deriv(1, "velocity")?,
        position: deriv(0, "position")?,
        parameter_set: ParameterSetReply { formula: plan.parameter_set.clone(), exact: plan.parameter_set_exact, variables: PARAMETER_VARIABLES },
        failure,
        duration_independent: plan.duration_independent,
        curved: plan.curved.as_ref().map(CurvedReply::of),
        parameter_region: plan.parameter_region.as_ref().map(ParameterRegionReply::of),
    })
}
