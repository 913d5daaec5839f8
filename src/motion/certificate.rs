//! `verify` for an infeasibility certificate (issue 12, item 6): a finite time set `S` for one
//! segment, as `plan` reports it (`segments[i].curved.times` and `times_are`), re-checked
//! independently of the search that found it.
//!
//! The relaxation is rebuilt in the problem's own coordinates, not the planner's null-space
//! parametrisation: every input coefficient of every axis is an unknown (`a0, a1, ...`,
//! `b0, ...`), the boundary equations of the segment (the `parameter_set` formula,
//! [`super::segment::boundary_formula`]) are constraints, and the positions at each time of `S`
//! come from integrating the chain ([`super::dynamics::chain`]):
//!
//! `ex coefficients [, T]: boundary(T, c) and and_{t in S} (outside every obstacle and inside the workspace at x(c, t))`
//!
//! - times as fractions `s = t/T` of a rest-to-rest segment with a free duration: `T = 1` (the
//!   time change `t = T s` carries every duration's family to this one);
//! - fractions of a segment with a fixed duration: `t = s T` with that `T`;
//! - fractions of a segment with a free duration whose shape depends on it: `T` is one more
//!   unknown (`T > 0`), at `t = s T`;
//! - local times: the segment's fixed duration.
//!
//! The sentence is decided by the QE engine ([`crate::qe::eliminate`]); false means the
//! certificate holds (every member of the family, for every duration covered, meets an obstacle
//! or leaves the workspace at one of the times).
//!
//! The second kind, `"kind": "whole_segment"`, has no time set: plan decided the sentence over
//! every time of the segment ([`super::wholesegment`]) when no finite set closed. `verify`
//! rebuilds that sentence from the problem itself and decides it again by CAD; the certificate's
//! `sentence`, when given, must be the rebuilt one.

use super::dynamics;
use super::model::Problem;
use super::segment::{self as sg};
use super::verify::{Check, Report, Violation};
use crate::arith::Rat;
use crate::budget::Budget;
use crate::error::{Error, Result};
use crate::logic::Formula;
use crate::poly::{MPoly, Var};
use crate::qe::{eliminate, QeOptions};

/// Most times in a certificate.
pub const MAX_CERTIFICATE_TIMES: usize = 256;

/// A certificate as read from the request.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSetCertificate {
    pub segment: usize,
    pub times: Vec<Rat>,
    /// Fractions `s = t/T` (true) or local times.
    pub fractions: bool,
}

/// The whole-segment certificate ([`super::wholesegment`]): no time set, the sentence over every
/// time of the segment, as plan's `segments[i].curved.whole_segment` reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct WholeSegmentCertificate {
    pub segment: usize,
    /// The sentence as plan printed it; when given it must be the one `verify` builds.
    pub sentence: Option<String>,
    /// The method plan named (reported back, never trusted).
    pub method: Option<String>,
}

/// An infeasibility certificate of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Certificate {
    TimeSet(TimeSetCertificate),
    WholeSegment(WholeSegmentCertificate),
}

/// Read `{"segment": i, "times": [...], "times_are": "..."}` or `{"segment": i, "kind":
/// "whole_segment", "sentence": "...", "method": "..."}` (the field `field`).
///
/// # Errors
/// [`Error::Invalid`] naming the field.
pub fn parse(v: &serde_json::Value, field: &str, p: &Problem) -> Result<Certificate> {
    use super::json::{self, Obj};
    let mut o = Obj::new(v, field)?;
    let sf = o.field("segment");
    let segment = json::natural(o.req("segment")?, &sf, 0, p.segment_count() as u64 - 1)
        .map_err(|e| e.with_hint(format!("the problem has {} segment(s), numbered from 0", p.segment_count())))? as usize;
    let kf = o.field("kind");
    let whole = match o.get("kind") {
        None => false,
        Some(serde_json::Value::String(k)) if k == "time_set" => false,
        Some(serde_json::Value::String(k)) if k == "whole_segment" => true,
        Some(other) => {
            return Err(Error::invalid(kf, format!("{} is not allowed", json::show(other)))
                .with_hint("use \"time_set\" (the default: times and times_are) or \"whole_segment\" (plan's curved.whole_segment: sentence and method)"))
        }
    };
    if whole {
        let text = |o: &mut Obj, name: &'static str| -> Result<Option<String>> {
            let f = o.field(name);
            o.get(name).map(|x| json::string(x, &f).map(str::to_string)).transpose()
        };
        let sentence = text(&mut o, "sentence")?;
        let method = text(&mut o, "method")?;
        o.finish()?;
        return Ok(Certificate::WholeSegment(WholeSegmentCertificate { segment, sentence, method }));
    }
    let tf = o.field("times");
    let a = json::array(o.req("times")?, &tf, MAX_CERTIFICATE_TIMES)?;
    if a.is_empty() {
        return Err(Error::invalid(tf, "is empty").with_hint("give the time set S of plan's segments[i].curved.times"));
    }
    let times = a.iter().enumerate().map(|(i, x)| json::number(x, &json::index(&tf, i))).collect::<Result<Vec<_>>>()?;
    let af = o.field("times_are");
    let fractions = match o.get("times_are") {
        None => true,
        Some(serde_json::Value::String(s)) if s.starts_with("fractions") => true,
        Some(serde_json::Value::String(s)) if s.starts_with("local") => false,
        Some(other) => {
            return Err(Error::invalid(af, format!("{} is not allowed", json::show(other)))
                .with_hint("use plan's curved.times_are: \"fractions s = t/T of the segment\" or \"local time t in [0, T]\""))
        }
    };
    o.finish()?;
    Ok(Certificate::TimeSet(TimeSetCertificate { segment, times, fractions }))
}

/// Re-check a certificate of either kind ([`check_time_set`], [`check_whole_segment`]).
///
/// # Errors
/// As those.
pub fn check(p: &Problem, cert: &Certificate, field: &str, budget: &Budget) -> Result<Report> {
    match cert {
        Certificate::TimeSet(c) => check_time_set(p, c, field, budget),
        Certificate::WholeSegment(c) => check_whole_segment(p, c, field, budget),
    }
}

/// Re-check a whole-segment certificate: the sentence is rebuilt from the problem
/// ([`super::wholesegment::build`], not read from the certificate) and decided again by the QE
/// engine's complete method, CAD, under the request's budget (method `auto` would first spend
/// half of it on the exists-forall decision and virtual substitution, which the sentence
/// defeats); the report is `ok` when it is false. A
/// sentence given in the certificate that is not the rebuilt one is reported, not decided.
/// A segment whose waypoint states are shared (`continuity`) is rebuilt with them as unknowns:
/// the segment alone, a relaxation of the coupled problem, so false still proves the coupled
/// problem infeasible.
///
/// # Errors
/// [`Error::Invalid`] for a segment whose boundary equations are not linear in the scaled
/// coordinates; budget errors.
pub fn check_whole_segment(p: &Problem, cert: &WholeSegmentCertificate, field: &str, budget: &Budget) -> Result<Report> {
    let i = cert.segment;
    let shared = super::wholesegment::Shared::of(p, i);
    let states = p.states();
    let ws = super::wholesegment::build(p, states[i], states[i + 1], p.durations[i].as_ref(), &shared, budget).map_err(|e| match e {
        Error::Unsupported { what, .. } => Error::invalid(format!("{field}.kind"), what),
        other => other,
    })?;
    let rebuilt = ws.sentence.to_string();
    let constraint = format!("infeasibility certificate: segment {i}, the whole-segment sentence");
    let how = match &ws.role {
        super::wholesegment::DurationRole::Free => "the duration T an unknown (T > 0), the bounds included".to_string(),
        super::wholesegment::DurationRole::Fixed(t) => format!("the fixed duration T = {t}, the bounds included"),
        super::wholesegment::DurationRole::Scaled => "T = 1: rest to rest with a free duration, whose time change carries every duration's family to this one (the bounds left out: a relaxation)".to_string(),
    };
    let how = if ws.coupled {
        format!("{how}; the waypoint states shared under continuity are unknowns W_m = T^m x^(m): this segment alone, its neighbours' constraints dropped, a relaxation of the coupled problem")
    } else {
        how
    };
    let planner = cert.method.as_ref().map(|m| format!("; plan named the method {m}")).unwrap_or_default();
    if let Some(given) = &cert.sentence {
        if given.trim() != rebuilt {
            return Ok(Report {
                ok: false,
                violations: vec![Violation {
                    segment: i,
                    constraint: constraint.clone(),
                    message: format!("segment {i}: the certificate's sentence is not the whole-segment sentence of this problem (rebuilt from the problem: {rebuilt}); it was not decided"),
                    time: None,
                    global_time: None,
                    position: None,
                    worst: None,
                }],
                checks: vec![Check { segment: i, constraint, holds: false }],
                patterns: Vec::new(),
                nearest_approach: Vec::new(),
                method: format!("the whole-segment sentence rebuilt from the problem ({how}) and compared with the certificate's{planner}"),
            });
        }
    }
    // Decided by CAD part by part (`all s` over `and`, `ex` over conjuncts that share no
    // parameter: an equivalence), the parts rebuilt here from the rebuilt sentence's pieces.
    let (truth, by, _) = ws.decide_parts(budget)?;
    let holds = truth == Some(false);
    let value = match truth { Some(true) => "true", Some(false) => "false", None => "not decided to a truth value" };
    let message = format!("segment {i}: not a certificate: the whole-segment sentence ({how}) is {value} (decided by {by}): some member of the family avoids every obstacle at all times");
    let method = format!(
        "exact: the whole-segment sentence '{rebuilt}' ({how}; scaled coefficients A_j = c_j T^(j+k), fractions s = t/T), rebuilt from the problem independently of the planner's search and decided by {by}: {value}{planner}"
    );
    Ok(report(i, constraint, holds, message, method))
}

/// Re-check a time-set certificate (see the module header); the report says `ok` when the
/// relaxation is false.
///
/// # Errors
/// [`Error::Invalid`] for times outside the segment, local times without a fixed duration, or a
/// segment whose waypoint states are shared (`continuity`); budget errors.
pub fn check_time_set(p: &Problem, cert: &TimeSetCertificate, field: &str, budget: &Budget) -> Result<Report> {
    let i = cert.segment;
    // Shared waypoint derivatives (continuity) are unknowns of the relaxation: the segment alone
    // with them free is a relaxation of the coupled problem.
    // Under acceleration continuity with two integrators the shared waypoint accelerations are
    // the input's end values, which the relaxation leaves unconstrained.
    let shared = p.segment_coupled(i);
    let states = p.states();
    let (from, to) = (states[i], states[i + 1]);
    let fixed = p.durations[i].clone();
    let tv = Var::new("T");
    // The time of each entry of S, as a polynomial in T (or a number), and T's role.
    let (t_end, free_t, how) = match (cert.fractions, &fixed, sg::is_scalable(from, to) && !shared) {
        (false, None, _) => {
            return Err(Error::invalid(format!("{field}.times_are"), format!("local times need a fixed duration, but segment {i} has none"))
                .with_hint("give the times as fractions s = t/T of the segment"))
        }
        (_, Some(t), _) => (MPoly::constant(t.clone()), false, format!("the fixed duration T = {t}")),
        (true, None, true) => (MPoly::one(), false, "T = 1: the segment is rest to rest with a free duration, and the time change t = T s carries every duration's family to this one".to_string()),
        (true, None, false) => (MPoly::var(tv), true, "T an unknown (T > 0): the segment's shape depends on its free duration".to_string()),
    };
    for (j, s) in cert.times.iter().enumerate() {
        let bad = if cert.fractions { s.is_negative() || s > &Rat::one() } else { s.is_negative() || fixed.as_ref().is_some_and(|t| s > t) };
        if bad {
            return Err(Error::invalid(format!("{field}.times[{j}]"), format!("{s} is outside the segment")).with_hint(if cert.fractions { "fractions lie in [0, 1]" } else { "local times lie in [0, T]" }));
        }
    }
    let k = p.integrators;
    let mut unknowns: Vec<Var> = Vec::new();
    // A state component: its given value, or an unknown when it is shared.
    let mut state = |idx: usize, j: usize, axis: usize, end: &str| -> MPoly {
        if p.shares(idx, j) {
            let v = Var::new(&format!("w_{end}{j}_{axis}"));
            unknowns.push(v);
            MPoly::var(v)
        } else {
            MPoly::constant(states[idx].derivs[j][axis].clone())
        }
    };
    // The boundary equations in T and all input coefficients, written out here: the chain's
    // end state equals the goal's, a(0) = 0 where asked, T > 0.
    let mut parts = vec![Formula::Atom(crate::logic::Atom { poly: MPoly::var(tv), rel: crate::arith::Rel::Gt })];
    let tau = Var::new("t");
    let mut positions_at_tau = Vec::new();
    let mut coeffs: Vec<Var> = Vec::new();
    for axis in 0..p.dimension {
        let c: Vec<MPoly> = (0..=p.input_degree).map(|j| MPoly::var(sg::coeff_var(axis, j))).collect();
        coeffs.extend((0..=p.input_degree).map(|j| sg::coeff_var(axis, j)));
        let s0: Vec<MPoly> = (0..k).map(|m| state(i, m, axis, "start")).collect();
        let s1: Vec<MPoly> = (0..k).map(|m| state(i + 1, m, axis, "end")).collect();
        let ds = dynamics::chain(k, &c, &s0, tv);
        for m in 0..k {
            parts.push(Formula::Atom(crate::logic::Atom { poly: &ds[m] - &s1[m], rel: crate::arith::Rel::Eq }));
        }
        for (j, free) in sg::unknown_mask(p).iter().enumerate() {
            if !free {
                parts.push(Formula::Atom(crate::logic::Atom { poly: MPoly::var(sg::coeff_var(axis, j)), rel: crate::arith::Rel::Eq }));
            }
        }
        positions_at_tau.push(dynamics::chain(k, &c, &s0, tau).swap_remove(0));
    }
    if !free_t {
        parts = parts.into_iter().map(|f| f.map_atoms(&mut |a| Formula::Atom(crate::logic::Atom { poly: a.poly.subst(tv, &t_end), rel: a.rel }))).collect();
    }
    unknowns.extend(coeffs);
    for s in &cert.times {
        budget.spend("certificate check", 1)?;
        let at = if cert.fractions { t_end.scale(s) } else { MPoly::constant(s.clone()) };
        let xs: Vec<MPoly> = positions_at_tau.iter().map(|x| x.subst(tau, &at)).collect();
        for ob in &p.obstacles {
            parts.push(Formula::Not(Box::new(super::curved::substitute(&ob.formula, &p.variables, &xs))));
        }
        if let Some(w) = &p.workspace {
            parts.push(super::curved::substitute(&w.formula, &p.variables, &xs));
        }
    }
    if free_t {
        unknowns.insert(0, tv);
    }
    unknowns.dedup();
    let sentence = Formula::Exists(unknowns, Box::new(Formula::And(parts)));
    let out = eliminate(&sentence, &QeOptions::default(), budget)?;
    let holds = out.result == Formula::False;
    let unit = if cert.fractions { "fractions s = t/T" } else { "local times" };
    let times: Vec<String> = cert.times.iter().map(|t| t.to_string()).collect();
    let constraint = format!("infeasibility certificate: segment {i}, {unit} {{{}}}", times.join(", "));
    let message = format!(
        "segment {i}: the time set is not a certificate: some member of the family avoids every obstacle and stays in the workspace at each of these times ({how}; the relaxation decided by {} is {})",
        out.method, out.result
    );
    let method = format!(
        "exact: the finite relaxation 'ex all input coefficients{}{}: the boundary equations and, at each time, outside every obstacle and inside the workspace' ({how}), built from the problem independently of the planner's search and decided by {}: {}",
        if free_t { " and T" } else { "" },
        if shared { ", and the waypoint velocities shared under continuity (the segment alone: a relaxation of the coupled problem)" } else { "" },
        out.method,
        out.result
    );
    Ok(report(i, constraint, holds, message, method))
}

/// The report of one certificate check: `ok` and the single check are `holds`; a failure is one
/// violation of the segment carrying `message`.
fn report(i: usize, constraint: String, holds: bool, message: String, method: String) -> Report {
    let violations = if holds {
        Vec::new()
    } else {
        vec![Violation { segment: i, constraint: constraint.clone(), message, time: None, global_time: None, position: None, worst: None }]
    };
    Report { ok: holds, violations, checks: vec![Check { segment: i, constraint, holds }], patterns: Vec::new(), nearest_approach: Vec::new(), method }
}
