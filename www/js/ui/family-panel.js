// The parameter region panel (issue 12): when a plan reply's segment carries `parameter_region`
// (the exact set of the family's feasible parameter values), its window of the parameter plane
// (or line, for one variable) is drawn with the set shaded by the page's region evaluator (floats,
// drawing only), the witness marked, the axes named with what each variable does. A click (or
// Enter at the keyboard cursor) chooses the member at that pixel, as the simplest rationals
// within it, and re-plans with `family_parameters`: the solver certifies that member exactly or
// says why it fails. The pure parts are family.js's.
import { approximateTest, choiceWords, familyRequest, familySegments, insideBox, memberInput, memberPosition, pixelValues, plotBox, pointedPixel, toPixel, toValues, variableMeaning } from '../family.js';
import { compileRegion } from '../region.js';
import { parseRat, toNumber, toText } from '../rational.js';
import { studentText } from '../explain.js';
import { formatApiError } from '../protocol.js';
import { $, copyButton, el } from './dom.js';

const COLORS = Object.freeze({ inside: '#bcd8c3', outside: '#f6eae9', approxInside: '#dcebdf', approxOutside: '#faf3f2', frame: '#5a636d', witness: '#1f7a3a', chosen: '#2457a6', cursor: '#c2410c', bad: '#a3291f' });
// CSS pixels per shaded sample: 3, or 6 for a formula longer than LONG_FORMULA characters (so shading stays quick).
const LONG_FORMULA = 4000;

export class FamilyPanel {
  /** `page` gives scene, solver (request), and the scene's variables. */
  constructor(page) {
    this.page = page;
    this.entries = []; // familySegments of the last plan reply
    this.current = null; // the entry shown
    this.compiled = null; // {test} | {error} of its formula
    this.choice = null; // {segment, values: [Rat]} sent with the next solves, or null
    this.cursor = null; // [px, py] the keyboard cursor (CSS pixels)
    this.hoverAt = null;
    this.lastReply = null;
    // The planner's own witness per segment (from a reply without a chosen member): a chosen
    // member's reply names the chosen values as its witness, and the planner's stays marked.
    this.plannerWitness = new Map();
    const canvas = $('family-canvas');
    canvas.addEventListener('pointermove', (e) => { const [x, y] = this.local(e); this.hover(x, y); });
    canvas.addEventListener('pointerleave', () => { this.hoverAt = null; this.readout(null); this.preview(null); this.draw(); });
    canvas.addEventListener('blur', () => this.preview(null));
    canvas.addEventListener('click', (e) => { const [x, y] = this.local(e); this.pick(x, y); });
    canvas.addEventListener('keydown', (e) => this.key(e));
    canvas.addEventListener('focus', () => { if (!this.cursor) this.cursor = this.startCursor(); this.hover(...this.cursor); });
    $('family-segment').addEventListener('change', () => { this.select(Number($('family-segment').value)); });
    $('family-reset').addEventListener('click', () => { this.choice = null; this.page.solver.request('full'); });
    window.addEventListener('resize', () => this.draw());
    $('family-box').addEventListener('toggle', () => this.draw()); // folded, it had no size to draw in
  }

  /** The problem to send: the scene's, with the chosen member (if any). */
  requestProblem(problem) { return familyRequest(problem, this.choice); }

  /** The scene changed: a chosen member belongs to the old scene. */
  forget() { this.choice = null; this.plannerWitness.clear(); this.preview(null); }

  /** A new plan reply (full, not live): the panel shows its parameter regions, or hides. */
  show(reply) {
    this.lastReply = reply;
    let entries = familySegments(reply);
    // A chosen member's reply should carry its segment's region again; if it does not, keep the last one to choose from.
    if (this.choice && !entries.some((e) => e.segment === this.choice.segment)) {
      const s = reply?.segments?.[this.choice.segment];
      entries = this.entries.filter((e) => e.segment === this.choice.segment).map((e) => ({ ...e, decision: s?.decision ?? null, reason: typeof s?.reason === 'string' ? s.reason : '' }));
    }
    if (!entries.length) { this.hide(); return; }
    // The solver frames its window around the witness, which is the chosen member after a click:
    // keep the window the student clicked in, so the plane does not jump under the pointer.
    if (this.choice) {
      entries = entries.map((e) => {
        const prev = this.entries.find((p) => p.segment === e.segment && p.region && e.region && p.region.variables.join() === e.region.variables.join());
        return prev ? { ...e, region: { ...e.region, window: prev.region.window } } : e;
      });
    }
    if (!this.choice) { this.plannerWitness.clear(); for (const e of entries) if (e.region?.witness) this.plannerWitness.set(e.segment, e.region.witness); }
    this.entries = entries;
    $('family-box').hidden = false;
    const sel = $('family-segment');
    sel.replaceChildren(...entries.map((e) => el('option', { value: String(e.segment), text: `segment ${e.segment + 1}` })));
    $('family-pick').hidden = entries.length < 2;
    const keep = this.choice?.segment ?? this.current?.segment;
    this.select(entries.some((e) => e.segment === keep) ? keep : entries[0].segment);
  }

  /** No plan to show (a new scene, an error): the panel hides. */
  hide() { this.entries = []; this.current = null; $('family-box').hidden = true; this.preview(null); }

  /** The solve with the chosen member failed as a whole (an error, say the solver refused the field). */
  showError(e) {
    if (!this.choice || $('family-box').hidden) return;
    this.status(`The solver did not plan the chosen member ${choiceWords(this.current?.region?.variables ?? [], this.choice.values)}: ${formatApiError(e)}`, 'bad');
  }

  select(segment) {
    const entry = this.entries.find((e) => e.segment === segment) ?? this.entries[0];
    this.current = entry;
    $('family-segment').value = String(entry.segment);
    this.cursor = null;
    const box = $('family-box');
    if (entry.problem) {
      this.compiled = null;
      box.dataset.state = 'unreadable';
      $('family-what').textContent = `Segment ${entry.segment + 1}: the solver sent a parameter region the page cannot read (${entry.problem}).`;
      for (const id of ['family-axes', 'family-formula-copy']) $(id).replaceChildren();
      $('family-formula').textContent = '';
      $('family-reason').textContent = '';
      this.status('', null);
      this.draw();
      return;
    }
    const r = entry.region;
    const names = this.page.scene.variables();
    this.compiled = r.formula === null ? null : compileRegion(r.formula, r.variables);
    // No exact set to shade: an approximate picture (floats, sampled times), labelled as such.
    this.approx = this.compiled && !this.compiled.error ? null : this.approximation(entry);
    box.dataset.state = this.compiled && !this.compiled.error ? 'drawn' : 'text';
    box.dataset.dims = String(r.variables.length);
    const what = r.variables.length === 2 ? `the plane of (${r.variables.join(', ')})` : `the line of ${r.variables[0]}`;
    const params = r.variables.length === 2 ? `two free parameters, ${r.variables[0]} and ${r.variables[1]},` : `one free parameter, ${r.variables[0]},`;
    const shading = this.compiled && !this.compiled.error
      ? `Green: the feasible members (the exact set${r.method ? `, computed by ${r.method.toUpperCase()}` : ''}; drawn with floats), pale red: members that fail.`
      : this.compiled?.error ? `The set's formula cannot be shaded here (${this.compiled.error.message}); its text is below.`
        : `The feasible set was ${r.exact ? 'not computed this time' : 'not computed exactly'} (the solver's reason is below), so nothing exact is shaded.`;
    const approx = this.approx ? ' Shaded instead, lighter: an APPROXIMATION, for orientation only: each member\'s path checked by floats at 48 sampled times (it can miss a short contact or a tangency). It is not the set; the solver decides every click exactly.' : '';
    $('family-what').textContent = `Segment ${entry.segment + 1} keeps ${params} after its boundary conditions: every point of ${what} is one path of the family. ${shading}${approx} Point at a member to preview its path on the scene; click it (or use the arrow keys and Enter) to plan with it: the solver certifies it exactly or says why it fails.`;
    $('family-reason').textContent = r.reason ? `The solver: ${studentText(r.reason)}.` : '';
    $('family-axes').replaceChildren(...r.variables.map((_, i) => el('li', { text: variableMeaning(r, i, names) })),
      r.directionsText ? el('li', { class: 'hint', text: r.directionsText }) : null);
    $('family-formula').textContent = r.formula ?? (r.exact ? '(not computed)' : '(not exact: no formula)');
    $('family-formula-copy').replaceChildren(r.formula ? copyButton('copy', r.formula, `the parameter region of segment ${entry.segment + 1}`) : '');
    $('family-canvas').setAttribute('aria-label', `${what} for segment ${entry.segment + 1}, window ${r.window.map((w, i) => `${r.variables[i]} from ${toText(w[0])} to ${toText(w[1])}`).join(', ')}; the feasible members are shaded. Arrow keys move a cursor, Enter plans with the member under it.`);
    this.status(this.statusText(entry), entry.decision === 'feasible' ? 'ok' : entry.decision === 'infeasible' ? 'bad' : null);
    $('family-reset').disabled = !(this.choice && this.choice.segment === entry.segment);
    this.draw();
  }

  /** The planner's witness of an entry (kept from before a member was chosen), or the reply's. */
  witnessOf(entry) { return this.plannerWitness.get(entry?.segment) ?? entry?.region?.witness ?? null; }

  /** Scrolls the panel into view and focuses its canvas (the verdict's link to it). */
  reveal() {
    const box = $('family-box');
    if (box.hidden) return;
    box.open = true;
    box.scrollIntoView({ block: 'start' });
    $('family-canvas').focus({ preventScroll: true });
  }

  /** What the panel says about the member in use: the planner's witness, or the chosen one and its verdict. */
  statusText(entry) {
    const r = entry.region;
    const chosen = this.choice && this.choice.segment === entry.segment;
    if (!chosen && !this.witnessOf(entry)) return entry.decision === 'feasible' ? 'A certified path was found.' : `${entry.decision ?? 'not decided'}: ${studentText(entry.reason)}`;
    const who = chosen ? `The chosen member ${choiceWords(r.variables, this.choice.values)}` : `The planner's witness ${choiceWords(r.variables, this.witnessOf(entry))}`;
    if (entry.decision === 'feasible') return `${who} gives a certified path: feasible (checked exactly for all times).`;
    if (entry.decision === 'infeasible') return `${who} fails: ${studentText(entry.reason)}`;
    return `${who}: ${entry.decision ?? 'not decided'}. ${studentText(entry.reason)}`;
  }

  status(text, kind) {
    const s = $('family-status');
    s.textContent = text;
    if (kind) s.dataset.kind = kind; else delete s.dataset.kind;
  }

  /** The pointer's CSS pixel, as its centre (a click and the read-out before it name the same pixel). */
  local(e) { const r = $('family-canvas').getBoundingClientRect(); return [Math.floor(e.clientX - r.left) + 0.5, Math.floor(e.clientY - r.top) + 0.5]; }
  box() { const r = $('family-canvas').getBoundingClientRect(); return plotBox(r.width, r.height, this.current?.region?.variables.length ?? 2); }

  /** The approximate test of an entry without an exact set (family.js approximateTest), or null. */
  approximation(entry) {
    const r = entry.region, p = this.page.scene.problem;
    const scaled = r.timesAre.startsWith('fractions');
    const seg = this.lastReply?.segments?.[entry.segment];
    const T = scaled ? 1 : toNumber(parseRat(String(seg?.duration ?? p.durations?.[entry.segment] ?? '')) ?? parseRat('0'));
    if (!(T > 0)) return null;
    const floats = (b) => (Array.isArray(b) ? b.map((ax) => (Array.isArray(ax) ? ax.map((v) => toNumber(parseRat(String(v)) ?? parseRat('0'))) : null)) : null);
    return approximateTest(r, {
      start: this.page.scene.points()[entry.segment], integrators: this.page.scene.integrators(), variables: this.page.scene.variables(),
      obstacles: (p.obstacles ?? []).map((o) => o?.region ?? ''), workspace: p.workspace ?? null, T,
      bounds: { vel: floats(p.velocity_bounds), acc: floats(p.acceleration_bounds) },
    }, { fixed: !scaled });
  }

  /** The membership test the drawing uses: the exact set's formula by floats, else the approximation; null: none. */
  tester() {
    if (this.compiled && !this.compiled.error) {
      const names = this.current.region.variables;
      const env = {};
      return (v) => { names.forEach((n, i) => { env[n] = v[i]; }); return Boolean(this.compiled.test(env)); };
    }
    return this.approx ?? null;
  }

  /** Is the float point v inside the shaded set as drawn? null when nothing is drawn. */
  shaded(v) {
    const test = this.tester();
    if (!test) return null;
    try { return test(v); } catch { return null; }
  }

  hover(x, y) {
    const r = this.current?.region;
    if (!r) return;
    const box = this.box();
    const at = pointedPixel(box, r.variables.length, x, y);
    if (!at) { this.hoverAt = null; this.readout(null); this.preview(null); this.draw(); return; }
    const [px, py] = at;
    this.hoverAt = [px, py];
    const values = pixelValues(box, r, px, py);
    this.readout(values, toValues(box, r, px, py));
    this.preview(values, this.shaded(toValues(box, r, px, py)));
    this.draw();
  }

  /**
   * The member `values` previewed on the scene's canvas (dashed; red where it is not shaded): its
   * input from the region's directions, integrated from the segment's start state, drawn over
   * the family's own time (s in [0, 1] for a scaled family, else t in [0, T] of the reply).
   * Floats for drawing only; nothing without the directions.
   */
  preview(values, ok = null) {
    const ws = this.page.ws;
    const r = this.current?.region;
    if (!values || !r) { if (ws.preview) ws.setPreview(null); return; }
    const input = memberInput(r, values);
    const seg = this.lastReply?.segments?.[this.current.segment];
    const start = this.page.scene.points()[this.current.segment];
    const pos = input && start ? memberPosition(input, start, this.page.scene.integrators()) : null;
    const scaled = r.timesAre.startsWith('fractions');
    const T = scaled ? 1 : toNumber(parseRat(String(seg?.duration ?? '')) ?? parseRat('0'));
    if (!pos || !(T > 0)) { ws.setPreview(null); return; }
    ws.setPreview({ pos: pos.map((axis) => axis.map(toNumber)), T, ok });
  }

  readout(values, floats = null) {
    const out = $('family-readout');
    if (!values) { out.textContent = ''; return; }
    const inside = this.shaded(floats);
    const where = inside === null ? '' : this.approx ? (inside ? ' · inside the approximate shading (not a verdict)' : ' · outside the approximate shading (not a verdict)')
      : inside ? ' · shaded: a feasible member as drawn' : ' · not shaded: this member fails as drawn';
    out.textContent = `${choiceWords(this.current.region.variables, values)}${where} · click or Enter plans with it (the solver decides exactly)`;
  }

  /** Chooses the member at the CSS pixel (x, y) (family.js pointedPixel) and re-plans with it. */
  pick(x, y) {
    const r = this.current?.region;
    if (!r) return;
    const box = this.box();
    const at = pointedPixel(box, r.variables.length, x, y);
    if (!at) return;
    const [px, py] = at;
    const values = pixelValues(box, r, px, py);
    this.choice = { segment: this.current.segment, values };
    this.cursor = [px, py];
    this.status(`Planning with ${choiceWords(r.variables, values)}…`, null);
    $('family-reset').disabled = false;
    this.draw();
    this.page.solver.request('full');
  }

  startCursor() {
    const r = this.current?.region;
    if (!r) return [0, 0];
    const box = this.box();
    const at = this.choice?.segment === this.current.segment ? this.choice.values : this.witnessOf(this.current);
    return at ? toPixel(box, r, at) : [box.left + box.w / 2, box.top + box.h / 2];
  }

  key(e) {
    if (!this.current?.region) return;
    const box = this.box();
    const step = e.shiftKey ? 1 : 8;
    const d = { ArrowLeft: [-step, 0], ArrowRight: [step, 0], ArrowUp: [0, -step], ArrowDown: [0, step] }[e.key];
    if (!this.cursor) this.cursor = this.startCursor();
    if (d) {
      e.preventDefault();
      const one = this.current.region.variables.length === 1;
      this.cursor = [Math.min(Math.max(this.cursor[0] + d[0], box.left), box.left + box.w), one ? box.top + box.h / 2 : Math.min(Math.max(this.cursor[1] + d[1], box.top), box.top + box.h)];
      this.hover(...this.cursor);
    } else if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      this.pick(...this.cursor);
    }
  }

  /** Draws the window, the shaded set, the witness and the chosen member (floats; nothing here decides). */
  draw() {
    const canvas = $('family-canvas');
    const rect = canvas.getBoundingClientRect();
    if (rect.width < 10 || rect.height < 10 || $('family-box').hidden) return;
    const dpr = window.devicePixelRatio || 1;
    const W = Math.round(rect.width), H = Math.round(rect.height);
    if (canvas.width !== Math.round(W * dpr) || canvas.height !== Math.round(H * dpr)) { canvas.width = Math.round(W * dpr); canvas.height = Math.round(H * dpr); }
    const t0 = performance.now();
    const ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, W, H);
    const r = this.current?.region;
    canvas.dataset.shaded = '0';
    if (!r) return;
    const box = this.box();
    const one = r.variables.length === 1;
    let inside = 0;
    const test = this.tester();
    if (test) {
      const exact = Boolean(this.compiled && !this.compiled.error);
      const CELL = !exact ? 6 : r.formula.length > LONG_FORMULA ? 6 : 3;
      const rows = one ? 1 : Math.ceil(box.h / CELL), cols = Math.ceil(box.w / CELL);
      for (let j = 0; j < rows; j++) {
        const py = one ? box.top + box.h / 2 : box.top + (j + 0.5) * CELL;
        for (let i = 0; i < cols; i++) {
          const px = box.left + (i + 0.5) * CELL;
          const v = toValues(box, r, px, py);
          let hit = false;
          try { hit = Boolean(test(v)); } catch { hit = false; }
          if (hit) inside++;
          ctx.fillStyle = hit ? (exact ? COLORS.inside : COLORS.approxInside) : (exact ? COLORS.outside : COLORS.approxOutside);
          ctx.fillRect(box.left + i * CELL, one ? box.top : box.top + j * CELL, Math.min(CELL, box.left + box.w - (box.left + i * CELL)), one ? box.h : Math.min(CELL, box.top + box.h - (box.top + j * CELL)));
        }
      }
    } else {
      ctx.fillStyle = '#f4f5f6';
      ctx.fillRect(box.left, box.top, box.w, box.h);
      ctx.fillStyle = COLORS.frame;
      ctx.font = '12px system-ui, sans-serif';
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText('not shaded: the set was not computed', box.left + box.w / 2, box.top + Math.min(box.h / 2, 16));
    }
    canvas.dataset.shaded = String(inside);
    // Whether the shading is the approximation (the tests tell it from the exact set by this).
    canvas.dataset.approx = test && !(this.compiled && !this.compiled.error) ? '1' : '0';
    if (canvas.dataset.approx === '1') {
      ctx.fillStyle = COLORS.frame;
      ctx.font = 'bold 11px system-ui, sans-serif';
      ctx.textAlign = 'left';
      ctx.textBaseline = 'top';
      const long = 'APPROXIMATE: floats at sampled times, not the exact set';
      ctx.fillText(ctx.measureText(long).width <= box.w - 8 ? long : 'APPROXIMATE (not the exact set)', box.left + 4, box.top + 3);
    }
    ctx.strokeStyle = COLORS.frame;
    ctx.lineWidth = 1;
    ctx.strokeRect(box.left + 0.5, box.top + 0.5, box.w - 1, box.h - 1);
    // The window's exact ends and the variables' names.
    ctx.fillStyle = COLORS.frame;
    ctx.font = '11px system-ui, sans-serif';
    ctx.textBaseline = 'top';
    ctx.textAlign = 'left';
    ctx.fillText(toText(r.window[0][0]), box.left, box.top + box.h + 4);
    ctx.textAlign = 'right';
    ctx.fillText(toText(r.window[0][1]), box.left + box.w, box.top + box.h + 4);
    ctx.textAlign = 'center';
    ctx.font = 'bold 12px system-ui, sans-serif';
    ctx.fillText(`${r.variables[0]} →`, box.left + box.w / 2, box.top + box.h + 18);
    if (!one) {
      ctx.font = '11px system-ui, sans-serif';
      ctx.textAlign = 'right';
      ctx.textBaseline = 'top';
      ctx.fillText(toText(r.window[1][1]), box.left - 4, box.top);
      ctx.textBaseline = 'bottom';
      ctx.fillText(toText(r.window[1][0]), box.left - 4, box.top + box.h);
      ctx.textBaseline = 'middle';
      ctx.font = 'bold 12px system-ui, sans-serif';
      ctx.fillText(`${r.variables[1]} ↑`, box.left - 6, box.top + box.h / 2);
    }
    // The witness (the planner's member, or the chosen one when the reply certified it) and the chosen member.
    const mark = (values, color, label, cross) => {
      const [x, y] = toPixel(box, r, values);
      if (!insideBox(box, x, y)) return;
      ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2;
      ctx.beginPath();
      if (cross) { ctx.moveTo(x - 5, y - 5); ctx.lineTo(x + 5, y + 5); ctx.moveTo(x + 5, y - 5); ctx.lineTo(x - 5, y + 5); } else ctx.arc(x, y, 5, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.font = '11px system-ui, sans-serif';
      ctx.textAlign = x > box.left + box.w - 70 ? 'right' : 'left';
      ctx.textBaseline = 'bottom';
      ctx.fillText(label, x + (ctx.textAlign === 'right' ? -8 : 8), y - 4);
    };
    const chosen = this.choice && this.choice.segment === this.current.segment ? this.choice.values : null;
    const decided = this.current.decision;
    const w = this.witnessOf(this.current);
    if (w && !(chosen && chosen.every((v, i) => toText(v) === toText(w[i])))) mark(w, COLORS.witness, 'witness', false);
    if (chosen) mark(chosen, decided === 'feasible' ? COLORS.chosen : COLORS.bad, decided === 'feasible' ? 'chosen: certified' : decided === 'infeasible' ? 'chosen: fails' : 'chosen', decided === 'infeasible');
    const c = this.hoverAt;
    if (c) {
      ctx.strokeStyle = COLORS.cursor; ctx.lineWidth = 1;
      ctx.beginPath(); ctx.moveTo(c[0] - 8, c[1]); ctx.lineTo(c[0] + 8, c[1]); ctx.moveTo(c[0], c[1] - 8); ctx.lineTo(c[0], c[1] + 8); ctx.stroke();
    }
    canvas.dataset.drawMs = (performance.now() - t0).toFixed(1); // the benchmark reads it
  }
}
