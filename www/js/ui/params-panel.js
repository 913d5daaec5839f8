// Sliders bound to rationals of the scene (params.js): pick a coordinate, a bound, a shape's
// radius or a number of a formula, then drag the slider (or use its arrow keys): the value moves
// along the snap grid, exactly, and the scene re-solves live (a full solve when it is let go).
import { toDecimal, toText } from '../rational.js';
import { bindables, paramKey, readParam, sliderRange, sliderValue, writeParam } from '../params.js';
import { $, el } from './dom.js';

export class ParamsPanel {
  /** `page` gives scene, canvas (snap step), editor, settings, ws and edited(kind, delay). */
  constructor(page) {
    this.page = page;
    this.sliders = []; // {desc, label, range, step}
    $('param-pick').addEventListener('focus', () => this.fillPicker());
    $('sliders-box').addEventListener('toggle', () => this.fillPicker());
    $('add-slider').addEventListener('click', () => this.add($('param-pick').value));
  }

  /** The parameters the scene has now, as the picker's options. */
  fillPicker() {
    const { scene } = this.page;
    const keep = $('param-pick').value;
    const taken = new Set(this.sliders.map((s) => paramKey(s.desc)));
    $('param-pick').replaceChildren(...bindables(scene.problem, scene.variables()).filter((b) => !taken.has(paramKey(b.desc)))
      .map((b) => el('option', { value: paramKey(b.desc), text: b.label })));
    if ([...$('param-pick').options].some((o) => o.value === keep)) $('param-pick').value = keep;
  }

  add(key) {
    if (!key) return;
    const { scene } = this.page;
    const found = bindables(scene.problem, scene.variables()).find((b) => paramKey(b.desc) === key);
    if (!found) return;
    this.sliders.push({ desc: found.desc, label: found.label });
    this.render();
    this.fillPicker();
    $('sliders').lastElementChild?.querySelector('input[type=range]')?.focus();
  }

  /** Another scene: no sliders. */
  reset() {
    this.sliders = [];
    this.render();
  }

  /** Every slider at its parameter's value now (after an edit elsewhere, an undo). */
  render() {
    const { scene } = this.page;
    const step = this.page.canvas.snapStep();
    $('sliders').replaceChildren(...this.sliders.map((s, i) => {
      const value = readParam(scene.problem, s.desc, scene.variables());
      const out = el('output', { class: 'exact', text: value ? show(value) : 'gone (the scene changed)' });
      const range = value ? sliderRange(value, step, s.desc.param ?? s.desc.kind) : null;
      s.range = range;
      s.step = step;
      const input = el('input', { type: 'range', min: '0', max: String(range?.steps ?? 1), step: '1', value: String(range?.at ?? 0), ariaLabel: `slider: ${s.label}`, disabled: !value });
      input.addEventListener('input', () => this.move(s, Number(input.value), out, 'live'));
      input.addEventListener('change', () => this.move(s, Number(input.value), out, 'full'));
      const del = el('button', { type: 'button', class: 'icon', text: '✕', ariaLabel: `remove the slider of ${s.label}`, onclick: () => { this.sliders.splice(i, 1); this.render(); this.fillPicker(); } });
      return el('li', {}, el('span', { class: 'slabel', text: s.label }), el('div', { class: 'row' }, input, out, del));
    }));
  }

  move(s, k, out, kind) {
    const { scene, editor, ws } = this.page;
    const value = sliderValue(s.range, s.step, k);
    try {
      writeParam(scene.problem, s.desc, value, scene.variables());
    } catch (e) {
      out.textContent = `not used: ${e.message}`;
      return;
    }
    out.textContent = show(value);
    const d = s.desc;
    if (d.kind === 'point') editor.updatePointRow(d.index);
    else if (d.kind === 'bound') this.page.settings.render();
    else { editor.updateObstacleRow(d.obstacle); ws.invalidateRegions(); }
    this.page.edited(kind, 0, { key: `slider ${paramKey(d)}` });
  }
}

/** "= 3/2 (1.5)": the exact value with its decimal. */
const show = (r) => `= ${toText(r)}${r.d === 1n ? '' : ` (${toDecimal(r, 4)})`}`;
