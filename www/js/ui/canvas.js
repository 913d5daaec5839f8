// The canvas and its tools: the tool bar (a radio group), the Workspace (ui/workspace.js) wired
// to the scene, and the obstacles the shape tools draw, as exact formulas (shapes.js).
import { approxNumber } from '../format.js';
import { mul, neg, parseRat, rat, snap, sub, toNumber } from '../rational.js';
import { compileRegion } from '../region.js';
import { dragHandle, recognizeShape, shapeFormula, shapeHandles, translateRegion, translateShape } from '../shape-edit.js';
import { boxFormula, diskFormula, ellipseFormula, halfPlaneFormula, polygonFormula } from '../shapes.js';
import { Workspace } from './workspace.js';
import { $, el } from './dom.js';

export const TOOLS = Object.freeze([
  ['select', 'Move / pan', 'drag a point to move it; click an obstacle to select it, drag it to move it, drag its handles to resize it; drag elsewhere to pan; wheel zooms'],
  ['waypoint', 'Waypoint', 'click to add a waypoint on the nearest segment; drag to move'],
  ['disk', 'Disk', 'press at the centre, drag to the radius'],
  ['box', 'Box', 'drag from one corner to the opposite one'],
  ['ellipse', 'Ellipse', 'press at the centre, drag to a corner of its bounding box'],
  ['halfplane', 'Half-plane', 'drag along the boundary line; the obstacle is on the left of the drag'],
  ['polygon', 'Polygon', 'click the corners; click the first corner, double-click or press Enter to close'],
]);

/** The hint line for a tool; the shape tools need a pointer, so say where the keyboard way is. */
export function toolHint(id) {
  const t = TOOLS.find((x) => x[0] === id);
  return t[2] + (['select', 'waypoint'].includes(id) ? '' : ' (without a mouse: "Add a formula" in the obstacle list)');
}

/** The tool `d` steps from `id` (wrapping). */
export const toolAfter = (id, d) => TOOLS[(TOOLS.findIndex((t) => t[0] === id) + d + TOOLS.length) % TOOLS.length][0];

/**
 * The exact formula (in x and y) of a drawn shape: `shape` is {a, b} ([Rat, Rat] each) or
 * {points} for a polygon; a disk's radius is rounded to the snap grid `step` (at least one
 * step). Throws an Error saying why there is no obstacle (a degenerate shape).
 */
export function shapeRegion(kind, shape, { closed, step }) {
  const abs = (r) => (r.n < 0n ? neg(r) : r);
  switch (kind) {
    case 'disk': {
      const r = Math.hypot(toNumber(sub(shape.b[0], shape.a[0])), toNumber(sub(shape.b[1], shape.a[1])));
      return diskFormula(shape.a, mul(rat(Math.max(1, Math.round(r / toNumber(step)))), step), closed);
    }
    case 'box': return boxFormula(shape.a, shape.b, closed);
    case 'ellipse': return ellipseFormula(shape.a, abs(sub(shape.b[0], shape.a[0])), abs(sub(shape.b[1], shape.a[1])), closed);
    case 'halfplane': return halfPlaneFormula(shape.a, shape.b, closed);
    case 'polygon': return polygonFormula(shape.points, closed);
    default: throw new Error(`no tool ${kind}`);
  }
}

export class Canvas {
  /** `page` gives scene, editor, results (for the robot's height) and edited(kind, delay). */
  constructor(page) {
    this.page = page;
    this.tool = 'select';
    const scene = () => page.scene;
    const snapStep = () => parseRat($('snap').value) ?? parseRat('1/4');
    this.snapStep = snapStep;
    const ws = new Workspace($('workspace'), {
      problem: () => scene().problem,
      variables: () => scene().variables(),
      hidden: () => scene().hidden,
      tool: () => this.tool,
      snapStep,
      closed: () => $('closed').checked,
      zSlice: () => (scene().dimension() > 2 ? (ws?.robot?.pos?.[2] ?? approxNumber(String(scene().problem.start?.position?.[2] ?? '0'))) : 0),
      movePoint: (i, q, phase) => {
        if (q) {
          if (!scene().movePoint(i, q)) return;
          page.editor.updatePointRow(i);
        }
        // While dragging the banner changes tens of times a second: a screen reader would read
        // every live preview. aria-busy holds the announcements until the full solve after the release.
        if (phase === 'drag') $('verdict').setAttribute('aria-busy', 'true'); else $('verdict').removeAttribute('aria-busy');
        page.edited(phase === 'drag' ? 'live' : 'full', phase === 'key' ? 150 : 0, { key: phase === 'key' ? `nudge ${i}` : null });
      },
      addPoint: (seg, q) => {
        const i = scene().insertWaypoint(seg, q);
        page.editor.pointsChanged();
        page.edited('live', 0);
        return i;
      },
      removePoint: (i) => page.editor.removePoint(i),
      select: (i) => { scene().selected = i; page.editor.markSelected(); },
      addObstacle: (kind, shape) => this.addShape(kind, shape),
      obstacleAt: (x, y, pxPerUnit) => this.obstacleAt(x, y, pxPerUnit),
      handles: (i) => { const sh = this.shapeOf(i); return sh ? shapeHandles(sh) : []; },
      dragObstacle: (i, drag, phase) => this.dragObstacle(i, drag, phase),
      selectObstacle: (i) => page.editor.markObstacle(i),
      velocities: () => scene().points().map((p) => (Array.isArray(p?.velocity) ? p.velocity.map((c) => approxNumber(String(c))) : null)),
      cursor: (text) => { $('cursor').textContent = text; },
      hint: (text) => { $('tool-hint').textContent = text; },
    });
    this.ws = ws;
    $('tools').addEventListener('keydown', (e) => {
      const d = e.key === 'ArrowRight' || e.key === 'ArrowDown' ? 1 : e.key === 'ArrowLeft' || e.key === 'ArrowUp' ? -1 : 0;
      if (!d) return;
      e.preventDefault();
      this.setTool(toolAfter(this.tool, d));
      $('tools').querySelector('[aria-checked=true]').focus();
    });
    $('zoom-in').addEventListener('click', () => ws.zoom(1.25));
    $('zoom-out').addEventListener('click', () => ws.zoom(0.8));
    $('fit').addEventListener('click', () => ws.fitScene());
    $('tools').replaceChildren(...TOOLS.map(([id, label, hint]) => el('button', {
      type: 'button', role: 'radio', ariaChecked: String(id === this.tool), dataTool: id, text: label, title: hint, tabIndex: id === this.tool ? 0 : -1,
      onclick: () => this.setTool(id),
    })));
    this.setTool('select');
  }

  setTool(id) {
    this.tool = id;
    for (const b of $('tools').children) { b.setAttribute('aria-checked', String(b.dataset.tool === id)); b.tabIndex = b.dataset.tool === id ? 0 : -1; }
    $('tool-hint').textContent = toolHint(id);
    $('workspace').style.cursor = ''; // the drawing tools' crosshair (the select tool sets its own as the pointer moves)
    this.ws.poly = [];
    this.ws.render();
  }

  addShape(kind, shape) {
    const { scene } = this.page;
    let region;
    try {
      region = shapeRegion(kind, shape, { closed: $('closed').checked, step: this.snapStep() });
    } catch (e) {
      $('tool-hint').textContent = `no obstacle: ${e.message}`;
      return;
    }
    const name = scene.nextName(kind);
    region = scene.problem.obstacles[scene.addObstacle(name, region)].region;
    // A polygon's formula can be long: the hint line stays short (the list on the right has it all).
    $('tool-hint').textContent = region.length <= 80 ? `added ${name}: ${region}` : `added ${name} (its exact formula is in the obstacle list)`;
    this.page.editor.renderObstacles();
    this.ws.invalidateRegions();
    this.page.edited('full', 0);
  }
  // ----- obstacles on the canvas (shape-edit.js) ---------------------------------------------
  /** Obstacle `i` as a shape the tools make, or null (a free formula: it can only be moved). */
  shapeOf(i) {
    const { scene } = this.page;
    const region = scene.obstacles()[i]?.region;
    const c = this.shapeCache;
    if (c && c.index === i && c.region === region) return c.shape;
    const v = this.ws.view, step = this.snapStep();
    // A half-plane's handles are two points of its line, the first the one nearest the view's centre.
    const shape = scene.dimension() === 2 ? recognizeShape(region, scene.variables(), [snap(v.cx, step), snap(v.cy, step)]) : null;
    this.shapeCache = { index: i, region, shape };
    return shape;
  }

  /** The topmost shown obstacle containing the world point (x, y), or -1; a half-plane only near its line. */
  obstacleAt(x, y, pxPerUnit) {
    const { scene } = this.page;
    const vars = scene.variables();
    const obs = scene.obstacles();
    for (let i = obs.length - 1; i >= 0; i--) {
      if (scene.hidden.has(i) || typeof obs[i]?.region !== 'string') continue;
      const sh = this.shapeOf(i);
      if (sh?.kind === 'halfplane') {
        const [px, py] = sh.p.map(toNumber), [qx, qy] = sh.q.map(toNumber);
        const d = Math.abs((qx - px) * (y - py) - (qy - py) * (x - px)) / Math.hypot(qx - px, qy - py);
        if (d * pxPerUnit <= 8) return i;
        continue;
      }
      // Compiled once per formula (picking runs on every pointer move, for the cursor).
      if (!this.compiled || this.compiled.size > 200) this.compiled = new Map();
      const key = `${vars.join()}|${obs[i].region}`;
      if (!this.compiled.has(key)) this.compiled.set(key, compileRegion(obs[i].region, vars));
      const c = this.compiled.get(key);
      const env = { [vars[0]]: x, [vars[1] ?? 'y']: y };
      if (vars[2]) env[vars[2]] = this.ws.host.zSlice();
      if (!c.error && c.test(env)) return i;
    }
    return -1;
  }

  /**
   * Moves obstacle `i` by `drag.to - drag.from`, or its handle `drag.handle` to `drag.to`, from
   * the obstacle as it was when the drag began (so a drag is one exact substitution, not many).
   */
  dragObstacle(i, drag, phase) {
    const { scene } = this.page;
    const o = scene.obstacles()[i];
    if (!o) return;
    if (!drag.start) drag.start = { region: o.region, shape: this.shapeOf(i) };
    const { region, shape } = drag.start;
    const vars = scene.variables();
    const d = [sub(drag.to[0], drag.from[0]), sub(drag.to[1], drag.from[1]), rat(0)];
    let text, next = null;
    try {
      if (drag.handle !== null) next = dragHandle(shape, drag.handle, drag.to, this.snapStep());
      else if (shape) next = translateShape(shape, d);
      text = next ? shapeFormula(next, vars) : translateRegion(region, vars, d);
    } catch (e) {
      $('tool-hint').textContent = `not moved: ${e.message}`; // a degenerate shape: the last good one stays
      return;
    }
    o.region = text;
    this.page.editor.updateObstacleRow(i);
    this.ws.invalidateRegions();
    if (phase === 'drag') $('verdict').setAttribute('aria-busy', 'true'); else $('verdict').removeAttribute('aria-busy');
    // The handles follow the drag (a half-plane's line ends stay where they were dragged to).
    this.shapeCache = { index: i, region: text, shape: next };
    this.page.edited(phase === 'drag' ? 'live' : 'full', phase === 'key' ? 150 : 0, { key: phase === 'key' ? `nudge obstacle ${i}` : null });
  }
}
