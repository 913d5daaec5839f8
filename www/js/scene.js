// The scene being edited: the problem file (exact numbers as text), which obstacles are hidden
// and which point is selected, with the edits the page makes to it. No DOM: tested with
// node --test. Fixed durations follow added, removed and reordered points (settings.js).
import { add, mul, parseRat, rat, toText } from './rational.js';
import { durationsAfterEdit } from './settings.js';

export class Scene {
  constructor(problem, { hide = [] } = {}) {
    this.load(problem, { hide });
  }
  /** Another scene (a file, a link, an example): nothing hidden but `hide`, nothing selected. */
  load(problem, { hide = [] } = {}) {
    this.problem = problem;
    this.hidden = new Set(hide);
    this.selected = -1;
  }

  dimension() {
    const p = this.problem;
    return Number.isInteger(p.dimension) ? p.dimension : Array.isArray(p.start?.position) ? p.start.position.length : 2;
  }
  /** The position variables, one per axis. */
  variables() {
    return Array.isArray(this.problem.variables) ? this.problem.variables.map(String) : ['x', 'y', 'z'].slice(0, this.dimension());
  }
  /** Start, waypoints, goal (the problem's own objects). */
  points() {
    const p = this.problem;
    return [p.start, ...(Array.isArray(p.waypoints) ? p.waypoints : []), p.goal];
  }
  /** "start", "waypoint 2", "goal": point `i` of `points()`, in words. */
  pointName(i, n = this.points().length) {
    return i === 0 ? 'start' : i === n - 1 ? 'goal' : `waypoint ${i}`;
  }
  /** The solver operation for a solve of this kind: a trajectory is verified; a live solve re-plans. */
  solveOp(kind) {
    return this.problem.trajectory ? 'verify' : kind === 'live' ? 'replan' : 'plan';
  }

  // ----- edits (each returns what the page must update) ---------------------------------------
  /** Sets axis `a` of point `i` (text, already exact). */
  setCoordinate(i, a, text) {
    const p = this.points()[i];
    p.position = Array.isArray(p.position) ? [...p.position] : [];
    p.position[a] = text;
  }
  /** The chain's length (the problem's `integrators`, 2 when left out). */
  integrators() {
    return Number.isInteger(this.problem.integrators) ? this.problem.integrators : 2;
  }
  /**
   * The derivative fields a point has in this chain: [['velocity', 'v'], ['higher 0', 'a'], ...]
   * (1 integrator: none; 3: velocity and acceleration; 4: and jerk).
   */
  derivativeFields() {
    const n = this.integrators();
    return [['velocity', 'v'], ['higher 0', 'a'], ['higher 1', 'j']].slice(0, Math.max(0, n - 1));
  }
  /** Axis `a` of derivative field `field` ('velocity' or 'higher k') of point `i`, as text ('' when left out: 0). */
  derivative(i, field, a) {
    const p = this.points()[i];
    const v = field === 'velocity' ? p?.velocity : p?.higher?.[Number(field.split(' ')[1])];
    return Array.isArray(v) && v[a] !== undefined ? String(v[a]) : '';
  }
  /**
   * Sets axis `a` of a derivative field of point `i` to `text` (exact; '' is 0). A vector that
   * is all zero is left out of the file again (the solver's default), so is an all-zero `higher`.
   */
  setDerivative(i, field, a, text) {
    const p = this.points()[i];
    // Under `continuity` a waypoint field left out is free (shared by its two segments), so a
    // typed 0 must stay in the file: only clearDerivative leaves it out then.
    const keep = this.sharedWhenEmpty(i, field);
    const n = this.dimension();
    const zero = (x) => x === undefined || x === null || /^\s*[+-]?0*(\.0*)?\s*$/.test(String(x)) || String(x).trim() === '';
    const fill = (v) => Array.from({ length: n }, (_, k) => (Array.isArray(v) && v[k] !== undefined ? String(v[k]) : '0'));
    if (field === 'velocity') {
      const v = fill(p.velocity);
      v[a] = String(text).trim() || '0';
      if (v.every(zero) && !keep) delete p.velocity; else p.velocity = v;
      return;
    }
    const k = Number(field.split(' ')[1]);
    const h = Array.from({ length: this.integrators() - 2 }, (_, j) => fill(p.higher?.[j]));
    h[k][a] = String(text).trim() || '0';
    if (h.every((v) => v.every(zero)) && !keep) delete p.higher; else p.higher = h;
  }
  /**
   * Whether derivative field `field` ('velocity', 'higher k') of point `i` left out of the file
   * is a free unknown shared by the waypoint's two segments: under "continuity" velocity (the
   * velocity) or acceleration (the velocity and, for 3+ integrators, the acceleration: the
   * solver's Problem::shares). Start and goal never.
   */
  sharedWhenEmpty(i, field) {
    const n = this.points().length;
    if (i <= 0 || i >= n - 1) return false;
    const order = { velocity: 1, acceleration: 2 }[this.problem.continuity] ?? 0;
    const j = field === 'velocity' ? 1 : 2 + Number(String(field).split(' ')[1] ?? 0);
    return j <= order && j < this.integrators();
  }
  /** Leaves derivative field `field` of point `i` out of the file (under continuity: free). */
  clearDerivative(i, field) {
    const p = this.points()[i];
    if (field === 'velocity') delete p.velocity; else delete p.higher;
  }
  /** Moves point `i` to `q` ([Rat, Rat]) in the drawing plane; other axes keep their values. */
  movePoint(i, q) {
    const pt = this.points()[i];
    if (!pt) return false;
    const pos = Array.isArray(pt.position) ? [...pt.position] : [];
    pos[0] = toText(q[0]);
    if (this.dimension() > 1) pos[1] = toText(q[1]);
    pt.position = pos;
    return true;
  }
  /** A waypoint at `q` ([Rat, Rat]) inside segment `seg` (its third axis from the segment's start); returns its point index. */
  insertWaypoint(seg, q) {
    const pos = [toText(q[0])];
    if (this.dimension() > 1) pos.push(toText(q[1]));
    for (let a = 2; a < this.dimension(); a++) pos.push(String(this.points()[seg]?.position?.[a] ?? '0'));
    this.waypoints().splice(seg, 0, { position: pos });
    this.durationsAfter({ split: seg });
    return seg + 1;
  }
  /** A waypoint halfway along the last segment; returns its point index. */
  appendWaypoint() {
    const list = this.points();
    const a = list[list.length - 2]?.position ?? [], b = list[list.length - 1]?.position ?? [];
    const mid = a.map((x, k) => {
      const p = parseRat(String(x)), q = parseRat(String(b[k] ?? x));
      return p && q ? toText(mul(add(p, q), rat(1, 2))) : String(x);
    });
    this.waypoints().push({ position: mid });
    this.durationsAfter({ split: list.length - 2 });
    return list.length - 1;
  }
  /** Removes waypoint `i` (a point index; start and goal stay); false if `i` is not a waypoint. */
  removeWaypoint(i) {
    const n = this.points().length;
    if (i <= 0 || i >= n - 1) return false;
    this.problem.waypoints.splice(i - 1, 1);
    this.durationsAfter({ merge: i - 1 });
    if (this.problem.waypoints.length === 0) delete this.problem.waypoints;
    return true;
  }
  /** Swaps waypoint `i` (a point index) with its neighbour `i + d` (d = ±1). */
  moveWaypoint(i, d) {
    const w = this.problem.waypoints;
    const j = i - 1 + d;
    [w[i - 1], w[j]] = [w[j], w[i - 1]];
    // The three segments around the two points have new ends.
    const lo = Math.min(i, i + d);
    this.durationsAfter({ free: [lo - 1, lo, lo + 1] });
  }
  waypoints() {
    if (!Array.isArray(this.problem.waypoints)) this.problem.waypoints = [];
    return this.problem.waypoints;
  }
  durationsAfter(edit) {
    if (Array.isArray(this.problem.durations)) this.problem.durations = durationsAfterEdit(this.problem.durations, edit);
  }

  obstacles() {
    if (!Array.isArray(this.problem.obstacles)) this.problem.obstacles = [];
    return this.problem.obstacles;
  }
  /** Adds an obstacle; `region` is written in x and y and renamed to the scene's variables. */
  addObstacle(name, region) {
    this.obstacles().push({ name, region: renameAxes(region, this.variables()) });
    return this.problem.obstacles.length - 1;
  }
  /** "disk 3": the next free name for an obstacle drawn with the `kind` tool. */
  nextName(kind) {
    return `${kind} ${this.obstacles().filter((o) => String(o?.name ?? '').startsWith(kind)).length + 1}`;
  }
  /** Removes obstacle `i`; the hidden ones keep their obstacles. */
  removeObstacle(i) {
    this.problem.obstacles.splice(i, 1);
    if (this.problem.obstacles.length === 0) delete this.problem.obstacles;
    this.hidden = new Set([...this.hidden].filter((h) => h !== i).map((h) => (h > i ? h - 1 : h)));
  }
  setHidden(i, on) {
    if (on) this.hidden.add(i); else this.hidden.delete(i);
  }
  setWorkspace(text) {
    if (String(text).trim()) this.problem.workspace = text; else delete this.problem.workspace;
  }

  /** The text of the problem field an error names (`obstacles[1].region`), or null if it is not text. */
  fieldText(field) {
    if (typeof field !== 'string' || !field) return null;
    let v = this.problem;
    for (const part of field.split('.')) {
      const m = /^([A-Za-z_]+)((?:\[\d+\])*)$/.exec(part);
      if (!m) return null;
      v = v?.[m[1]];
      for (const idx of m[2].matchAll(/\[(\d+)\]/g)) v = v?.[Number(idx[1])];
    }
    return typeof v === 'string' ? v : null;
  }
}

/**
 * A new scene from `problem`: its settings (dimension, variables, integrators, input degree,
 * initial acceleration, bounds) with a start at the origin and a goal at (4, 3) (other axes 0),
 * nothing else: no waypoints, obstacles, workspace, durations or trajectory.
 */
export function blankProblem(problem) {
  const keep = ['version', 'dimension', 'variables', 'integrators', 'input_degree', 'initial_acceleration', 'velocity_bounds', 'acceleration_bounds'];
  const out = {};
  for (const k of keep) if (problem?.[k] !== undefined) out[k] = structuredClone(problem[k]);
  const n = new Scene(problem).dimension();
  out.start = { position: Array.from({ length: n }, () => '0') };
  out.goal = { position: ['4', '3', '0'].slice(0, n) };
  return out;
}

/** A region written in x and y, in the variables `vars` (x -> vars[0], y -> vars[1]). */
export function renameAxes(region, vars) {
  if (vars[0] === 'x' && vars[1] === 'y') return region;
  return region.replace(/\bx\b/g, '\u0000').replace(/\by\b/g, vars[1]).replace(/\u0000/g, vars[0]);
}

/**
 * What an error's field names, for marking the inputs that hold it: {kind: 'point', index,
 * axis?} (index into start, waypoints, goal of `pointCount` points), {kind: 'bounds', key,
 * axis?}, {kind: 'durations'}, {kind: 'budget'}, {kind: 'obstacleName', index}, {kind:
 * 'obstacleRegion', index}, {kind: 'workspace'}, {kind: 'pointDerivative', index, field:
 * 'velocity' | 'higher' | 'higher k', axis?}, {kind: 'setting', key} (integrators, input_degree,
 * initial_acceleration, continuity), {kind: 'family', index?} (family_parameters), or null.
 */
export function fieldTarget(field, pointCount) {
  if (typeof field !== 'string') return null;
  let m = /^(start|goal|waypoints\[(\d+)\])\.position(?:\[(\d+)\])?/.exec(field);
  if (m) return { kind: 'point', index: m[1] === 'start' ? 0 : m[1] === 'goal' ? pointCount - 1 : Number(m[2]) + 1, axis: m[3] === undefined ? undefined : Number(m[3]) };
  // A point's velocity (or a higher derivative: the list's `a`, `j` fields): 'velocity' or 'higher k'.
  m = /^(start|goal|waypoints\[(\d+)\])\.(velocity|higher(?:\[(\d+)\])?)(?:\[(\d+)\])?/.exec(field);
  if (m) {
    const deriv = m[3] === 'velocity' ? 'velocity' : m[4] === undefined ? 'higher' : `higher ${m[4]}`;
    return { kind: 'pointDerivative', index: m[1] === 'start' ? 0 : m[1] === 'goal' ? pointCount - 1 : Number(m[2]) + 1, field: deriv, axis: m[5] === undefined ? undefined : Number(m[5]) };
  }
  if (/^(integrators|input_degree|initial_acceleration|continuity)$/.test(field)) return { kind: 'setting', key: field };
  m = /^family_parameters(?:\[(\d+)\])?/.exec(field);
  if (m) return { kind: 'family', index: m[1] === undefined ? undefined : Number(m[1]) };
  m = /^(velocity_bounds|acceleration_bounds)(?:\[(\d+)\])?/.exec(field);
  if (m) return { kind: 'bounds', key: m[1], axis: m[2] === undefined ? undefined : Number(m[2]) };
  if (/^durations/.test(field)) return { kind: 'durations' };
  if (/^budget/.test(field)) return { kind: 'budget' };
  m = /^obstacles\[(\d+)\]\.(name|region)$/.exec(field);
  if (m) return { kind: m[2] === 'name' ? 'obstacleName' : 'obstacleRegion', index: Number(m[1]) };
  if (field === 'workspace') return { kind: 'workspace' };
  return null;
}
