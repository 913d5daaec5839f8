// The results of a solve: the verdict banner (and its chip at the top), errors with the field
// they name marked, the canvas colours, the segments table, the plots and the animation. The
// words come from pure functions below (tested with node --test); the DOM parts draw them.
import { CODES, caretLines, formatApiError } from '../protocol.js';
import { approxNumber, decimalOf, exactAndDecimal, exactStateAt, fractionParts, hoverTime, shortAlgebraic, stateAt, tidyNumbers, trajectoryView, verdictWords } from '../format.js';
import { parameterConditions, studentMessage, studentNumber, studentText } from '../explain.js';
import { curvedCertificate, timeMarks } from '../family.js';
import { fieldTarget } from '../scene.js';
import { drawPlots, timeAtPixel } from './plot.js';
import { $, copyButton, el, showCaret } from './dom.js';

export const DEFAULT_BUDGET = '50000000'; // the solver's default work budget (api::budget_of)
const EXPORTS = ['export-traj', 'export-csv', 'copy-result'];

/** The banner for a failed solve: {kind, word, reason, hint} from its ApiError. */
export function errorWords(e) {
  const cancelled = e.code === CODES.cancelled;
  const word = cancelled ? 'cancelled' : e.code === 'budget_exceeded' ? 'budget exceeded' : String(e.code).replace(/_/g, ' ');
  // The worker's own message for a cancel is the bare word 'cancelled': say what happened and what next.
  const reason = cancelled && e.message === 'cancelled'
    ? 'You stopped this solve; the solver was restarted and is ready. Press Solve (Ctrl+Enter) to run it again.'
    : formatApiError(e, { hint: false });
  const hint = typeof e.hint === 'string' && e.hint ? e.hint
    : e.code === 'budget_exceeded' ? `raise the work budget under Settings (empty: the default ${DEFAULT_BUDGET} steps), or simplify the scene` : '';
  return { kind: cancelled ? 'unknown' : 'error', word, reason, hint };
}

/** The banner for a `verify` reply: {kind, word, reason}. */
export function verifyWords(reply) {
  const n = (reply.violations ?? []).length;
  const first = reply.violations?.[0];
  return reply.ok
    ? { kind: 'feasible', word: 'certified', reason: 'The trajectory meets every condition of the problem, checked exactly for all times.' }
    : { kind: 'infeasible', word: `${n} violation${n === 1 ? '' : 's'}`, reason: `The trajectory breaks the problem's conditions. First: ${first?.message ?? ''}` };
}

// A position as the canvas draws it: [x, y], with y = 0 in 1-D.
export const parsePos = (pos) => (Array.isArray(pos) && pos.length ? [approxNumber(String(pos[0])), pos.length > 1 ? approxNumber(String(pos[1])) : 0] : null);

/** What the canvas shows of a reply: {view, decisions, contact, marks}. */
export function canvasOf(op, reply, sentProblem) {
  if (op === 'verify') {
    const view = trajectoryView(sentProblem.trajectory?.segments);
    const violations = reply.violations ?? [];
    return {
      view,
      decisions: view.segments.map((_, i) => (violations.some((v) => v.segment === i && v.time) ? 'infeasible' : 'feasible')),
      contact: null,
      marks: violations.map((v) => parsePos(v.position)).filter(Boolean),
    };
  }
  const pos = reply.infeasibility?.first_contact?.position;
  return { view: trajectoryView(reply.segments), decisions: (reply.segments ?? []).map((s) => s.decision ?? 'none'), contact: pos ? parsePos(pos) : null, marks: [] };
}

/** The trajectory's segments of a result (the sent one for verify, the planned one otherwise). */
export const resultSegments = (result) => (result?.op === 'verify' ? result.problem.trajectory?.segments : result?.reply?.segments);

/** The segments table's rows: one per segment, as text and exact values. */
export function segmentRows(result, names, points) {
  return (resultSegments(result) ?? []).map((s, i) => {
    const from = s.from ?? points[i]?.position ?? [];
    const to = s.to ?? points[i + 1]?.position ?? [];
    const lines = [];
    for (const k of ['position', 'velocity', 'input']) if (Array.isArray(s[k])) s[k].forEach((c, a) => lines.push(`${k} ${names[a] ?? a}: [${c.join(', ')}]`));
    return {
      index: i,
      number: i + 1, // as the editor and the messages number them
      path: `(${from.join(', ')}) → (${to.join(', ')})`,
      decision: s.decision ?? ((result.reply.violations ?? []).some((v) => v.segment === i) ? 'violations' : 'checks hold'),
      rowDecision: s.decision ?? '',
      pattern: result.op === 'verify' ? `${s.pattern ?? ''} (actual ${result.reply.patterns?.[i] ?? '?'})` : s.pattern ?? '',
      duration: [s.duration, s.duration_approx],
      minimal: s.min_duration ? [s.min_duration.exact, s.min_duration.approx] : null,
      coefficients: lines.join('\n'),
      parameterSet: s.parameter_set ?? null,
      reason: s.reason ? studentText(s.reason.replace(/^(feasible|infeasible|unknown):\s*/, '')) : null, // the row says the decision
      conditions: s.parameter_set ? parameterConditions(s.parameter_set.formula) : null,
    };
  });
}

/** The list under the table: violations (verify) or the infeasibility, with times and worst values. */
export function issueLines(result) {
  const items = result.op === 'verify' ? result.reply.violations ?? [] : result.reply.infeasibility ? [result.reply.infeasibility] : [];
  const out = items.map((v) => {
    const t = v.global_time ?? v.time ?? v.first_contact?.time;
    // One time base per line: a message that names a time already (the fraction s = t/T, or the
    // segment's own t) gets no other time beside it (it used to add the whole motion's time).
    const when = t && !/s = t\/T|\bt = /.test(v.message ?? '') ? ` — at t ≈ ${t.approx}` : '';
    const worst = v.worst ? ` — worst ${studentNumber(v.worst.exact)}` : '';
    return tidyNumbers(studentText(`${v.constraint}: ${v.message}${when}${worst}`));
  });
  if (result.reply.why_no_duration_fixes_it) out.push(tidyNumbers(studentText(result.reply.why_no_duration_fixes_it)));
  return out;
}

/** The certificates of a plan's curved segments in words (family.js), one line each. */
export function certificateLines(op, reply, names, sent = null) {
  if (op === 'verify' || !Array.isArray(reply?.segments)) return [];
  const chosen = (i) => (Array.isArray(sent?.family_parameters) ? sent.family_parameters.find((f) => f?.segment === i)?.values ?? null : null);
  return reply.segments.map((s, i) => curvedCertificate(s, i, names, chosen(i))).filter(Boolean).map((c) => ({ kind: c.kind, text: tidyNumbers(c.text) })); // numbered from 1 already
}

/** The animation's read-out: "t ≈ 1.50 · x ≈ 1.25, y ≈ 0.75". */
export const timeLabel = (t, pos, names) => `t ≈ ${t.toFixed(2)} · ${pos.map((p, a) => `${names[a]} ≈ ${p.toFixed(2)}`).join(', ')}`;

/**
 * The plots' read-out at the exact time `t` (a Rat): time, then position, velocity and
 * acceleration per axis, each exact (the rational polynomial evaluated at t) with its decimal;
 * floats, marked ≈, when the trajectory's numbers are not all rationals.
 */
export function readoutText(segments, view, t, names) {
  const s = exactStateAt(segments, t);
  const segWord = (i, local) => `segment ${i + 1}, local time ${local}`;
  if (s) {
    const each = (prefix, vals) => vals.map((v, a) => `${prefix}${names[a] ?? a} = ${exactAndDecimal(v)}`).join(', ');
    return `t = ${exactAndDecimal(t)} (${segWord(s.segment, exactAndDecimal(s.local))}) · ${each('', s.pos)} · ${each('v', s.vel)} · ${each('a', s.acc)}`;
  }
  const f = stateAt(view, Number(t.n) / Number(t.d));
  if (!f) return '';
  const each = (prefix, vals) => vals.map((v, a) => `${prefix}${names[a] ?? a} ≈ ${Number(v.toPrecision(6))}`).join(', ');
  return `t ≈ ${Number(f.t.toPrecision(6))} (segment ${f.segment + 1}; not all numbers are rational: decimals only) · ${each('', f.pos)} · ${each('v', f.vel)} · ${each('a', f.acc)}`;
}

export class Results {
  /** `page` gives scene, ws (the canvas) and editor (region errors). */
  constructor(page) {
    this.page = page;
    this.result = null; // {op, reply, view, problem}
    this.animTime = 0;
    this.playing = false;
    this.lastFrame = 0;
    $('play').addEventListener('click', () => this.setPlaying(!this.playing));
    // The plots' read-out: the pointer's time, or arrow keys on the focused plot (Home, End).
    this.hoverT = null;
    const plot = $('plot');
    plot.addEventListener('pointermove', (e) => { const r = plot.getBoundingClientRect(); this.hover(timeAtPixel(e.clientX - r.left, r.width, this.result?.view?.total ?? 0)); });
    plot.addEventListener('pointerleave', () => this.hover(null));
    plot.addEventListener('blur', () => this.hover(null));
    plot.addEventListener('keydown', (e) => {
      const total = this.result?.view?.total ?? 0;
      if (!(total > 0)) return;
      const step = total / 100, t = this.hoverT ?? this.animTime;
      const to = { ArrowRight: t + step, ArrowLeft: t - step, Home: 0, End: total }[e.key];
      if (to === undefined) return;
      e.preventDefault();
      this.hover(Math.min(Math.max(to, 0), total));
    });
    $('time').addEventListener('input', () => {
      this.setPlaying(false);
      this.animTime = (Number($('time').value) / 1000) * (this.result?.view?.total ?? 0);
      this.updateRobot();
    });
  }

  setVerdict(kind, word, reason) {
    $('verdict').dataset.verdict = kind;
    $('verdict-word').textContent = word;
    // The same word at the top of the page: below the canvas the banner is off the first screen
    // on small displays. A link to the banner (its reason), not a second live region.
    const chip = $('verdict-chip');
    chip.dataset.verdict = kind;
    chip.hidden = kind === 'none';
    chip.textContent = word;
    chip.setAttribute('aria-label', `verdict: ${word}; go to the reason`);
    // In the editor's numbering and a student's notation; a long formula folded (explain.js).
    $('verdict-reason').replaceChildren(...studentMessage(reason).map((part) => (part.formula === undefined ? document.createTextNode(tidyNumbers(part.text))
      : el('details', { class: 'fold' }, el('summary', { text: 'show formula' }), el('code', { text: part.formula })))));
    // A long reason scrolls inside the box: then the keyboard can reach it to scroll it.
    const box = $('verdict-reason');
    if (box.scrollHeight > box.clientHeight + 1) { box.tabIndex = 0; box.setAttribute('role', 'region'); box.setAttribute('aria-label', 'the reason (scrolls)'); } else { box.removeAttribute('tabindex'); box.removeAttribute('role'); box.removeAttribute('aria-label'); }
    for (const id of ['verdict-caret', 'verdict-hint']) { $(id).hidden = true; $(id).replaceChildren(); }
  }
  setTiming(text) { $('verdict-time').textContent = text; }
  /** The plots and the table are of the last full solve, not of the scene shown (dimmed). */
  setStale(on) { for (const id of ['results', 'insight']) $(id).dataset.stale = on ? '1' : '0'; }
  setExports(on) { for (const id of EXPORTS) $(id).disabled = !on; }

  /** The canvas drops the last verdict's colours and robot (an error, a stale or bad scene). */
  clearCanvas() {
    this.setPlaying(false);
    this.page.ws.setResult(null);
    this.page.ws.setRobot(null);
  }

  /** The time slider, its read-out and the animation back at t = 0 (the thumb with the label). */
  resetTime() {
    this.animTime = 0;
    $('time').value = '0';
    $('time-out').textContent = 't = 0';
  }

  /** A new scene: no result, nothing drawn from the last one. */
  reset() {
    this.result = null;
    this.hoverT = null;
    $('plot-readout').textContent = '';
    this.clearCanvas();
    this.resetTime();
    this.renderTable();
    this.renderPlots();
    this.setVerdict('none', 'not solved yet', '');
    this.setTiming('');
    this.setExports(false);
    this.showCertificate([]);
    this.page.family?.hide();
  }

  /** The certificate lines of the curved segments under the verdict (none: hidden). */
  showCertificate(lines, regions = 0) {
    const box = $('verdict-certificate');
    box.replaceChildren(...lines.map((l) => el('li', { dataKind: l.kind, text: l.text })));
    // The parameter region panel is under the plots, off the first screen: say it is there.
    if (regions) box.append(el('li', { class: 'family-link' }, `${regions === 1 ? 'This family\'s' : 'These families\''} feasible parameters are drawn under the plots: `,
      el('button', { type: 'button', text: 'show the parameter region', onclick: () => this.page.family?.reveal() })));
    box.hidden = box.children.length === 0;
    // A long certificate scrolls inside its box: then the keyboard can reach it to scroll it.
    if (box.scrollHeight > box.clientHeight + 1) { box.tabIndex = 0; box.setAttribute('role', 'region'); } else { box.removeAttribute('tabindex'); box.removeAttribute('role'); }
  }

  /** Live re-solve off: the last verdict is of another scene (it used to stay up as if current). */
  markOutOfDate() {
    if ($('verdict').dataset.verdict === 'none') return;
    this.setVerdict('none', 'not solved', 'The scene changed since the last solve (live re-solve is off): press Solve (Ctrl+Enter).');
    this.setTiming('');
    this.setStale(Boolean(this.result));
    this.clearCanvas();
    this.setExports(false);
    // The parameter region is of the scene before the edit: a click there would choose a member of another family.
    this.page.family?.hide();
  }

  showError(error) {
    const e = error.apiError ?? { code: CODES.internalError, message: String(error) };
    this.setStale(Boolean(this.result)); // the plots and table are of the last good solve
    // The canvas must not keep the last good solve's colours and "first contact" mark under an
    // error banner, and the exports (of a scene no longer shown) wait for the next good solve.
    this.clearCanvas();
    this.setExports(false);
    $('play').disabled = $('time').disabled = true;
    const w = errorWords(e);
    this.setVerdict(w.kind, w.word, w.reason);
    this.showCertificate([]);
    this.page.family?.showError(e);
    this.resetTime();
    if (w.hint) { $('verdict-hint').textContent = `hint: ${w.hint}`; $('verdict-hint').hidden = false; }
    const source = this.page.scene.fieldText(e.field);
    if (source !== null) showCaret($('verdict-caret'), caretLines(source, e));
    this.markField(e.field);
    const target = fieldTarget(e.field, this.page.scene.points().length);
    if (target?.kind === 'obstacleRegion') this.page.editor.showRegionError(target.index, e);
    if (target?.kind === 'workspace') this.page.editor.showWorkspaceError(e);
  }

  /**
   * The inputs of the field an error names, marked invalid until the next good solve, so an
   * imported file's mistake is also shown where it can be fixed.
   */
  fieldInputs(field) {
    const t = fieldTarget(field, this.page.scene.points().length);
    const axis = (a) => (a === undefined ? '' : `[data-axis="${a}"]`);
    switch (t?.kind) {
      case 'point': { const row = $('points').children[t.index]; return row ? [...row.querySelectorAll(`input[data-axis]${axis(t.axis)}`)] : []; }
      case 'bounds': return [...$('bounds').querySelectorAll(`[data-key="${t.key}"]${axis(t.axis)}`)];
      case 'durations': return [$('durations')];
      case 'budget': return [$('budget')];
      case 'pointDerivative': {
        const row = $('points').children[t.index];
        if (!row) return [];
        const which = t.field === 'higher' ? '[data-deriv^="higher"]' : `[data-deriv="${t.field}"]`;
        return [...row.querySelectorAll(`input${which}${t.axis === undefined ? '' : `[data-axis2="${t.axis}"]`}`)];
      }
      case 'setting': return [$({ integrators: 'integrators', input_degree: 'input-degree', initial_acceleration: 'initial-acceleration', continuity: 'continuity' }[t.key])];
      case 'obstacleName': return [...($('obstacles').children[t.index]?.querySelectorAll('.oname') ?? [])];
      case 'workspace': return [$('workspace-formula')];
      default: return [];
    }
  }
  markField(field) {
    for (const input of this.fieldInputs(field)) { input.setAttribute('aria-invalid', 'true'); input.dataset.solverInvalid = '1'; }
  }
  clearFields() {
    for (const input of document.querySelectorAll('[data-solver-invalid]')) { input.removeAttribute('aria-invalid'); delete input.dataset.solverInvalid; }
  }

  showResult(op, reply, sentProblem) {
    const { ws } = this.page;
    const t0 = performance.now();
    this.clearFields();
    const shown = canvasOf(op, reply, sentProblem);
    const words = op === 'verify' ? verifyWords(reply) : (({ verdict, words: w }) => ({ kind: verdict, word: verdict, reason: w }))(verdictWords(reply));
    this.setVerdict(words.kind, words.word, words.reason);
    this.result = { op, reply, view: shown.view, problem: sentProblem };
    this.showCertificate(certificateLines(op, reply, this.page.scene.variables(), sentProblem), op === 'verify' || reply.live ? 0 : (reply.segments ?? []).filter((x) => x?.parameter_region).length);
    // A live preview leaves the plots and the table of the last full solve: say so.
    this.setStale(Boolean(reply.live));
    ws.setResult({ segments: shown.view.segments, decisions: shown.decisions, contact: shown.contact, marks: shown.marks });
    if (ws.frame) { cancelAnimationFrame(ws.frame); ws.frame = 0; }
    ws.draw();
    // While dragging, the plots and the table wait for the full plan that follows the release.
    if (!reply.live) {
      this.setupAnimation();
      this.renderTable();
      if (op === 'plan') this.page.family?.show(reply); else this.page.family?.hide();
    }
    this.setExports(true);
    $('export-traj').disabled = $('export-csv').disabled = shown.view.segments.every((s) => !s);
    ws.stats.results++;
    ws.stats.resultMs += performance.now() - t0;
  }

  // ----- the segments table ------------------------------------------------------------------
  renderTable() {
    const body = $('segments').querySelector('tbody');
    body.replaceChildren();
    const list = $('violations');
    list.replaceChildren();
    if (!this.result) return;
    const { scene } = this.page;
    for (const r of segmentRows(this.result, scene.variables(), scene.points())) {
      const ps = r.parameterSet;
      // The parameter set as its conditions, one a line, each once (the strongest bound on T only).
      const cond = r.conditions ?? [];
      const det = el('details', {}, el('summary', { text: 'coefficients (lowest degree first, local time)' }),
        el('pre', { text: r.coefficients }), copyButton('copy', r.coefficients, `the coefficients of segment ${r.number}`),
        ps ? el('p', { text: `parameter set (${ps.exact ? 'exact' : 'not exact'}): ${ps.variables ?? ''}; all of` }) : null,
        ps ? el('ul', { class: 'conditions' }, ...cond.map((c) => el('li', { text: c }))) : null,
        ps ? copyButton('copy', cond.join(' and '), `the parameter set of segment ${r.number}`) : null,
        r.reason ? el('p', { text: r.reason }) : null);
      body.append(el('tr', { dataDecision: r.rowDecision },
        el('td', { text: String(r.number) }),
        el('td', { text: r.path }),
        el('td', { text: r.decision }),
        el('td', { class: 'exact', text: r.pattern }),
        exactCell(...r.duration),
        r.minimal ? exactCell(...r.minimal) : el('td', { text: '—' }),
        el('td', {}, det)));
    }
    for (const line of issueLines(this.result)) list.append(el('li', { text: line }));
  }

  // ----- plots and animation -----------------------------------------------------------------
  renderPlots() {
    const p = this.page.scene.problem;
    const each = (b, f) => (Array.isArray(b) ? b.map((ax) => (Array.isArray(ax) ? ax.map((v) => f(String(v))) : null)) : []);
    drawPlots($('plot'), this.result?.view, {
      bounds: { vel: each(p.velocity_bounds, approxNumber), acc: each(p.acceleration_bounds, approxNumber) },
      boundTexts: { vel: each(p.velocity_bounds, String), acc: each(p.acceleration_bounds, String) },
      names: this.page.scene.variables(),
      time: this.result ? this.animTime : null,
      hover: this.result ? this.hoverT : null,
      marks: this.result && this.result.op !== 'verify' ? timeMarks(this.result.reply, this.result.view, this.result.problem?.durations) : [],
    });
  }
  /** Shows the exact values at the float time t (rounded to an exact decimal), or hides them (null). */
  hover(t) {
    const total = this.result?.view?.total ?? 0;
    const box = $('plot-readout');
    if (t === null || !(total > 0)) {
      this.hoverT = null;
      box.textContent = '';
    } else {
      const exact = hoverTime(t, total, $('plot').getBoundingClientRect().width);
      this.hoverT = Number(exact.n) / Number(exact.d);
      box.textContent = readoutText(resultSegments(this.result), this.result.view, exact, this.page.scene.variables());
    }
    this.renderPlots();
  }
  setupAnimation() {
    const total = this.result?.view?.total ?? 0;
    $('play').disabled = $('time').disabled = !(total > 0);
    this.animTime = Math.min(this.animTime, total);
    this.updateRobot();
  }
  updateRobot() {
    const { scene, ws } = this.page;
    this.page.updateSlice();
    const total = this.result?.view?.total ?? 0;
    if (!(total > 0)) { ws.setRobot(null); this.resetTime(); this.renderPlots(); return; }
    const s = stateAt(this.result.view, this.animTime);
    // At t = 0 the robot would hide the start marker: it appears once the animation runs or is scrubbed.
    ws.setRobot(this.animTime > 0 || this.playing ? s : null);
    $('time').value = String(Math.round((this.animTime / total) * 1000));
    $('time-out').textContent = timeLabel(this.animTime, s.pos, scene.variables());
    this.renderPlots();
  }
  tick(now) {
    if (!this.playing) return;
    const total = this.result?.view?.total ?? 0;
    const speed = total / Math.min(Math.max(total, 3), 8); // trajectory seconds per wall second
    this.animTime += ((now - this.lastFrame) / 1000) * speed;
    this.lastFrame = now;
    if (this.animTime >= total) { this.animTime = total; this.setPlaying(false); }
    this.updateRobot();
    if (this.playing) requestAnimationFrame((t) => this.tick(t));
  }
  setPlaying(on) {
    this.playing = on;
    $('play').textContent = on ? '❚❚' : '▶';
    $('play').setAttribute('aria-label', on ? 'pause' : 'play');
    if (on) {
      if (this.animTime >= (this.result?.view?.total ?? 0)) this.animTime = 0;
      this.lastFrame = performance.now();
      requestAnimationFrame((t) => this.tick(t));
    }
  }
}

function exactCell(exact, approx) {
  const parts = fractionParts(exact);
  const main = parts.kind === 'fraction'
    // Drawn stacked; the hidden slash keeps "51/16" for copying and for screen readers.
    ? el('span', { class: 'exact' }, parts.sign, el('span', { class: 'frac-v' }, el('span', { text: parts.num }), el('span', { class: 'slash', text: '/' }), el('span', { text: parts.den })))
    : el('span', { class: 'exact', text: shortAlgebraic(studentNumber(parts.text), 40), title: String(exact ?? '') });
  const dec = decimalOf(exact, approx);
  return el('td', {}, main, dec && dec !== String(exact) ? el('span', { class: 'dec', text: dec }) : null);
}
