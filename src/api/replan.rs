//! Live re-planning: the plan of a problem that is being edited (a waypoint dragged), computed
//! segment by segment with the segments whose inputs did not change taken from a cache.
//!
//! The problem file fixes the full state at every waypoint (a velocity left out is 0, and so
//! on), so each segment is an independent problem: [`crate::motion::plan::plan_segment`]
//! depends only on the shared settings (dimension, variables, chain, input degree, initial
//! acceleration, bounds, workspace, obstacles), the segment's two end states and its fixed
//! duration. Those are the cache key, read from the validated problem (so `"0.5"` and `"1/2"`
//! are the same key). While a waypoint is dragged only its two segments miss the cache.
//!
//! The reply is the plan's own ([`PlanReply`] of [`crate::motion::plan::report`]'s typed
//! output, built from the cached [`SegmentPlan`]s), with `live: true`,
//! `certificate: null` (the whole-problem certificate is not run: the full [`super::plan`] is
//! the answer of record) and `replanned`, the indexes of the segments planned by this request.
//! The whole problem is validated each time, so an error names the field of the whole problem
//! (`waypoints[1].position`), as [`super::plan`]'s does.

use super::{budget_of, load_problem, problem_value, ApiError, PlanReply, PlanRequest};
use crate::motion::plan::{plan_segment, report, SegmentPlan};
use crate::motion::{Problem, State};
use std::collections::{HashMap, VecDeque};

/// Segment plans kept, at most (the oldest go first).
pub const REPLAN_CACHE_SEGMENTS: usize = 4096;

/// The long-lived state of live re-planning: segment plans by their inputs.
#[derive(Debug, Default)]
pub struct Replanner {
    cache: HashMap<String, SegmentPlan>,
    order: VecDeque<String>,
}

impl Replanner {
    /// An empty cache.
    pub fn new() -> Replanner {
        Replanner::default()
    }

    /// How many segment plans are kept.
    pub fn cached(&self) -> usize {
        self.cache.len()
    }

    /// The plan of `req.problem`, re-planning only the segments not planned before.
    ///
    /// Given a problem (without a trajectory) and an optional budget, returns the plan reply
    /// of [`super::plan`] except that `certificate` is `null`, `live` is `true` and
    /// `replanned` lists the segments planned now; such that every segment (decision,
    /// duration, coefficients, reason) is what [`super::plan`] gives for the same problem.
    ///
    /// # Errors
    /// As [`super::plan`]; a failed request leaves the cache as it was, apart from the
    /// segments planned before the failure.
    pub fn replan(&mut self, req: &PlanRequest) -> Result<PlanReply, ApiError> {
        let budget = budget_of(req.budget);
        let v = problem_value(&req.problem)?;
        let p = load_problem(&v, &budget)?;
        let err = |e: crate::error::Error| ApiError::from_error(&e, None);
        if p.coupled() {
            // Shared waypoint unknowns couple the segments: no segment is independent, so the
            // whole problem is planned (as plan does, without its certificate).
            let out = crate::motion::plan::plan(&p, &budget).map_err(err)?;
            let n = out.segments.len();
            let plans = out.segments.into_iter().map(|s| s.plan).collect();
            let out = report(&p, plans, false, &budget).map_err(err)?;
            let mut reply = PlanReply::new(&p, out, 0).map_err(err)?;
            reply.live = Some(true);
            reply.replanned = Some((0..n).collect());
            reply.steps = budget.spent();
            return Ok(reply);
        }
        let settings = settings_key(&p);
        let states = p.states();
        let mut plans = Vec::with_capacity(p.segment_count());
        let mut replanned = Vec::new();
        for i in 0..p.segment_count() {
            budget.spend("planning", 1).map_err(|e| err(e.into()))?;
            let choice = p.family_parameters.iter().find(|c| c.segment == i).map(|c| c.values.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","));
            let key = format!("{}|{}", segment_key(&settings, states[i], states[i + 1], p.durations[i].as_ref()), choice.unwrap_or_default());
            let plan = match self.cache.get(&key) {
                // The index is the segment's place in this problem, not where it was planned.
                Some(hit) => SegmentPlan { index: i, ..hit.clone() },
                None => {
                    let fresh = plan_segment(&p, i, states[i], states[i + 1], &budget).map_err(err)?;
                    replanned.push(i);
                    self.keep(key, fresh.clone());
                    fresh
                }
            };
            plans.push(plan);
        }
        let out = report(&p, plans, false, &budget).map_err(err)?;
        let mut reply = PlanReply::new(&p, out, 0).map_err(err)?;
        reply.live = Some(true);
        reply.replanned = Some(replanned);
        reply.steps = budget.spent();
        Ok(reply)
    }

    fn keep(&mut self, key: String, plan: SegmentPlan) {
        if self.cache.len() >= REPLAN_CACHE_SEGMENTS {
            if let Some(old) = self.order.pop_front() {
                self.cache.remove(&old);
            }
        }
        self.order.push_back(key.clone());
        self.cache.insert(key, plan);
    }
}

/// Everything a segment's plan depends on besides its end states and duration: the problem's
/// canonical JSON without the states and durations.
fn settings_key(p: &Problem) -> String {
    let mut v = p.to_json();
    if let Some(m) = v.as_object_mut() {
        for k in ["start", "goal", "waypoints", "durations"] {
            m.remove(k);
        }
    }
    v.to_string()
}

fn segment_key(settings: &str, from: &State, to: &State, duration: Option<&crate::arith::Rat>) -> String {
    let state = |s: &State| s.derivs.iter().map(|d| d.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",")).collect::<Vec<_>>().join(";");
    let d = duration.map(|t| t.to_string()).unwrap_or_default();
    format!("{settings}|{}|{}|{d}", state(from), state(to))
}
