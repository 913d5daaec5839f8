// Live re-solving while a waypoint is dragged. The problem file fixes the full state at every
// waypoint (a velocity left out is 0, and so on), so its segments are independent problems:
// the same bounds, workspace and obstacles, one start and one goal each. While dragging, the
// worker plans only the segments whose ends changed (the others come from a cache) and joins the
// per-segment plans into one plan-shaped reply, marked `live: true` and without the whole-problem
// certificate; when the drag ends the page runs the full `plan`, which is the answer of record.
import { add, parseRat, toText } from './rational.js';

/** The single-segment problems of a problem (same order as its segments). */
export function splitProblem(problem) {
  const pts = [problem.start, ...(Array.isArray(problem.waypoints) ? problem.waypoints : []), problem.goal];
  const out = [];
  for (let i = 0; i + 1 < pts.length; i++) {
    const p = { ...problem, start: pts[i], goal: pts[i + 1] };
    delete p.waypoints;
    delete p.trajectory;
    if (Array.isArray(problem.durations)) p.durations = [problem.durations[i] ?? null];
    out.push(p);
  }
  return out;
}

/** Joins single-segment plans (in order) into one plan-shaped reply. */
export function joinPlans(parts) {
  const segments = parts.map((p, i) => ({ ...p.segments[0], index: i }));
  const infeasibleAt = parts.findIndex((p) => p.feasible === false);
  const unknownAt = parts.findIndex((p) => p.feasible === null);
  const feasible = infeasibleAt >= 0 ? false : unknownAt >= 0 ? null : true;
  let reason;
  let infeasibility = null;
  if (infeasibleAt >= 0) {
    const r = String(parts[infeasibleAt].reason ?? '').replace(/segment 0 /, `segment ${infeasibleAt} `);
    reason = r;
    const inf = parts[infeasibleAt].infeasibility;
    infeasibility = inf ? { ...inf, segment: infeasibleAt } : null;
  } else if (unknownAt >= 0) {
    reason = String(parts[unknownAt].reason ?? '').replace(/segment 0 /, `segment ${unknownAt} `);
  } else {
    reason = `feasible: a trajectory of ${parts.length} segment(s), each decided exactly (live preview; Solve gives the whole-problem certificate)`;
  }
  let total = parseRat('0');
  for (const s of segments) {
    const d = parseRat(String(s.duration ?? ''));
    if (!d) { total = null; break; }
    total = add(total, d);
  }
  return {
    version: 1, feasible, reason, live: true,
    total_duration: feasible === true && total ? toText(total) : null,
    infeasibility, certificate: null, segments,
    steps: parts.reduce((n, p) => n + (p.steps ?? 0), 0),
  };
}
