// The scene editor beside the canvas: start, waypoints and goal as exact text with buttons to
// reorder, delete and select; the obstacles (name, formula underlined as you type, hide,
// delete); the workspace formula. Every change goes to the scene and then `page.edited`.
import { parseRat, rat, toText } from '../rational.js';
import { compileRegion } from '../region.js';
import { diskFormula, freeSpot } from '../shapes.js';
import { PALETTE } from './workspace.js';
import { parsePos } from './results.js';
import { $, el, showProblems, showSourceError } from './dom.js';

// Huge scenes (the format allows 10000 waypoints) list the first rows only, so the page stays quick.
export const MAX_ROWS = 150;

/** A coordinate the page cannot read, in words (the last good value stays in use). */
export const coordinateProblem = (name, text, last) => `${name}: "${String(text).trim()}" is not an exact number (write 3, 0.75 or 19/12); the last valid value ${last} is used`;

/** What the derivative fields under each point mean ('v', 'a', 'j'), in words; '' for a chain of one. */
export function pointsHint(shorts, shared = null) {
  if (!shorts.length) return '';
  const words = { v: 'v the velocity', a: 'a the acceleration', j: 'j the jerk' };
  const list = shorts.map((s) => words[s]).join(', ');
  return `Under each point: ${list} the robot has there, per axis (exact numbers; empty is 0, so a point left empty is passed at rest). A non-zero velocity (drawn as an arrow on the canvas) bends the paths of the segments next to that point: they no longer start or end at rest.${shared ? ` With continuity ${shared}, a waypoint's ${shared === 'velocity' ? 'velocity' : 'velocity or acceleration'} left empty on every axis ("free") is chosen by the planner, the same for both segments meeting there; a value you type (0 too) is kept.${shared === 'acceleration' && !shorts.includes('a') ? ' With 2 integrators the acceleration is the input, not a field here: at every waypoint it is shared by the two segments (the planner chooses it).' : ''}` : ''}`;
}

/** How a region formula reads: 'error', 'closed (solid)', 'open (dashed)' or 'mixed'. */
export function regionKind(compiled) {
  if (compiled.error) return 'error';
  return compiled.closedness === 'closed' ? 'closed (solid)' : compiled.closedness === 'open' ? 'open (dashed)' : 'mixed';
}

export class Editor {
  /** `page` gives scene, ws, edited(kind, delay) and settings (durations follow point edits). */
  constructor(page) {
    this.page = page;
    this.pointProblems = new Map();
    $('add-point').addEventListener('click', () => {
      const i = this.page.scene.appendWaypoint();
      this.pointsChanged();
      $('points').children[i]?.querySelector('input')?.focus();
      this.page.edited('full', 0);
    });
    $('add-obstacle').addEventListener('click', () => this.addStarterObstacle());
    $('workspace-formula').addEventListener('input', () => {
      const text = $('workspace-formula').value;
      this.page.scene.setWorkspace(text);
      const c = text.trim() ? compileRegion(text, this.page.scene.variables()) : {};
      showSourceError($('workspace-error'), text, c.error);
      this.page.ws.invalidateRegions();
      this.page.edited('full', 300, { key: 'workspace' });
    });
  }

  render() {
    this.renderPoints();
    this.renderObstacles();
    $('workspace-formula').value = typeof this.page.scene.problem.workspace === 'string' ? this.page.scene.problem.workspace : '';
    showSourceError($('workspace-error'), '', null);
  }

  /** The points were added, removed or reordered: the list, and fixed durations that follow them. */
  pointsChanged() {
    this.page.settings.showDurations();
    this.renderPoints();
  }

  // ----- points ------------------------------------------------------------------------------
  renderPoints() {
    const { scene } = this.page;
    this.pointProblems.clear();
    this.pointProblem('', null);
    const all = scene.points();
    const n = all.length;
    const names = scene.variables();
    const list = n > MAX_ROWS ? all.slice(0, MAX_ROWS) : all;
    $('points').replaceChildren(...list.map((pt, i) => {
      const name = scene.pointName(i, n);
      const inputs = names.map((v, a) => {
        const input = el('input', { type: 'text', value: String(pt?.position?.[a] ?? ''), ariaLabel: `${name} ${v}`, spellcheck: false, dataAxis: String(a) });
        input.addEventListener('input', () => {
          const r = parseRat(input.value);
          input.setAttribute('aria-invalid', String(!r));
          // In words too: a red border alone did not say that the last good value is still used.
          this.pointProblem(`${name} ${v}`, r ? null : coordinateProblem(`${name} ${v}`, input.value, String(scene.points()[i]?.position?.[a] ?? '')));
          if (!r) return;
          scene.setCoordinate(i, a, toText(r));
          this.page.edited('full', 250, { key: `point ${i} ${a}` });
        });
        return el('label', { class: 'check' }, el('span', { text: v, ariaHidden: 'true' }), input);
      });
      // The velocity (and for longer chains the acceleration, jerk) at the point: exact text, empty is 0.
      const derivs = scene.derivativeFields().map(([field, short]) => el('span', { class: 'deriv' }, el('span', { text: short, ariaHidden: 'true', title: field === 'velocity' ? 'velocity' : short === 'a' ? 'acceleration' : 'jerk' }),
        ...names.map((v, a) => {
          const what = `${name} ${field === 'velocity' ? 'velocity' : short === 'a' ? 'acceleration' : 'jerk'} ${v}`;
          // Under continuity a waypoint's velocity (acceleration) left empty on every axis is free: the planner chooses it.
          const shared = scene.sharedWhenEmpty(i, field);
          const input = el('input', { type: 'text', value: scene.derivative(i, field, a), placeholder: shared ? 'free' : '0', ariaLabel: `${what}${shared ? ' (empty on every axis: free, chosen by the planner)' : ''}`, spellcheck: false, dataDeriv: field, dataAxis2: String(a) });
          input.addEventListener('input', () => {
            const r = input.value.trim() === '' ? rat(0) : parseRat(input.value);
            input.setAttribute('aria-invalid', String(!r));
            this.pointProblem(what, r ? null : coordinateProblem(what, input.value, scene.derivative(i, field, a) || (shared ? 'free' : '0')));
            if (!r) return;
            const siblings = [...(input.closest('.deriv')?.querySelectorAll('input') ?? [])];
            if (shared && siblings.every((x) => x.value.trim() === '')) scene.clearDerivative(i, field);
            else scene.setDerivative(i, field, a, input.value.trim() === '' ? '0' : toText(r));
            this.page.edited('full', 250, { key: `${field} ${i} ${a}` });
          });
          return input;
        })));
      const wp = i > 0 && i < n - 1;
      const move = (d) => () => {
        scene.moveWaypoint(i, d);
        this.pointsChanged();
        // Keep the keyboard on the moved point: the same arrow if it can go on, else the other one.
        const row = $('points').children[i + d];
        (row?.querySelector(`[data-move="${d}"]:not(:disabled)`) ?? row?.querySelector('[data-move]:not(:disabled)'))?.focus();
        this.page.edited('full', 0);
      };
      return el('li', { ariaCurrent: String(i === scene.selected) },
        // Short visible names (the canvas numbers waypoints the same way); the controls' labels say them in full.
        el('span', { class: 'name', text: i === 0 ? 'start' : i === n - 1 ? 'goal' : `#${i}`, title: name }), ...inputs,
        wp ? el('button', { type: 'button', class: 'icon', text: '↑', ariaLabel: `move ${name} earlier`, disabled: i === 1, dataMove: '-1', onclick: move(-1) }) : null,
        wp ? el('button', { type: 'button', class: 'icon', text: '↓', ariaLabel: `move ${name} later`, disabled: i === n - 2, dataMove: '1', onclick: move(1) }) : null,
        wp ? el('button', { type: 'button', class: 'icon', text: '✕', ariaLabel: `delete ${name}`, onclick: () => this.removePoint(i) }) : null,
        el('button', { type: 'button', class: 'icon', text: '◎', ariaLabel: `select ${name} on the canvas`, onclick: () => { this.page.ws.select(i); $('workspace').focus(); } }),
        derivs.length ? el('div', { class: 'derivs' }, ...derivs) : null);
    }));
    const cont = ['velocity', 'acceleration'].includes(scene.problem.continuity) && all.length > 2 ? scene.problem.continuity : null;
    $('points-hint').textContent = pointsHint(scene.derivativeFields().map(([, short]) => short), cont);
    if (n > MAX_ROWS) $('points').append(el('li', { class: 'hint', text: `… and ${n - MAX_ROWS} more points up to the goal, not listed (select them on the canvas with N and P, or edit the file)` }));
  }
  pointProblem(key, text) {
    if (text) this.pointProblems.set(key, text); else this.pointProblems.delete(key);
    showProblems($('points-error'), this.pointProblems);
  }
  /** Point `i` moved on the canvas: its row shows the new values (a mistake typed there is gone). */
  updatePointRow(i) {
    const { scene } = this.page;
    const row = $('points').children[i];
    if (!row || i >= MAX_ROWS) return;
    const pos = scene.points()[i]?.position ?? [];
    for (const input of row.querySelectorAll('input[data-axis]')) {
      input.value = String(pos[Number(input.dataset.axis)] ?? '');
      if (input.getAttribute('aria-invalid') === 'true') { input.setAttribute('aria-invalid', 'false'); this.pointProblem(`${scene.pointName(i)} ${scene.variables()[Number(input.dataset.axis)]}`, null); }
    }
  }
  markSelected() {
    [...$('points').children].forEach((li, i) => li.setAttribute('aria-current', String(i === this.page.scene.selected)));
  }
  removePoint(i) {
    if (!this.page.scene.removeWaypoint(i)) return;
    this.pointsChanged();
    this.page.edited('full', 0);
  }

  // ----- obstacles and the workspace ---------------------------------------------------------
  renderObstacles() {
    const { scene, ws } = this.page;
    const obs = Array.isArray(scene.problem.obstacles) ? scene.problem.obstacles : [];
    $('obstacles').replaceChildren(...obs.map((o, i) => {
      const name = el('input', { type: 'text', class: 'oname', value: String(o?.name ?? ''), ariaLabel: `obstacle ${i + 1} name`, spellcheck: false });
      name.addEventListener('input', () => { scene.problem.obstacles[i].name = name.value; this.page.edited('full', 400, { key: `name ${i}` }); });
      const region = el('input', { type: 'text', class: 'region', value: String(o?.region ?? ''), ariaLabel: `obstacle ${i + 1} region formula`, spellcheck: false });
      const err = el('div', { class: 'src-error', role: 'alert' });
      err.hidden = true;
      const kind = el('span', { class: 'kind' });
      const check = () => {
        const c = compileRegion(region.value, scene.variables());
        showSourceError(err, region.value, c.error);
        region.setAttribute('aria-invalid', String(Boolean(c.error)));
        kind.textContent = regionKind(c);
      };
      check();
      region.addEventListener('input', () => { scene.problem.obstacles[i].region = region.value; check(); ws.invalidateRegions(); this.page.edited('full', 300, { key: `region ${i}` }); });
      const hide = el('input', { type: 'checkbox', checked: scene.hidden.has(i), ariaLabel: `hide obstacle ${i + 1} (it is still checked)` });
      hide.addEventListener('change', () => { scene.setHidden(i, hide.checked); ws.invalidateRegions(); this.page.record(); });
      const pick = el('button', { type: 'button', class: 'icon', text: '◎', ariaLabel: `select obstacle ${i + 1} on the canvas (then Shift with arrows moves it)`, onclick: () => { ws.selectObstacle(i); $('workspace').focus(); } });
      const del = el('button', { type: 'button', class: 'icon', text: '✕', ariaLabel: `delete obstacle ${i + 1}` });
      del.addEventListener('click', () => { scene.removeObstacle(i); ws.selectObstacle(-1); this.renderObstacles(); ws.invalidateRegions(); this.page.edited('full', 0); });
      return el('li', {},
        el('div', { class: 'row' }, el('span', { class: 'swatch', ariaHidden: 'true' }), name, kind,
          el('label', { class: 'check' }, hide, el('span', { text: 'hide' })), pick, del),
        region, err);
    }));
    // Swatch colours through the CSSOM (no inline style attribute, which the CSP would refuse).
    [...$('obstacles').querySelectorAll('.swatch')].forEach((s, i) => { s.style.background = PALETTE[i % PALETTE.length]; });
  }
  /** Obstacle `i` changed on the canvas: its formula field shows the new text. */
  updateObstacleRow(i) {
    const input = $('obstacles').children[i]?.querySelector('.region');
    if (input) { input.value = String(this.page.scene.obstacles()[i]?.region ?? ''); input.setAttribute('aria-invalid', 'false'); }
  }
  /** The row of the obstacle selected on the canvas is marked (-1: none). */
  markObstacle(i) {
    [...$('obstacles').children].forEach((li, k) => li.setAttribute('aria-current', String(k === i)));
  }
  showRegionError(i, error) {
    const row = $('obstacles').children[i];
    if (row) showSourceError(row.querySelector('.src-error'), this.page.scene.problem.obstacles[i]?.region ?? '', error);
  }
  showWorkspaceError(error) {
    showSourceError($('workspace-error'), this.page.scene.problem.workspace ?? '', error);
  }
  /** "Add a formula": a starter disk of radius 1/4 near the middle of the view, clear of every point. */
  addStarterObstacle() {
    const { scene, ws } = this.page;
    const pts = scene.points().map((p) => parsePos(p?.position) ?? [NaN, NaN]);
    const c = freeSpot(pts, [ws.view.cx, ws.view.cy], 3 / 4);
    scene.addObstacle(`obstacle ${scene.obstacles().length + 1}`, diskFormula(c, rat(1, 4), true));
    this.renderObstacles();
    $('obstacles').lastElementChild?.querySelector('.region')?.focus();
    ws.invalidateRegions();
    this.page.edited('full', 0);
  }
}
