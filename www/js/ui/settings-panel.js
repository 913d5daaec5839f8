// The Settings panel: integrators, input degree, initial acceleration, bounds per axis,
// durations and the work budget, as the problem file's fields. What cannot be used is named in
// words next to the fields (settings.js reads the text), never dropped silently.
import { durationsText, familyExplanation, parseBound, parseBudget, parseDurations } from '../settings.js';
import { $, el, showProblems } from './dom.js';

const BOUND_KEYS = [['velocity_bounds', 'velocity'], ['acceleration_bounds', 'acceleration']];

/**
 * The bounds of `key` from the fields' text per axis ([[lo, hi], ...]): {bounds: [[lo, hi] |
 * null] | null (none on any axis), invalid: [[badLo, badHi]] per axis, problem: text | null}.
 * With a problem the bounds are not applied (the caller keeps the previous ones).
 */
export function readBoundFields(key, names, texts) {
  const what = BOUND_KEYS.find(([k]) => k === key)[1];
  const out = [];
  const invalid = [];
  let problem = null;
  for (let a = 0; a < names.length; a++) {
    const b = parseBound(texts[a][0], texts[a][1], `${what} bounds on ${names[a]}`);
    invalid.push([Boolean(b.problem && b.badLo), Boolean(b.problem && b.badHi)]);
    if (b.problem) { problem ??= b.problem; continue; }
    out.push(b.bound ?? null);
  }
  return { bounds: problem || out.every((b) => b === null) ? null : out, invalid, problem };
}

export class SettingsPanel {
  /** `page` gives scene and edited(kind, delay). */
  constructor(page) {
    this.page = page;
    this.problems = new Map(); // by field: what cannot be used, in words
    const problem = () => this.page.scene.problem;
    // The points list shows a velocity (and the higher derivatives) per point as the chain has them.
    $('integrators').addEventListener('change', () => { problem().integrators = Number($('integrators').value); this.page.editor.renderPoints(); this.explain(); this.page.edited('full', 0); });
    $('input-degree').addEventListener('change', () => {
      const v = $('input-degree').value;
      if (v === '') delete problem().input_degree; else problem().input_degree = Number(v);
      this.explain();
      this.page.edited('full', 0);
    });
    $('initial-acceleration').addEventListener('change', () => {
      const v = $('initial-acceleration').value;
      if (v) problem().initial_acceleration = v; else delete problem().initial_acceleration;
      this.explain();
      this.page.edited('full', 0);
    });
    // Sent only when set (a solver without continuity refuses the field, and says so).
    $('continuity').addEventListener('change', () => {
      const v = $('continuity').value;
      if (v) problem().continuity = v; else delete problem().continuity;
      $('continuity').removeAttribute('aria-invalid');
      this.explain();
      this.page.editor.renderPoints(); // waypoint fields left empty are free under continuity
      this.page.edited('full', 0);
    });
    $('durations-mode').addEventListener('change', () => this.readDurations());
    $('durations').addEventListener('input', () => this.readDurations());
    $('budget').addEventListener('input', () => {
      const { problem: bad } = parseBudget($('budget').value);
      $('budget').setAttribute('aria-invalid', String(Boolean(bad)));
      this.problem('budget', bad ?? null);
      // The verdict was reached under the old budget: solve again (or mark it out of date).
      this.page.edited('full', 300, { scene: false });
    });
  }

  /** The work budget to send (null: the solver's default). */
  budget() { return parseBudget($('budget').value).budget; }

  render() {
    const p = this.page.scene.problem;
    $('integrators').value = String(p.integrators ?? 2);
    const deg = $('input-degree');
    deg.replaceChildren(el('option', { value: '', text: '(default: 2)' }), ...Array.from({ length: 9 }, (_, k) => el('option', { value: String(k), text: String(k) })));
    deg.value = p.input_degree === undefined ? '' : String(p.input_degree);
    $('initial-acceleration').value = p.initial_acceleration ?? '';
    $('continuity').value = ['position', 'velocity', 'acceleration'].includes(p.continuity) ? p.continuity : '';
    this.explain();
    const names = this.page.scene.variables();
    const rows = [];
    for (const [key, what] of BOUND_KEYS) {
      names.forEach((v, a) => {
        const b = Array.isArray(p[key]) ? p[key][a] : null;
        const mk = (k, side) => {
          const input = el('input', { type: 'text', value: Array.isArray(b) ? String(b[k]) : '', ariaLabel: `${what} ${side} bound on ${v}`, placeholder: side, spellcheck: false, dataKey: key, dataAxis: String(a), dataSide: String(k) });
          input.addEventListener('input', () => this.readBounds(key));
          return input;
        };
        rows.push(el('div', { class: 'bound-row' }, el('span', { text: `${what[0]} ${v}` }), mk(0, 'lower'), mk(1, 'upper')));
      });
    }
    $('bounds').replaceChildren(...rows);
    const fixed = Array.isArray(p.durations);
    $('durations-mode').value = fixed ? 'fixed' : 'free';
    $('durations').hidden = !fixed;
    $('durations').value = fixed ? durationsText(p.durations) : '';
    $('durations').removeAttribute('aria-invalid');
    for (const key of ['velocity_bounds', 'acceleration_bounds', 'durations']) this.problem(key, null);
  }

  /** The family settings in words under the fields (settings.js). */
  explain() {
    $('family-explain').replaceChildren(...familyExplanation(this.page.scene.problem).map((t) => el('li', { text: t })));
    // What the solver would refuse for this chain (the explanation says why): velocity and
    // acceleration need 2 integrators (with 2 the shared acceleration is the input's value).
    const k = this.page.scene.integrators();
    for (const o of $('continuity').options) {
      const need = { velocity: 2, acceleration: 2 }[o.value] ?? 0;
      o.disabled = k < need && $('continuity').value !== o.value;
      o.title = k < need ? `needs ${need} or more integrators` : '';
    }
  }

  /** Fixed durations changed with the points (one entry per segment): the field shows them. */
  showDurations() {
    const p = this.page.scene.problem;
    if (!Array.isArray(p.durations)) return;
    $('durations').value = durationsText(p.durations);
    $('durations').removeAttribute('aria-invalid');
    this.problem('durations', null);
  }

  problem(key, text) {
    if (text) this.problems.set(key, text); else this.problems.delete(key);
    showProblems($('settings-error'), this.problems);
  }

  readBounds(key) {
    const names = this.page.scene.variables();
    const fields = names.map((_, a) => [0, 1].map((k) => $('bounds').querySelector(`[data-key="${key}"][data-axis="${a}"][data-side="${k}"]`)));
    const r = readBoundFields(key, names, fields.map((pair) => pair.map((f) => f.value)));
    fields.forEach((pair, a) => pair.forEach((f, k) => f.setAttribute('aria-invalid', String(r.invalid[a][k]))));
    this.problem(key, r.problem);
    if (r.problem) return;
    if (r.bounds) this.page.scene.problem[key] = r.bounds; else delete this.page.scene.problem[key];
    this.page.edited('full', 300, { key });
  }

  readDurations() {
    const p = this.page.scene.problem;
    if ($('durations-mode').value === 'free') {
      delete p.durations; $('durations').hidden = true; this.problem('durations', null); this.page.edited('full', 0); return;
    }
    $('durations').hidden = false;
    const { durations, problems } = parseDurations($('durations').value, this.page.scene.points().length - 1);
    $('durations').setAttribute('aria-invalid', String(problems.length > 0));
    this.problem('durations', problems.join('; ') || null);
    p.durations = durations;
    this.page.edited('full', 300, { key: 'durations' });
  }
}
