// The page: a scene editor around the workspace canvas, solving in the worker, the results, the
// files, and the QE console. All user text (names, formulas, files, fragments) reaches the DOM
// through textContent or input values only; nothing is ever parsed as HTML.
import { SolverClient } from './client.js';
import { CODES, caretLines, formatApiError, formatMs } from './protocol.js';
import { SCENES } from './scenes.js';
import { add, mul, neg, parseRat, rat, sub, toNumber, toText } from './rational.js';
import { compileRegion } from './region.js';
import { boxFormula, diskFormula, ellipseFormula, freeSpot, halfPlaneFormula, polygonFormula } from './shapes.js';
import { approxNumber, decimalOf, fractionParts, shortAlgebraic, stateAt, tidyNumbers, trajectoryCsv, trajectoryJson, trajectoryView, verdictWords } from './format.js';
import { decodeFragment, encodeFragment, parseProblemText } from './state.js';
import { durationsAfterEdit, durationsText, parseBound, parseBudget, parseDurations } from './settings.js';
import { decideWith, parseAtValues, qeDetails } from './qe.js';
import { PALETTE, Workspace } from './ui/workspace.js';
import { drawPlots } from './ui/plot.js';

const $ = (id) => document.getElementById(id);
const DEFAULT_BUDGET = '50000000'; // the solver's default work budget (api::budget_of)
const QE_DEFAULT_BUDGET = '5000000'; // qe's own default (api::QE_DEFAULT_STEPS)
const el = (tag, props = {}, ...children) => {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'text') e.textContent = v;
    else if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k.startsWith('aria') || k.startsWith('data') || k === 'role' || k === 'for' || k === 'title' || k === 'type' || k === 'value' || k === 'placeholder') e.setAttribute(k.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`), v);
    else e[k] = v;
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
};

// ----- state ---------------------------------------------------------------------------------
let problem = structuredClone(SCENES[0].problem);
let hidden = new Set();
let tool = 'select';
let selected = -1;
let result = null; // {op, reply, view}
let ready = false;
const embed = decodeFragment(location.hash).embed;
if (embed) document.body.dataset.embed = '1';

const dimension = () => (Number.isInteger(problem.dimension) ? problem.dimension : Array.isArray(problem.start?.position) ? problem.start.position.length : 2);
const variables = () => (Array.isArray(problem.variables) ? problem.variables.map(String) : ['x', 'y', 'z'].slice(0, dimension()));
const pointList = () => [problem.start, ...(Array.isArray(problem.waypoints) ? problem.waypoints : []), problem.goal];

// ----- the solver ----------------------------------------------------------------------------
const status = $('status');
let pendingAfterReady = true;
// False until this module has run to the end. The boot worker (boot.js) may already be ready when
// the client adopts it, and then onState('ready') runs inside `new SolverClient(...)`, before
// `client` and the rest of the page exist: a solve started there failed on the uninitialised
// bindings. Solves wait for the start instead.
let started = false;
let inflight = null; // {kind, t0}
let queued = null; // 'live' | 'full'
let solveSeq = 0;
let busyTimer = 0;
const client = new SolverClient({
  onState(state, detail) {
    ready = state === 'ready';
    if (state === 'ready') {
      status.textContent = `ready · qeplan ${detail.version}`;
      if (!document.body.dataset.readyMs) document.body.dataset.readyMs = String(Math.round(performance.now()));
      document.body.dataset.ready = '1';
      if (pendingAfterReady && started) requestSolve('full');
    } else if (state === 'loading') {
      status.textContent = 'loading the solver…';
    } else {
      status.textContent = formatApiError(detail);
    }
    updateButtons();
  },
});

function updateButtons() {
  $('solve').disabled = !ready;
  $('cancel').disabled = !inflight;
}

function busyStatus() {
  if (!inflight) { status.dataset.busy = '0'; return; }
  status.dataset.busy = '1';
  status.textContent = `solving… ${formatMs(performance.now() - inflight.t0)}`;
}

/** Asks for a solve; a request made while one runs waits for it (latest wins; a full solve outranks a live one). */
function requestSolve(kind) {
  if (!ready || !started) { pendingAfterReady = true; return; }
  pendingAfterReady = false;
  if (inflight) { queued = queued === 'full' || kind === 'full' ? 'full' : 'live'; return; }
  runSolve(kind);
}

async function runSolve(kind) {
  const op = problem.trajectory ? 'verify' : kind === 'live' ? 'planLive' : 'plan';
  const request = { problem: structuredClone(problem) };
  const { budget } = parseBudget($('budget').value);
  if (budget) request.budget = budget;
  const mine = ++solveSeq;
  const t0 = performance.now();
  inflight = { kind, t0 };
  updateButtons();
  clearInterval(busyTimer);
  busyTimer = setInterval(busyStatus, 100);
  if (kind === 'full') setVerdict('busy', 'solving…', '');
  let answer = null;
  let failure = null;
  try {
    answer = await client.request(op, request);
  } catch (error) {
    failure = error;
  }
  clearInterval(busyTimer);
  inflight = null;
  status.dataset.busy = '0';
  // Start the next solve (latest wins) before drawing this one, so the worker computes while
  // the page draws: that is what keeps a drag at tens of verdicts per second.
  const next = queued;
  queued = null;
  if (next) requestSolve(next);
  if (failure) {
    showError(failure);
    $('verdict-time').textContent = `after ${formatMs(performance.now() - t0)}`;
    if (!inflight) status.textContent = failure.code === CODES.cancelled ? 'cancelled · the solver was restarted' : 'ready';
  } else {
    const { result: reply, ms } = answer;
    showResult(op, reply, request.problem);
    const total = performance.now() - t0;
    document.body.dataset.solveToPlotMs = total.toFixed(2);
    if (!document.body.dataset.firstVerdictMs) document.body.dataset.firstVerdictMs = String(Math.round(performance.now()));
    $('verdict-time').textContent = `${reply.live ? 'live preview, ' : ''}solved in ${formatMs(ms)} · to the plot ${formatMs(total)}`;
    if (!inflight) status.textContent = `ready · last solve ${formatMs(total)}`;
  }
  document.body.dataset.solveSeq = String(mine);
  updateButtons();
}

// ----- results -------------------------------------------------------------------------------
function setVerdict(kind, word, reason) {
  $('verdict').dataset.verdict = kind;
  $('verdict-word').textContent = word;
  // The same word at the top of the page: below the canvas the banner is off the first screen on
  // small displays. A link to the banner (its reason), not a second live region.
  const chip = $('verdict-chip');
  chip.dataset.verdict = kind;
  chip.hidden = kind === 'none';
  chip.textContent = word;
  chip.setAttribute('aria-label', `verdict: ${word}; go to the reason`);
  $('verdict-reason').textContent = reason;
  for (const id of ['verdict-caret', 'verdict-hint']) { $(id).hidden = true; $(id).replaceChildren(); }
}

function showError(error) {
  const e = error.apiError ?? { code: CODES.internalError, message: String(error) };
  $('results').dataset.stale = result ? '1' : '0'; // the plots and table are of the last good solve
  // The canvas must not keep the last good solve's verdict colours and "first contact" mark under
  // an error banner: the path goes back to the unsolved dashed line, and the exports (of a scene
  // that is no longer the one shown) wait for the next good solve.
  setPlaying(false);
  ws.setResult(null);
  ws.setRobot(null);
  for (const id of ['export-traj', 'export-csv', 'copy-result']) $(id).disabled = true;
  $('play').disabled = $('time').disabled = true;
  const word = e.code === CODES.cancelled ? 'cancelled' : e.code === 'budget_exceeded' ? 'budget exceeded' : e.code.replace(/_/g, ' ');
  // The worker's own message for a cancel is the bare word 'cancelled': say what happened and what next.
  const reason = e.code === CODES.cancelled && e.message === 'cancelled'
    ? 'You stopped this solve; the solver was restarted and is ready. Press Solve (Ctrl+Enter) to run it again.'
    : formatApiError(e, { hint: false });
  setVerdict(e.code === CODES.cancelled ? 'unknown' : 'error', word, reason);
  $('time-out').textContent = 't = 0';
  const hint = typeof e.hint === 'string' && e.hint ? e.hint
    : e.code === 'budget_exceeded' ? `raise the work budget under Settings (empty: the default ${DEFAULT_BUDGET} steps), or simplify the scene` : '';
  if (hint) { $('verdict-hint').textContent = `hint: ${hint}`; $('verdict-hint').hidden = false; }
  const source = fieldText(e.field);
  if (source !== null) {
    const c = caretLines(source, e);
    if (c) {
      $('verdict-caret').replaceChildren(document.createTextNode(`${c.line}\n`), el('span', { class: 'marker', text: c.marker }));
      $('verdict-caret').hidden = false;
    }
  }
  markSolverField(e.field);
  const m = /^obstacles\[(\d+)\]\.region$/.exec(e.field ?? '');
  if (m) showRegionError(Number(m[1]), e);
  if (e.field === 'workspace') showSourceError($('workspace-error'), problem.workspace ?? '', e);
}

/**
 * The inputs of the field an error names (`goal.position[1]`, `waypoints[0].position`,
 * `velocity_bounds[1]`, `durations[2]`, `obstacles[0].name`), marked invalid until the next
 * good solve, so an imported file's mistake is also shown where it can be fixed.
 */
function solverFieldInputs(field) {
  if (typeof field !== 'string') return [];
  const n = pointList().length;
  let m = /^(start|goal|waypoints\[(\d+)\])\.position(?:\[(\d+)\])?/.exec(field);
  if (m) {
    const i = m[1] === 'start' ? 0 : m[1] === 'goal' ? n - 1 : Number(m[2]) + 1;
    const row = $('points').children[i];
    return row ? [...row.querySelectorAll(m[3] === undefined ? 'input[data-axis]' : `input[data-axis="${m[3]}"]`)] : [];
  }
  m = /^(velocity_bounds|acceleration_bounds)(?:\[(\d+)\])?/.exec(field);
  if (m) return [...$('bounds').querySelectorAll(`[data-key="${m[1]}"]${m[2] === undefined ? '' : `[data-axis="${m[2]}"]`}`)];
  if (/^durations/.test(field)) return [$('durations')];
  if (/^budget/.test(field)) return [$('budget')];
  m = /^obstacles\[(\d+)\]\.name/.exec(field);
  if (m) return [...($('obstacles').children[Number(m[1])]?.querySelectorAll('.oname') ?? [])];
  if (field === 'workspace') return [$('workspace-formula')];
  return [];
}
function markSolverField(field) {
  for (const input of solverFieldInputs(field)) { input.setAttribute('aria-invalid', 'true'); input.dataset.solverInvalid = '1'; }
}
function clearSolverFields() {
  for (const input of document.querySelectorAll('[data-solver-invalid]')) { input.removeAttribute('aria-invalid'); delete input.dataset.solverInvalid; }
}

function fieldText(field) {
  if (typeof field !== 'string' || !field) return null;
  let v = problem;
  for (const part of field.split('.')) {
    const m = /^([A-Za-z_]+)((?:\[\d+\])*)$/.exec(part);
    if (!m) return null;
    v = v?.[m[1]];
    for (const idx of m[2].matchAll(/\[(\d+)\]/g)) v = v?.[Number(idx[1])];
  }
  return typeof v === 'string' ? v : null;
}

// A position as the canvas draws it: [x, y], with y = 0 in 1-D.
const parsePos = (pos) => (Array.isArray(pos) && pos.length ? [approxNumber(String(pos[0])), pos.length > 1 ? approxNumber(String(pos[1])) : 0] : null);

function showResult(op, reply, sentProblem) {
  const t0 = performance.now();
  showResultInner(op, reply, sentProblem);
  ws.stats.results++;
  ws.stats.resultMs += performance.now() - t0;
}

function showResultInner(op, reply, sentProblem) {
  clearSolverFields();
  let view, decisions, contact = null, marks = [];
  if (op === 'verify') {
    view = trajectoryView(sentProblem.trajectory?.segments);
    decisions = view.segments.map((_, i) => ((reply.violations ?? []).some((v) => v.segment === i && v.time) ? 'infeasible' : 'feasible'));
    marks = (reply.violations ?? []).map((v) => parsePos(v.position)).filter(Boolean);
    const n = (reply.violations ?? []).length;
    const first = reply.violations?.[0];
    setVerdict(reply.ok ? 'feasible' : 'infeasible', reply.ok ? 'certified' : `${n} violation${n === 1 ? '' : 's'}`,
      reply.ok ? 'The trajectory meets every condition of the problem, checked exactly for all times.' : `The trajectory breaks the problem's conditions. First: ${tidyNumbers(first?.message ?? '')}`);
  } else {
    view = trajectoryView(reply.segments);
    decisions = (reply.segments ?? []).map((s) => s.decision ?? 'none');
    const inf = reply.infeasibility;
    if (inf?.first_contact?.position) contact = parsePos(inf.first_contact.position);
    const { verdict, words } = verdictWords(reply);
    setVerdict(verdict, verdict, words);
  }
  result = { op, reply, view, problem: sentProblem };
  // A live preview leaves the plots and the table of the last full solve: say so.
  $('results').dataset.stale = reply.live ? '1' : '0';
  ws.setResult({ segments: view.segments, decisions, contact, marks });
  if (ws.frame) { cancelAnimationFrame(ws.frame); ws.frame = 0; }
  ws.draw();
  // While dragging, the plots and the table wait for the full plan that follows the release.
  if (!reply.live) {
    setupAnimation();
    renderTable();
  }
  for (const id of ['export-traj', 'export-csv', 'copy-result']) $(id).disabled = false;
  $('export-traj').disabled = $('export-csv').disabled = view.segments.every((s) => !s);
}

function bounds() {
  const f = (b) => (Array.isArray(b) ? b.map((ax) => (Array.isArray(ax) ? ax.map((v) => approxNumber(String(v))) : null)) : []);
  return { vel: f(problem.velocity_bounds), acc: f(problem.acceleration_bounds) };
}

let animTime = 0;
function renderPlots() {
  drawPlots($('plot'), result?.view, { bounds: bounds(), names: variables(), time: result ? animTime : null });
}

function exactCell(exact, approx) {
  const parts = fractionParts(exact);
  const main = parts.kind === 'fraction'
    // Drawn stacked; the hidden slash keeps "51/16" for copying and for screen readers.
    ? el('span', { class: 'exact' }, parts.sign, el('span', { class: 'frac-v' }, el('span', { text: parts.num }), el('span', { class: 'slash', text: '/' }), el('span', { text: parts.den })))
    : el('span', { class: 'exact', text: shortAlgebraic(parts.text, 40), title: String(exact ?? '') });
  const dec = decimalOf(exact, approx);
  return el('td', {}, main, dec && dec !== String(exact) ? el('span', { class: 'dec', text: dec }) : null);
}

/**
 * A "copy" button for `what` (its accessible name: "copy the coefficients of segment 0", not a
 * row of identical "copy"s), announcing the outcome in the visible tab's status line.
 */
function copyButton(label, text, what = '') {
  const b = el('button', { type: 'button', class: 'icon', text: label, ariaLabel: what ? `copy ${what}` : 'copy' });
  b.addEventListener('click', () => copyText(typeof text === 'function' ? text() : text, b, what));
  return b;
}

function renderTable() {
  const body = $('segments').querySelector('tbody');
  body.replaceChildren();
  const list = $('violations');
  list.replaceChildren();
  if (!result) return;
  const names = variables();
  const segs = result.op === 'verify' ? result.problem.trajectory?.segments ?? [] : result.reply.segments ?? [];
  const pts = pointList();
  segs.forEach((s, i) => {
    const from = s.from ?? pts[i]?.position ?? [];
    const to = s.to ?? pts[i + 1]?.position ?? [];
    const lines = [];
    for (const [k, label] of [['position', 'position'], ['velocity', 'velocity'], ['input', 'input']]) {
      if (Array.isArray(s[k])) s[k].forEach((c, a) => lines.push(`${label} ${names[a] ?? a}: [${c.join(', ')}]`));
    }
    const coefText = lines.join('\n');
    const ps = s.parameter_set;
    const det = el('details', {}, el('summary', { text: 'coefficients (lowest degree first, local time)' }),
      el('pre', { text: coefText }), copyButton('copy', coefText, `the coefficients of segment ${i}`),
      ps ? el('p', { text: `parameter set (${ps.exact ? 'exact' : 'not exact'}): ${ps.variables ?? ''}` }) : null,
      ps ? el('pre', { text: ps.formula }) : null, ps ? copyButton('copy', ps.formula, `the parameter set of segment ${i}`) : null,
      s.reason ? el('p', { text: s.reason }) : null);
    const pattern = result.op === 'verify' ? `${s.pattern ?? ''} (actual ${result.reply.patterns?.[i] ?? '?'})` : s.pattern ?? '';
    body.append(el('tr', { dataDecision: s.decision ?? '' },
      el('td', { text: String(i) }),
      el('td', { text: `(${from.join(', ')}) → (${to.join(', ')})` }),
      el('td', { text: s.decision ?? ((result.reply.violations ?? []).some((v) => v.segment === i) ? 'violations' : 'checks hold') }),
      el('td', { class: 'exact', text: pattern }),
      exactCell(s.duration, s.duration_approx),
      s.min_duration ? exactCell(s.min_duration.exact, s.min_duration.approx) : el('td', { text: '—' }),
      el('td', {}, det)));
  });
  const items = result.op === 'verify' ? result.reply.violations ?? [] : result.reply.infeasibility ? [result.reply.infeasibility] : [];
  for (const v of items) {
    const t = v.global_time ?? v.time ?? v.first_contact?.time;
    const when = t ? ` — at t ≈ ${t.approx}` : '';
    const worst = v.worst ? ` — worst ${v.worst.exact}` : '';
    list.append(el('li', { text: tidyNumbers(`${v.constraint}: ${v.message}${when}${worst}`) }));
  }
  if (result.reply.why_no_duration_fixes_it) list.append(el('li', { text: result.reply.why_no_duration_fixes_it }));
}

// ----- animation -----------------------------------------------------------------------------
let playing = false;
let lastFrame = 0;
function setupAnimation() {
  const total = result?.view?.total ?? 0;
  $('play').disabled = $('time').disabled = !(total > 0);
  animTime = Math.min(animTime, total);
  updateRobot();
}
function updateSlice() {
  $('slice').hidden = dimension() < 3;
  if (dimension() >= 3) $('slice').textContent = `3-D scene: the canvas shows the ${variables()[0]}–${variables()[1]} plane; regions are cut at ${variables()[2]} ≈ ${ws.host.zSlice().toFixed(2)} (the robot's height)`;
}
function updateRobot() {
  updateSlice();
  const total = result?.view?.total ?? 0;
  if (!(total > 0)) { ws.setRobot(null); $('time-out').textContent = 't = 0'; return; }
  const s = stateAt(result.view, animTime);
  // At t = 0 the robot would hide the start marker: it appears once the animation runs or is scrubbed.
  ws.setRobot(animTime > 0 || playing ? s : null);
  $('time').value = String(Math.round((animTime / total) * 1000));
  const names = variables();
  $('time-out').textContent = `t ≈ ${animTime.toFixed(2)} · ${s.pos.map((p, a) => `${names[a]} ≈ ${p.toFixed(2)}`).join(', ')}`;
  renderPlots();
}
function tick(now) {
  if (!playing) return;
  const total = result?.view?.total ?? 0;
  const speed = total / Math.min(Math.max(total, 3), 8); // trajectory seconds per wall second
  animTime += ((now - lastFrame) / 1000) * speed;
  lastFrame = now;
  if (animTime >= total) { animTime = total; setPlaying(false); }
  updateRobot();
  if (playing) requestAnimationFrame(tick);
}
function setPlaying(on) {
  playing = on;
  $('play').textContent = on ? '❚❚' : '▶';
  $('play').setAttribute('aria-label', on ? 'pause' : 'play');
  if (on) {
    if (animTime >= (result?.view?.total ?? 0)) animTime = 0;
    lastFrame = performance.now();
    requestAnimationFrame(tick);
  }
}
$('play').addEventListener('click', () => setPlaying(!playing));
$('time').addEventListener('input', () => {
  setPlaying(false);
  animTime = (Number($('time').value) / 1000) * (result?.view?.total ?? 0);
  updateRobot();
});

// ----- the canvas ----------------------------------------------------------------------------
const TOOLS = [
  ['select', 'Move / pan', 'drag a point to move it; drag elsewhere to pan; wheel zooms'],
  ['waypoint', 'Waypoint', 'click to add a waypoint on the nearest segment; drag to move'],
  ['disk', 'Disk', 'press at the centre, drag to the radius'],
  ['box', 'Box', 'drag from one corner to the opposite one'],
  ['ellipse', 'Ellipse', 'press at the centre, drag to a corner of its bounding box'],
  ['halfplane', 'Half-plane', 'drag along the boundary line; the obstacle is on the left of the drag'],
  ['polygon', 'Polygon', 'click the corners; click the first corner, double-click or press Enter to close'],
];
function renderTools() {
  const box = $('tools');
  box.replaceChildren(...TOOLS.map(([id, label, hint]) => el('button', {
    type: 'button', role: 'radio', ariaChecked: String(id === tool), dataTool: id, text: label, title: hint, tabIndex: id === tool ? 0 : -1,
    onclick: () => setTool(id),
  })));
}
function setTool(id) {
  tool = id;
  for (const b of $('tools').children) { b.setAttribute('aria-checked', String(b.dataset.tool === id)); b.tabIndex = b.dataset.tool === id ? 0 : -1; }
  // The shape tools need a pointer; say where the keyboard way is.
  $('tool-hint').textContent = TOOLS.find((t) => t[0] === id)[2] + (['select', 'waypoint'].includes(id) ? '' : ' (without a mouse: "Add a formula" in the obstacle list)');
  ws.poly = [];
  ws.render();
}
$('tools').addEventListener('keydown', (e) => {
  const i = TOOLS.findIndex((t) => t[0] === tool);
  const d = e.key === 'ArrowRight' || e.key === 'ArrowDown' ? 1 : e.key === 'ArrowLeft' || e.key === 'ArrowUp' ? -1 : 0;
  if (!d) return;
  e.preventDefault();
  setTool(TOOLS[(i + d + TOOLS.length) % TOOLS.length][0]);
  $('tools').querySelector('[aria-checked=true]').focus();
});

const snapStep = () => parseRat($('snap').value) ?? parseRat('1/4');

const ws = new Workspace($('workspace'), {
  problem: () => problem,
  variables,
  hidden: () => hidden,
  tool: () => tool,
  snapStep,
  closed: () => $('closed').checked,
  zSlice: () => (dimension() > 2 ? (ws?.robot?.pos?.[2] ?? approxNumber(String(problem.start?.position?.[2] ?? '0'))) : 0),
  movePoint(i, q, phase) {
    if (q) {
      const list = pointList();
      const pt = list[i];
      if (!pt) return;
      const pos = Array.isArray(pt.position) ? [...pt.position] : [];
      pos[0] = toText(q[0]);
      if (dimension() > 1) pos[1] = toText(q[1]);
      pt.position = pos;
      updatePointRow(i);
    }
    // While dragging the banner changes tens of times a second: a screen reader would read every
    // live preview. aria-busy holds the announcements until the full solve after the release.
    if (phase === 'drag') $('verdict').setAttribute('aria-busy', 'true'); else $('verdict').removeAttribute('aria-busy');
    edited(phase === 'drag' ? 'live' : 'full', phase === 'key' ? 150 : 0);
  },
  addPoint(seg, q) {
    const pos = [toText(q[0])];
    if (dimension() > 1) pos.push(toText(q[1]));
    for (let a = 2; a < dimension(); a++) pos.push(String(pointList()[seg]?.position?.[a] ?? '0'));
    problem.waypoints = Array.isArray(problem.waypoints) ? problem.waypoints : [];
    problem.waypoints.splice(seg, 0, { position: pos });
    pointsChanged({ split: seg });
    renderPoints();
    edited('live', 0);
    return seg + 1;
  },
  removePoint(i) { removePoint(i); },
  select(i) { selected = i; markSelected(); },
  addObstacle(kind, shape) { addShape(kind, shape); },
  cursor(text) { $('cursor').textContent = text; },
  hint(text) { $('tool-hint').textContent = text; },
});

function addShape(kind, shape) {
  const closed = $('closed').checked;
  let region;
  try {
    if (kind === 'disk') {
      const r = Math.hypot(toNumber(sub(shape.b[0], shape.a[0])), toNumber(sub(shape.b[1], shape.a[1])));
      const step = snapStep();
      const rr = mul(rat(Math.max(1, Math.round(r / toNumber(step)))), step); // the radius, on the snap grid
      region = diskFormula(shape.a, rr, closed);
    } else if (kind === 'box') region = boxFormula(shape.a, shape.b, closed);
    else if (kind === 'ellipse') {
      const abs = (r) => (r.n < 0n ? neg(r) : r);
      region = ellipseFormula(shape.a, abs(sub(shape.b[0], shape.a[0])), abs(sub(shape.b[1], shape.a[1])), closed);
    } else if (kind === 'halfplane') region = halfPlaneFormula(shape.a, shape.b, closed);
    else if (kind === 'polygon') region = polygonFormula(shape.points, closed);
  } catch (e) {
    $('tool-hint').textContent = `no obstacle: ${e.message}`;
    return;
  }
  const vars = variables();
  if (vars[0] !== 'x' || vars[1] !== 'y') region = region.replace(/\bx\b/g, '\u0000').replace(/\by\b/g, vars[1]).replace(/\u0000/g, vars[0]);
  problem.obstacles = Array.isArray(problem.obstacles) ? problem.obstacles : [];
  const n = problem.obstacles.filter((o) => String(o?.name ?? '').startsWith(kind)).length + 1;
  problem.obstacles.push({ name: `${kind} ${n}`, region });
  // A polygon's formula can be long: the hint line stays short (the list on the right has it all).
  $('tool-hint').textContent = region.length <= 80 ? `added ${kind} ${n}: ${region}` : `added ${kind} ${n} (its exact formula is in the obstacle list)`;
  renderObstacles();
  ws.invalidateRegions();
  edited('full', 0);
}

// ----- editing -------------------------------------------------------------------------------
let editTimer = 0;
/** The scene changed: redraw, update the link, and (live mode) re-solve. */
function edited(kind, delay) {
  // The scene is the user's now: the menu must not keep naming the example (and choosing that
  // example again must fire a change and reload it; a select does not fire for its own value).
  if ($('examples').value) $('examples').value = '';
  ws.render();
  clearTimeout(editTimer);
  if (!$('live').checked) { markOutOfDate(); return; }
  if (delay === 0) requestSolve(kind);
  else editTimer = setTimeout(() => requestSolve(kind), delay);
}

// Live re-solve off: the last verdict is of another scene. It used to stay up as if current.
function markOutOfDate() {
  if ($('verdict').dataset.verdict === 'none') return;
  setVerdict('none', 'not solved', 'The scene changed since the last solve (live re-solve is off): press Solve (Ctrl+Enter).');
  $('verdict-time').textContent = '';
  $('results').dataset.stale = result ? '1' : '0';
  setPlaying(false);
  ws.setResult(null);
  ws.setRobot(null);
  for (const id of ['export-traj', 'export-csv', 'copy-result']) $(id).disabled = true;
}

function pointName(i, n) { return i === 0 ? 'start' : i === n - 1 ? 'goal' : `waypoint ${i}`; }

// Huge scenes (the format allows 10000 waypoints) list the first rows only, so the page stays quick.
const MAX_ROWS = 150;
function renderPoints() {
  pointProblems.clear();
  pointProblem('', null);
  const all = pointList();
  const n = all.length;
  const names = variables();
  const list = n > MAX_ROWS ? all.slice(0, MAX_ROWS) : all;
  $('points').replaceChildren(...list.map((pt, i) => {
    const inputs = names.map((v, a) => {
      const input = el('input', { type: 'text', value: String(pt?.position?.[a] ?? ''), ariaLabel: `${pointName(i, n)} ${v}`, spellcheck: false, dataAxis: String(a) });
      input.addEventListener('input', () => {
        const r = parseRat(input.value);
        input.setAttribute('aria-invalid', String(!r));
        // In words too: a red border alone did not say that the last good value is still used.
        pointProblem(`${pointName(i, n)} ${v}`, r ? null : `${pointName(i, n)} ${v}: "${input.value.trim()}" is not an exact number (write 3, 0.75 or 19/12); the last valid value ${String(pointList()[i]?.position?.[a] ?? '')} is used`);
        if (!r) return;
        const p = pointList()[i];
        p.position = Array.isArray(p.position) ? [...p.position] : [];
        p.position[a] = toText(r);
        edited('full', 250);
      });
      return el('label', { class: 'check' }, el('span', { text: v, ariaHidden: 'true' }), input);
    });
    const wp = i > 0 && i < n - 1;
    const move = (d) => () => {
      const w = problem.waypoints;
      const j = i - 1 + d;
      [w[i - 1], w[j]] = [w[j], w[i - 1]];
      // Waypoints i and i + d swapped: the three segments around them have new ends.
      pointsChanged({ free: [Math.min(i, i + d) - 1, Math.min(i, i + d), Math.min(i, i + d) + 1] });
      renderPoints();
      // Keep the keyboard on the moved point: the same arrow if it can go on, else the other one.
      const row = $('points').children[i + d];
      (row?.querySelector(`[data-move="${d}"]:not(:disabled)`) ?? row?.querySelector('[data-move]:not(:disabled)'))?.focus();
      edited('full', 0);
    };
    return el('li', { ariaCurrent: String(i === selected) },
      // Short visible names (the canvas numbers waypoints the same way); the controls' labels say them in full.
      el('span', { class: 'name', text: i === 0 ? 'start' : i === n - 1 ? 'goal' : `#${i}`, title: pointName(i, n) }), ...inputs,
      wp ? el('button', { type: 'button', class: 'icon', text: '↑', ariaLabel: `move ${pointName(i, n)} earlier`, disabled: i === 1, dataMove: '-1', onclick: move(-1) }) : null,
      wp ? el('button', { type: 'button', class: 'icon', text: '↓', ariaLabel: `move ${pointName(i, n)} later`, disabled: i === n - 2, dataMove: '1', onclick: move(1) }) : null,
      wp ? el('button', { type: 'button', class: 'icon', text: '✕', ariaLabel: `delete ${pointName(i, n)}`, onclick: () => removePoint(i) }) : null,
      el('button', { type: 'button', class: 'icon', text: '◎', ariaLabel: `select ${pointName(i, n)} on the canvas`, onclick: () => { ws.select(i); $('workspace').focus(); } }));
  }));
  if (n > MAX_ROWS) $('points').append(el('li', { class: 'hint', text: `… and ${n - MAX_ROWS} more points up to the goal, not listed (select them on the canvas with N and P, or edit the file)` }));
}
const pointProblems = new Map();
function pointProblem(key, text) {
  if (text) pointProblems.set(key, text); else pointProblems.delete(key);
  const box = $('points-error');
  box.replaceChildren(...[...pointProblems.values()].map((t) => el('span', { class: 'msg', text: t })));
  box.hidden = pointProblems.size === 0;
}
function updatePointRow(i) {
  const row = $('points').children[i];
  if (!row || i >= MAX_ROWS) return;
  const pos = pointList()[i]?.position ?? [];
  const n = pointList().length;
  for (const input of row.querySelectorAll('input[data-axis]')) {
    input.value = String(pos[Number(input.dataset.axis)] ?? '');
    if (input.getAttribute('aria-invalid') === 'true') { input.setAttribute('aria-invalid', 'false'); pointProblem(`${pointName(i, n)} ${variables()[Number(input.dataset.axis)]}`, null); }
  }
}
/** Fixed durations follow an added, removed or reordered point (one entry per segment). */
function pointsChanged(edit) {
  if (!Array.isArray(problem.durations)) return;
  problem.durations = durationsAfterEdit(problem.durations, edit);
  $('durations').value = durationsText(problem.durations);
  $('durations').removeAttribute('aria-invalid');
  settingsProblem('durations', null);
}
function markSelected() {
  [...$('points').children].forEach((li, i) => li.setAttribute('aria-current', String(i === selected)));
}
function removePoint(i) {
  const n = pointList().length;
  if (i <= 0 || i >= n - 1) return;
  problem.waypoints.splice(i - 1, 1);
  pointsChanged({ merge: i - 1 });
  if (problem.waypoints.length === 0) delete problem.waypoints;
  renderPoints();
  edited('full', 0);
}
$('add-point').addEventListener('click', () => {
  const list = pointList();
  const a = list[list.length - 2]?.position ?? [], b = list[list.length - 1]?.position ?? [];
  const mid = a.map((x, k) => {
    const p = parseRat(String(x)), q = parseRat(String(b[k] ?? x));
    return p && q ? toText(mul(add(p, q), rat(1, 2))) : String(x);
  });
  problem.waypoints = Array.isArray(problem.waypoints) ? problem.waypoints : [];
  problem.waypoints.push({ position: mid });
  pointsChanged({ split: list.length - 2 });
  renderPoints();
  $('points').children[list.length - 1]?.querySelector('input')?.focus();
  edited('full', 0);
});

function showSourceError(box, source, error) {
  if (!error) { box.hidden = true; box.replaceChildren(); return; }
  box.replaceChildren();
  const lines = String(source).split(/\r\n|\r|\n/);
  if (Number.isInteger(error.column)) {
    const chars = Array.from(lines[(error.line ?? 1) - 1] ?? '');
    const start = Math.min(error.column, chars.length + 1) - 1;
    const end = Math.max(start + 1, Math.min((error.end_column ?? error.column + 1) - 1, chars.length + 1));
    const marked = chars.slice(start, end).join('') || ' ';
    box.append(chars.slice(0, start).join(''), el('mark', { text: marked }), chars.slice(end).join(''));
  }
  box.append(el('span', { class: 'msg', text: formatApiError(error) }));
  box.hidden = false;
}
function showRegionError(i, error) {
  const row = $('obstacles').children[i];
  if (row) showSourceError(row.querySelector('.src-error'), problem.obstacles[i]?.region ?? '', error);
}

function renderObstacles() {
  const obs = Array.isArray(problem.obstacles) ? problem.obstacles : [];
  $('obstacles').replaceChildren(...obs.map((o, i) => {
    const name = el('input', { type: 'text', class: 'oname', value: String(o?.name ?? ''), ariaLabel: `obstacle ${i + 1} name`, spellcheck: false });
    name.addEventListener('input', () => { problem.obstacles[i].name = name.value; edited('full', 400); });
    const region = el('input', { type: 'text', class: 'region', value: String(o?.region ?? ''), ariaLabel: `obstacle ${i + 1} region formula`, spellcheck: false });
    const err = el('div', { class: 'src-error', role: 'alert' });
    err.hidden = true;
    const kind = el('span', { class: 'kind' });
    const check = () => {
      const c = compileRegion(region.value, variables());
      showSourceError(err, region.value, c.error);
      region.setAttribute('aria-invalid', String(Boolean(c.error)));
      kind.textContent = c.error ? 'error' : c.closedness === 'closed' ? 'closed (solid)' : c.closedness === 'open' ? 'open (dashed)' : 'mixed';
    };
    check();
    region.addEventListener('input', () => { problem.obstacles[i].region = region.value; check(); ws.invalidateRegions(); edited('full', 300); });
    const hide = el('input', { type: 'checkbox', checked: hidden.has(i), ariaLabel: `hide obstacle ${i + 1} (it is still checked)` });
    hide.addEventListener('change', () => { if (hide.checked) hidden.add(i); else hidden.delete(i); ws.invalidateRegions(); });
    const del = el('button', { type: 'button', class: 'icon', text: '✕', ariaLabel: `delete obstacle ${i + 1}` });
    del.addEventListener('click', () => {
      problem.obstacles.splice(i, 1);
      if (problem.obstacles.length === 0) delete problem.obstacles;
      hidden = new Set([...hidden].filter((h) => h !== i).map((h) => (h > i ? h - 1 : h)));
      renderObstacles(); ws.invalidateRegions(); edited('full', 0);
    });
    return el('li', {},
      el('div', { class: 'row' }, el('span', { class: 'swatch', ariaHidden: 'true' }), name, kind,
        el('label', { class: 'check' }, hide, el('span', { text: 'hide' })), del),
      region, err);
  }));
  // Swatch colours through the CSSOM (no inline style attribute, which the CSP would refuse).
  [...$('obstacles').querySelectorAll('.swatch')].forEach((s, i) => { s.style.background = PALETTE[i % PALETTE.length]; });
}
$('add-obstacle').addEventListener('click', () => {
  problem.obstacles = Array.isArray(problem.obstacles) ? problem.obstacles : [];
  // A starter disk of radius 1/4 near the middle of the view, clear of every point.
  const pts = pointList().map((p) => parsePos(p?.position) ?? [NaN, NaN]);
  const c = freeSpot(pts, [ws.view.cx, ws.view.cy], 3 / 4);
  const vars = variables();
  let region = diskFormula(c, rat(1, 4), true);
  if (vars[0] !== 'x' || vars[1] !== 'y') region = region.replace(/\bx\b/g, '\u0000').replace(/\by\b/g, vars[1]).replace(/\u0000/g, vars[0]);
  problem.obstacles.push({ name: `obstacle ${problem.obstacles.length + 1}`, region });
  renderObstacles();
  $('obstacles').lastElementChild?.querySelector('.region')?.focus();
  ws.invalidateRegions();
  edited('full', 0);
});
$('workspace-formula').addEventListener('input', () => {
  const text = $('workspace-formula').value;
  if (text.trim()) problem.workspace = text; else delete problem.workspace;
  const c = text.trim() ? compileRegion(text, variables()) : {};
  showSourceError($('workspace-error'), text, c.error);
  ws.invalidateRegions();
  edited('full', 300);
});

// ----- settings ------------------------------------------------------------------------------
function renderSettings() {
  $('integrators').value = String(problem.integrators ?? 2);
  const deg = $('input-degree');
  deg.replaceChildren(el('option', { value: '', text: '(default)' }), ...Array.from({ length: 9 }, (_, k) => el('option', { value: String(k), text: String(k) })));
  deg.value = problem.input_degree === undefined ? '' : String(problem.input_degree);
  $('initial-acceleration').value = problem.initial_acceleration ?? '';
  const names = variables();
  const rows = [];
  for (const [key, label] of [['velocity_bounds', 'v'], ['acceleration_bounds', 'a']]) {
    names.forEach((v, a) => {
      const b = Array.isArray(problem[key]) ? problem[key][a] : null;
      const mk = (k, what) => {
        const input = el('input', { type: 'text', value: Array.isArray(b) ? String(b[k]) : '', ariaLabel: `${label === 'v' ? 'velocity' : 'acceleration'} ${what} bound on ${v}`, placeholder: what, spellcheck: false, dataKey: key, dataAxis: String(a), dataSide: String(k) });
        input.addEventListener('input', () => readBounds(key));
        return input;
      };
      rows.push(el('div', { class: 'bound-row' }, el('span', { text: `${label} ${v}` }), mk(0, 'lower'), mk(1, 'upper')));
    });
  }
  $('bounds').replaceChildren(...rows);
  const fixed = Array.isArray(problem.durations);
  $('durations-mode').value = fixed ? 'fixed' : 'free';
  $('durations').hidden = !fixed;
  $('durations').value = fixed ? problem.durations.map((d) => (d === null ? '' : String(d))).join(', ') : '';
  $('workspace-formula').value = typeof problem.workspace === 'string' ? problem.workspace : '';
  showSourceError($('workspace-error'), '', null);
  $('durations').removeAttribute('aria-invalid');
  for (const key of ['velocity_bounds', 'acceleration_bounds', 'durations']) settingsProblem(key, null);
}
// What cannot be used in the settings fields, by field, shown in words under them (an entry the
// page cannot read is never silently dropped).
const settingsProblems = new Map();
function settingsProblem(key, text) {
  if (text) settingsProblems.set(key, text); else settingsProblems.delete(key);
  const box = $('settings-error');
  box.replaceChildren(...[...settingsProblems.values()].map((t) => el('span', { class: 'msg', text: t })));
  box.hidden = settingsProblems.size === 0;
}
function readBounds(key) {
  const names = variables();
  const out = [];
  let any = false;
  let problemText = null;
  for (let a = 0; a < names.length; a++) {
    const [lo, hi] = [0, 1].map((k) => $('bounds').querySelector(`[data-key="${key}"][data-axis="${a}"][data-side="${k}"]`));
    const b = parseBound(lo.value, hi.value, `${key === 'velocity_bounds' ? 'velocity' : 'acceleration'} bounds on ${names[a]}`);
    lo.setAttribute('aria-invalid', String(Boolean(b.problem && b.badLo)));
    hi.setAttribute('aria-invalid', String(Boolean(b.problem && b.badHi)));
    if (b.problem) { problemText ??= b.problem; continue; }
    if (b.bound) { out.push(b.bound); any = true; } else out.push(null);
  }
  settingsProblem(key, problemText);
  if (problemText) return;
  if (any) problem[key] = out; else delete problem[key];
  edited('full', 300);
}
$('integrators').addEventListener('change', () => { problem.integrators = Number($('integrators').value); edited('full', 0); });
$('input-degree').addEventListener('change', () => {
  const v = $('input-degree').value;
  if (v === '') delete problem.input_degree; else problem.input_degree = Number(v);
  edited('full', 0);
});
$('initial-acceleration').addEventListener('change', () => {
  const v = $('initial-acceleration').value;
  if (v) problem.initial_acceleration = v; else delete problem.initial_acceleration;
  edited('full', 0);
});
function readDurations() {
  if ($('durations-mode').value === 'free') {
    delete problem.durations; $('durations').hidden = true; settingsProblem('durations', null); edited('full', 0); return;
  }
  $('durations').hidden = false;
  const { durations, problems } = parseDurations($('durations').value, pointList().length - 1);
  $('durations').setAttribute('aria-invalid', String(problems.length > 0));
  settingsProblem('durations', problems.join('; ') || null);
  problem.durations = durations;
  edited('full', 300);
}
$('durations-mode').addEventListener('change', readDurations);
$('budget').addEventListener('input', () => {
  const { problem: bad } = parseBudget($('budget').value);
  $('budget').setAttribute('aria-invalid', String(Boolean(bad)));
  settingsProblem('budget', bad ?? null);
});
$('durations').addEventListener('input', readDurations);

// ----- loading scenes ------------------------------------------------------------------------
function setProblem(p, { solve = true, hide = [] } = {}) {
  problem = p;
  hidden = new Set(hide);
  selected = -1;
  ws.selected = -1;
  result = null;
  animTime = 0;
  setPlaying(false);
  ws.setResult(null);
  ws.setRobot(null);
  renderPoints(); renderObstacles(); renderSettings();
  renderTable(); renderPlots();
  setVerdict('none', 'not solved yet', '');
  $('verdict-time').textContent = '';
  $('time-out').textContent = 't = 0';
  for (const id of ['export-traj', 'export-csv', 'copy-result']) $(id).disabled = true;
  ws.invalidateRegions();
  ws.fitScene();
  updateSlice();
  $('formula-texts').replaceChildren();
  if (solve) requestSolve('full');
}

const examples = $('examples');
examples.replaceChildren(el('option', { value: '', text: '(your scene)' }), ...SCENES.map((s) => el('option', { value: s.name, text: s.label })));
examples.addEventListener('change', () => {
  const s = SCENES.find((x) => x.name === examples.value);
  if (s) setProblem(structuredClone(s.problem));
});

function loadFragment({ atStart = false } = {}) {
  const f = decodeFragment(location.hash);
  if (f.error) {
    if (atStart) {
      // Not the default example solved as if nothing were wrong (a teacher's broken link used to
      // open as "feasible"): the example is there to edit, unsolved, under the error.
      pendingAfterReady = false;
      examples.value = SCENES[0].name;
      setProblem(structuredClone(SCENES[0].problem), { solve: false });
    } else {
      setPlaying(false);
      ws.setResult(null);
      ws.setRobot(null);
    }
    setVerdict('error', 'bad link', `${f.error}. ${atStart ? 'The paper\'s worked example is loaded instead, not solved yet: press Solve or pick an example.' : 'The scene on the page is unchanged.'}`);
    $('verdict-time').textContent = '';
    return true;
  }
  if (f.problem) {
    examples.value = '';
    setProblem(f.problem, { hide: f.hide });
    return true;
  }
  return false;
}
window.addEventListener('hashchange', () => loadFragment());

// ----- files ---------------------------------------------------------------------------------
function download(name, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = el('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}
async function copyText(text, button, what = '') {
  let ok = false;
  try {
    await navigator.clipboard.writeText(text);
    ok = true;
  } catch {
    const t = el('textarea', { value: text });
    t.value = text;
    document.body.append(t);
    t.select();
    try { ok = document.execCommand('copy'); } catch { ok = false; }
    t.remove();
  }
  if (button) {
    const old = button.textContent;
    button.textContent = ok ? 'copied' : 'copy failed';
    setTimeout(() => { button.textContent = old; }, 1200);
    // The button's aria-label hides its new text from screen readers: say it in a live region.
    if (what) ($('panel-qe').hidden ? status : $('qe-status')).textContent = ok ? `copied ${what}` : `could not copy ${what}`;
  }
  return ok;
}
$('import').addEventListener('click', () => $('import-file').click());
$('import-file').addEventListener('change', async () => {
  const file = $('import-file').files?.[0];
  if (!file) return;
  const parsed = parseProblemText(await file.text());
  $('import-file').value = '';
  if (parsed.error) { setVerdict('error', 'import failed', `${file.name}: ${parsed.error}. The scene on the page is unchanged.`); $('verdict-time').textContent = ''; return; }
  examples.value = '';
  setProblem(parsed.problem);
  status.textContent = `imported ${file.name}`;
});
$('export').addEventListener('click', () => download('scene.json', `${JSON.stringify(problem, null, 2)}\n`));
$('share').addEventListener('click', async () => {
  const url = `${location.href.split('#')[0]}${encodeFragment(problem, { hide: [...hidden] })}`;
  history.replaceState(null, '', url);
  const ok = await copyText(url, $('share'));
  status.textContent = ok ? 'the link is copied (and in the address bar)' : 'the link is in the address bar';
});
$('export-traj').addEventListener('click', () => {
  const segs = result?.op === 'verify' ? result.problem.trajectory?.segments : result?.reply?.segments;
  download('trajectory.json', trajectoryJson(segs));
});
$('export-csv').addEventListener('click', () => {
  const segs = result?.op === 'verify' ? result.problem.trajectory?.segments : result?.reply?.segments;
  download('trajectory.csv', trajectoryCsv(segs, variables()), 'text/csv');
});
$('copy-result').addEventListener('click', () => copyText(JSON.stringify(result?.reply ?? null, null, 2), $('copy-result')));

// ----- formulas view -------------------------------------------------------------------------
$('show-formulas').addEventListener('click', async () => {
  const box = $('formula-texts');
  box.replaceChildren(el('p', { class: 'hint', text: 'asking the solver…' }));
  const form = $('form').value;
  const segment = Math.max(0, Number($('form-segment').value) || 0);
  const out = [];
  for (const syntax of ['qeplan', 'qepcad', 'smtlib']) {
    try {
      const { result: r } = await client.request('formula', { problem: structuredClone(problem), form, syntax, segment });
      $('form-description').textContent = r.description;
      const actions = [copyButton('copy', r.text, `formula (${form}) in ${syntax} syntax`)];
      if (syntax === 'qeplan') actions.push(el('button', { type: 'button', class: 'icon', text: 'open in the QE console', onclick: () => { $('qe-input').value = r.text.trim(); $('qe-at').value = ''; selectTab('qe'); $('qe-input').focus(); } }));
      out.push(el('div', { class: 'formula-text' }, el('h3', {}, el('span', { text: syntax }), ...actions), el('pre', { text: r.text, dataSyntax: syntax })));
    } catch (error) {
      const text = formatApiError(error.apiError ?? error);
      // The same mistake (segment 9 of 3, an invalid scene) is the same in every syntax: say it once.
      if (out.some((p) => p.dataset?.error === text)) continue;
      out.push(el('p', { class: 'hint', text: syntax === 'qeplan' ? text : `${syntax}: ${text}`, dataError: text }));
    }
  }
  box.replaceChildren(...out);
});

// ----- tabs and the QE console ---------------------------------------------------------------
function selectTab(which) {
  for (const [t, p] of [['tab-scene', 'panel-scene'], ['tab-qe', 'panel-qe']]) {
    const on = (which === 'qe') === (t === 'tab-qe');
    $(t).setAttribute('aria-selected', String(on));
    $(t).tabIndex = on ? 0 : -1;
    $(p).hidden = !on;
  }
  if (which === 'scene') { ws.sizeToBox(); ws.render(); renderPlots(); }
}
$('tab-scene').addEventListener('click', () => selectTab('scene'));
$('tab-qe').addEventListener('click', () => selectTab('qe'));
for (const t of ['tab-scene', 'tab-qe']) $(t).addEventListener('keydown', (e) => {
  if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') { const to = t === 'tab-scene' ? 'qe' : 'scene'; selectTab(to); $(to === 'qe' ? 'tab-qe' : 'tab-scene').focus(); e.preventDefault(); }
});

const qeState = { extras: null }; // whether this solver build takes method / answer / generic (qe.js)
// The latest Decide wins (an earlier, slower reply must not overwrite it); Cancel (or Escape)
// stops a long one: the console had no way to, the worker cannot be interrupted otherwise.
let qeSeq = 0;
let qeBusy = false;
function setQeBusy(on) { qeBusy = on; $('qe-cancel').disabled = !on; }
async function decideQe() {
  const mine = ++qeSeq;
  const out = $('qe-output');
  const source = $('qe-input').value;
  $('qe-caret').hidden = true;
  out.dataset.state = 'busy';
  delete out.dataset.truth;
  out.replaceChildren(el('p', { class: 'qe-result', text: 'deciding…' }));
  const extras = { method: $('qe-method').value, answer: $('qe-answer').checked, generic: $('qe-generic').checked };
  const atText = $('qe-at').value;
  const parsedAt = parseAtValues(atText);
  $('qe-at').setAttribute('aria-invalid', String(Boolean(parsedAt.error)));
  showSourceError($('qe-at-error'), atText, parsedAt.error ? { code: 'invalid_input', message: `at values: ${parsedAt.error}` } : null);
  if (parsedAt.error) {
    out.dataset.state = 'error';
    out.replaceChildren(el('p', { class: 'qe-result', text: 'invalid input' }), el('p', { text: `at values: ${parsedAt.error}` }));
    setQeBusy(false);
    return;
  }
  if (parsedAt.at) extras.at = parsedAt.at;
  // The work budget under Settings applies here too (empty: qe's own default).
  const { budget } = parseBudget($('budget').value);
  if (budget) extras.budget = budget;
  const t0 = performance.now();
  setQeBusy(true);
  let reply = null, note = null, failure = null;
  try {
    ({ reply, note } = await decideWith(async (request) => (await client.request('qe', request)).result, source, extras, qeState));
  } catch (error) {
    failure = error;
  }
  if (mine !== qeSeq) return;
  setQeBusy(false);
  if (failure) showQeError(failure, source, performance.now() - t0);
  else showQe(reply, performance.now() - t0, note, extras.at);
}
$('qe-cancel').addEventListener('click', () => { if (qeBusy) client.cancel(); });
function showQe(r, wall, note, at = null) {
  const out = $('qe-output');
  out.dataset.state = 'done';
  if (typeof r.truth === 'boolean') out.dataset.truth = String(r.truth);
  out.replaceChildren(...[
    el('p', { class: 'qe-result', text: String(r.result) }),
    el('ul', {}, ...qeDetails(r, at).map((t) => el('li', { text: t }))),
    note ? el('p', { class: 'hint', text: note }) : null,
    el('p', { class: 'timing', text: `decided in ${formatMs(wall)}` }),
    copyButton('copy', String(r.result), 'the quantifier-free result')].filter(Boolean));
}
function showQeError(error, source, wall) {
  const out = $('qe-output');
  const e = error.apiError ?? { code: CODES.internalError, message: String(error) };
  out.dataset.state = 'error';
  if (e.code === CODES.cancelled && e.message === 'cancelled') {
    out.replaceChildren(el('p', { class: 'qe-result', text: 'cancelled' }),
      el('p', { text: 'You stopped this decision; the solver was restarted and is ready. Press Decide to run it again.' }),
      el('p', { class: 'timing', text: `after ${formatMs(wall)}` }));
    return;
  }
  const head = e.code === 'unsupported' ? (/needs CAD/.test(e.message) ? 'needs CAD (not in this release)' : 'not decided by this release') : e.code.replace(/_/g, ' ');
  out.replaceChildren(...[el('p', { class: 'qe-result', text: head }), el('p', { text: formatApiError(e, { hint: false }) }),
    e.hint ? el('p', { class: 'hint', text: `hint: ${e.hint}` })
      : e.code === 'budget_exceeded' ? el('p', { class: 'hint', text: `hint: raise the work budget under Settings (empty: qe's default ${QE_DEFAULT_BUDGET} steps)` }) : null,
    el('p', { class: 'timing', text: `after ${formatMs(wall)}` })].filter(Boolean));
  // An error in an `at` value names the field `at` or `at.NAME`: mark the at field, not the formula.
  if (/^at(\.|$)/.test(e.field ?? '')) {
    $('qe-at').setAttribute('aria-invalid', 'true');
    showSourceError($('qe-at-error'), $('qe-at').value, { ...e, line: undefined, column: undefined });
    return;
  }
  const c = caretLines(source, e);
  if (c) {
    $('qe-caret').replaceChildren(document.createTextNode(`${c.line}\n`), el('span', { class: 'marker', text: c.marker }));
    $('qe-caret').hidden = false;
  }
}
$('qe-form').addEventListener('submit', (e) => { e.preventDefault(); decideQe(); });
$('qe-input').addEventListener('keydown', (e) => { if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) { e.preventDefault(); decideQe(); } });
for (const b of $('qe-form').querySelectorAll('[data-example]')) b.addEventListener('click', () => {
  $('qe-input').value = b.dataset.example;
  $('qe-at').value = b.dataset.at ?? '';
  if (b.dataset.answer) $('qe-answer').checked = true;
  $('qe-input').focus();
});
$('qe-at').addEventListener('input', () => { $('qe-at').removeAttribute('aria-invalid'); showSourceError($('qe-at-error'), '', null); });
for (const b of $('qe-form').querySelectorAll('[data-form]')) b.addEventListener('click', async () => {
  try {
    const { result: r } = await client.request('formula', { problem: structuredClone(problem), form: b.dataset.form, syntax: 'qeplan' });
    $('qe-input').value = r.text.trim();
    // The paper's formulas are closed: at values left from another formula would only be refused.
    $('qe-at').value = '';
    $('qe-at').removeAttribute('aria-invalid');
    showSourceError($('qe-at-error'), '', null);
    $('qe-status').textContent = `formula (${b.dataset.form}) of the current scene: ${r.description}`;
  } catch (error) {
    $('qe-status').textContent = formatApiError(error.apiError ?? error);
  }
});

// In-page links (skip link, verdict chip) must not replace a #scene= fragment in the address bar
// (a reload would then lose the shared scene): scroll and focus instead.
for (const a of document.querySelectorAll('a.skip, #verdict-chip')) a.addEventListener('click', (e) => {
  const target = document.getElementById(a.getAttribute('href').slice(1));
  if (!target) return;
  e.preventDefault();
  if (!target.hasAttribute('tabindex') && target.tabIndex < 0) target.tabIndex = -1;
  target.focus({ preventScroll: true });
  target.scrollIntoView({ block: 'nearest' });
});

// ----- buttons and keys ----------------------------------------------------------------------
$('solve').addEventListener('click', () => requestSolve('full'));
$('cancel').addEventListener('click', () => { queued = null; client.cancel(); });
$('live').addEventListener('change', () => { if ($('live').checked) requestSolve('full'); });
$('zoom-in').addEventListener('click', () => ws.zoom(1.25));
$('zoom-out').addEventListener('click', () => ws.zoom(0.8));
$('fit').addEventListener('click', () => ws.fitScene());
document.addEventListener('keydown', (e) => {
  if (e.defaultPrevented) return;
  if (e.key === 'Enter' && (e.ctrlKey || e.metaKey) && !$('panel-scene').hidden) { e.preventDefault(); requestSolve('full'); }
  if (e.key === 'Escape' && (inflight || (qeBusy && !$('panel-qe').hidden))) { e.preventDefault(); queued = null; client.cancel(); }
});

// Embedded: tell the parent page our height (a number only).
if (embed && window.parent !== window) {
  new ResizeObserver(() => window.parent.postMessage({ qeplanHeight: document.documentElement.scrollHeight }, '*')).observe(document.body);
}

// A read-only hook for the end-to-end tests and the benchmark: world to CSS pixels of the canvas.
window.qeplanPage = Object.freeze({
  stats: () => ({ ...ws.stats }),
  canvasDecisions: () => (ws.result ? [...ws.result.decisions] : null),
  toScreen: (x, y) => { const r = $('workspace').getBoundingClientRect(); const v = ws.view; return [r.left + v.width / 2 + (x - v.cx) * v.scale, r.top + v.height / 2 - (y - v.cy) * v.scale]; },
});

// ----- start ---------------------------------------------------------------------------------
renderTools();
setTool('select');
if (!loadFragment({ atStart: true })) {
  examples.value = SCENES[0].name;
  setProblem(structuredClone(SCENES[0].problem));
}
started = true;
if (ready && pendingAfterReady) requestSolve('full');
window.addEventListener('resize', () => renderPlots());
