// The workspace canvas: grid and axes, regions filled by evaluating their formulas on a screen
// grid (float drawing only), start / goal / waypoint markers, the planned path per segment, the
// first contact point, the robot; pointer and keyboard editing. It edits the problem through the
// callbacks it is given and never decides anything.
import { boundarySegments, compileRegion, crossingOf, rasterize } from '../region.js';
import { add, neg, parseRat, rat, snap, toNumber, toText } from '../rational.js';
import { approxNumber, evalPoly } from '../format.js';
import { fit, gridStep, makeView, pan, toScreen, toWorld, visibleBox, zoomAt } from '../view.js';

export const PALETTE = ['#c2410c', '#7c3aed', '#0e7490', '#be123c', '#4d7c0f', '#a16207', '#1d4ed8', '#9d174d', '#047857', '#6b21a8'];
const CELL = 2; // CSS pixels per region sample
const HIT = 11;
const SEG_COLORS = { feasible: '#1f7a3a', infeasible: '#a3291f', unknown: '#8a5a00', none: '#2457a6' };

const hexRgb = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16));

export class Workspace {
  /**
   * `host` gives: problem() the current problem; variables(); hidden() a Set of obstacle indexes;
   * tool(); snapStep() a Rat; closed(); zSlice(); and is told: movePoint(i, [Rat, Rat], phase),
   * addPoint(segmentIndex, [Rat, Rat]) -> point index, removePoint(i), select(i),
   * addObstacle(kind, shape), cursor(text), hint(text); and for obstacles on the canvas:
   * obstacleAt(x, y, pxPerUnit) -> index or -1 (floats), handles(i) -> [{id, at: [x, y]}],
   * dragObstacle(i, {handle, from, to}, phase) (from, to: snapped [Rat, Rat]; handle null moves
   * it), selectObstacle(i), velocities() -> per point a float vector or null (arrows).
   */
  constructor(canvas, host) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.host = host;
    this.view = makeView(600, 450, 2.5, 2.5, 80);
    this.selected = -1;
    this.selectedObstacle = -1;
    this.drag = null;
    this.draft = null; // shape being drawn
    this.poly = []; // polygon corners so far
    this.result = null; // {segments: trajectoryView segments, decisions: [], contact: [x, y] | null, marks: [[x, y]]}
    this.robot = null;
    this.regionCache = null;
    this.frame = 0;
    this.stats = { regionBuilds: 0, lastRegionMs: 0, draws: 0, drawMs: 0, resultMs: 0, results: 0 };
    this.sizeToBox();
    new ResizeObserver(() => { this.sizeToBox(); this.render(); }).observe(canvas);
    this.attach();
  }

  sizeToBox() {
    const r = this.canvas.getBoundingClientRect();
    const w = Math.max(50, Math.round(r.width)), h = Math.max(50, Math.round(r.height));
    const dpr = window.devicePixelRatio || 1;
    if (this.canvas.width !== Math.round(w * dpr) || this.canvas.height !== Math.round(h * dpr)) {
      this.canvas.width = Math.round(w * dpr);
      this.canvas.height = Math.round(h * dpr);
    }
    this.dpr = dpr;
    this.view = { ...this.view, width: w, height: h };
  }

  /** Positions of start, waypoints, goal as floats [x, y] (y = 0 in 1-D). */
  points() {
    const p = this.host.problem();
    const list = [p.start, ...(Array.isArray(p.waypoints) ? p.waypoints : []), p.goal];
    return list.map((s) => {
      const pos = Array.isArray(s?.position) ? s.position : [];
      return [approxNumber(pos[0]), pos.length > 1 ? approxNumber(pos[1]) : 0];
    });
  }

  fitScene() {
    const pts = this.points().filter(([x, y]) => Number.isFinite(x) && Number.isFinite(y));
    if (this.result) for (const s of this.result.segments) if (s) for (let k = 0; k <= 8; k++) { const q = this.sample(s, (s.T * k) / 8); pts.push(q); }
    if (pts.length === 0) return;
    let [x0, y0, x1, y1] = [Infinity, Infinity, -Infinity, -Infinity];
    for (const [x, y] of pts) { x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y); }
    const padX = Math.max(1, (x1 - x0) * 0.25), padY = Math.max(1, (y1 - y0) * 0.25);
    this.view = fit(this.view, [x0 - padX, y0 - padY, x1 + padX, y1 + padY], 10);
    this.render();
  }

  sample(s, t) {
    const x = evalPoly(s.pos[0], t);
    const y = s.pos.length > 1 ? evalPoly(s.pos[1], t) : 0;
    return [x, y];
  }

  invalidateRegions() { this.regionCache = null; this.render(); }
  setResult(result) { this.result = result; this.render(); }
  setRobot(state) { this.robot = state; this.render(); }
  /** A family member's path while pointing at the parameter region: {pos: float coefficients per axis, T, ok: shaded?} or null. */
  setPreview(preview) { this.preview = preview; this.render(); }

  render() {
    if (this.frame) return;
    this.frame = requestAnimationFrame(() => { this.frame = 0; this.draw(); });
  }

  // ----- drawing -----------------------------------------------------------------------------
  draw() {
    const t0 = performance.now();
    this.drawInner();
    this.stats.draws++;
    this.stats.drawMs += performance.now() - t0;
  }

  drawInner() {
    const { ctx, view: v, dpr } = this;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, v.width, v.height);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, v.width, v.height);
    this.drawRegions();
    this.drawGrid();
    this.drawPath();
    this.drawDraft();
    this.drawArrows();
    this.drawMarkers();
    this.drawHandles();
    this.drawRobot();
  }

  /** Each point's velocity as an arrow from it (one time unit long: the point it would reach at that speed). */
  drawArrows() {
    const { ctx, view: v } = this;
    const vel = this.host.velocities?.() ?? [];
    ctx.strokeStyle = '#0f766e'; ctx.fillStyle = '#0f766e'; ctx.lineWidth = 2;
    this.points().forEach(([x, y], i) => {
      const w = vel[i];
      if (!w || !Number.isFinite(x) || !Number.isFinite(y) || (w[0] === 0 && (w[1] ?? 0) === 0)) return;
      const [ax, ay] = toScreen(v, x, y), [bx, by] = toScreen(v, x + w[0], y + (w[1] ?? 0));
      const len = Math.hypot(bx - ax, by - ay) || 1, ux = (bx - ax) / len, uy = (by - ay) / len;
      ctx.beginPath(); ctx.moveTo(ax, ay); ctx.lineTo(bx, by); ctx.stroke();
      ctx.beginPath(); ctx.moveTo(bx, by); ctx.lineTo(bx - 9 * ux + 5 * uy, by - 9 * uy - 5 * ux); ctx.lineTo(bx - 9 * ux - 5 * uy, by - 9 * uy + 5 * ux); ctx.closePath(); ctx.fill();
    });
    this.stats.arrows = vel.filter((w) => w && (w[0] !== 0 || (w[1] ?? 0) !== 0)).length;
  }

  /** The selected obstacle's handles: squares to drag (centre, radius, corners, axes, line ends). */
  drawHandles() {
    if (this.selectedObstacle < 0) return;
    const { ctx, view: v } = this;
    ctx.lineWidth = 2;
    for (const h of this.host.handles(this.selectedObstacle)) {
      const [sx, sy] = toScreen(v, h.at[0], h.at[1]);
      ctx.fillStyle = '#fff'; ctx.strokeStyle = '#111827';
      ctx.beginPath(); ctx.rect(sx - 5, sy - 5, 10, 10); ctx.fill(); ctx.stroke();
    }
  }

  drawRobot() {
    const { ctx, view: v } = this;
    if (this.robot) {
      const [sx, sy] = toScreen(v, this.robot.pos[0], this.robot.pos.length > 1 ? this.robot.pos[1] : 0);
      ctx.fillStyle = '#111827';
      ctx.beginPath(); ctx.arc(sx, sy, 6, 0, 2 * Math.PI); ctx.fill();
      ctx.strokeStyle = '#fff'; ctx.lineWidth = 2; ctx.stroke();
    }
  }

  drawGrid() {
    const { ctx, view: v } = this;
    const step = gridStep(v.scale);
    const [x0, y0, x1, y1] = visibleBox(v);
    ctx.lineWidth = 1;
    ctx.font = '11px system-ui, sans-serif';
    ctx.fillStyle = '#6b7280';
    // Lines at k * step for integer k, so labels carry no accumulated rounding.
    const label = (k) => String(Number((k * step).toPrecision(12)));
    for (let k = Math.ceil(x0 / step); k * step <= x1; k++) {
      const [sx] = toScreen(v, k * step, 0);
      ctx.strokeStyle = k === 0 ? '#4b5563' : '#e5e7eb';
      ctx.beginPath(); ctx.moveTo(Math.round(sx) + 0.5, 0); ctx.lineTo(Math.round(sx) + 0.5, v.height); ctx.stroke();
      ctx.fillText(label(k), sx + 2, v.height - 4);
    }
    for (let k = Math.ceil(y0 / step); k * step <= y1; k++) {
      const [, sy] = toScreen(v, 0, k * step);
      ctx.strokeStyle = k === 0 ? '#4b5563' : '#e5e7eb';
      ctx.beginPath(); ctx.moveTo(0, Math.round(sy) + 0.5); ctx.lineTo(v.width, Math.round(sy) + 0.5); ctx.stroke();
      ctx.fillText(label(k), 3, sy - 3);
    }
  }

  /** What the regions depend on besides the view. */
  contentKey() {
    const p = this.host.problem();
    return JSON.stringify([p.workspace ?? null, (p.obstacles ?? []).map((o) => o?.region), [...this.host.hidden()], this.host.zSlice(), this.host.variables()]);
  }

  drawRegions() {
    const v = this.view;
    const content = this.contentKey();
    const viewKey = [v.cx, v.cy, v.scale, v.width, v.height].join();
    const c = this.regionCache;
    if (c && c.content === content && c.viewKey !== viewKey && c.view.width === v.width && c.view.height === v.height) {
      // Panning or zooming: move the last picture along now, rasterise again once the view rests
      // (a raster of ten obstacles takes a few hundred ms on a slow machine).
      clearTimeout(this.rebuildTimer);
      this.rebuildTimer = setTimeout(() => { this.regionCache = null; this.render(); }, 150);
      this.paintRegions(c, c.view);
      return;
    }
    if (!c || c.content !== content || c.viewKey !== viewKey) {
      const t0 = performance.now();
      this.regionCache = { ...this.buildRegions(), content, viewKey, view: { ...v } };
      this.stats.regionBuilds++;
      this.stats.lastRegionMs = performance.now() - t0;
    }
    this.paintRegions(this.regionCache, v);
  }

  /** Paints a region raster made for view `from` into the current view. */
  paintRegions({ image, cols, rows, outlines }, from) {
    const { ctx, view: v, dpr } = this;
    // The raster's pixel (0, 0) is the world point toWorld(from, 0, 0); it lands at toScreen(v, ...).
    const f = v.scale / from.scale;
    const [wx, wy] = toWorld(from, 0, 0);
    const [ox, oy] = toScreen(v, wx, wy);
    ctx.setTransform(dpr * f, 0, 0, dpr * f, dpr * ox, dpr * oy);
    if (image) {
      ctx.imageSmoothingEnabled = true;
      ctx.drawImage(image, 0, 0, cols * CELL, rows * CELL);
    }
    ctx.lineWidth = 2 / f;
    for (const o of outlines) {
      ctx.strokeStyle = o.color;
      ctx.beginPath();
      for (const [a, b, c2, d, parity] of o.segs) {
        if (o.closedness === 'open' && (parity >> 1) % 2 === 1) continue; // dashed: every other pair of cells
        ctx.moveTo((a + 0.5) * CELL, (b + 0.5) * CELL); ctx.lineTo((c2 + 0.5) * CELL, (d + 0.5) * CELL);
      }
      ctx.stroke();
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }

  buildRegions() {
    const p = this.host.problem();
    const vars = this.host.variables();
    const hidden = this.host.hidden();
    const v = this.view;
    const cols = Math.ceil(v.width / CELL), rows = Math.ceil(v.height / CELL);
    const toW = (i, j) => toWorld(v, i * CELL, j * CELL);
    const extra = vars.length > 2 ? { [vars[2]]: this.host.zSlice() } : {};
    // Regions use the problem's own variable names; the raster samples as (x, y).
    const layers = [];
    // Layers are kept per formula and view: dragging one obstacle re-rasterises that one only.
    const viewKey = [v.cx, v.cy, v.scale, v.width, v.height, JSON.stringify(extra), vars.join()].join('|');
    const old = this.layerCache?.viewKey === viewKey ? this.layerCache.map : new Map();
    const fresh = new Map();
    const layer = (text, make) => {
      const hit = old.get(text) ?? fresh.get(text);
      const L = hit ?? make();
      if (L) fresh.set(text, L);
      return L;
    };
    const compile = (text) => compileRegion(text, vars);
    const wrap = (test) => {
      if (vars[0] === 'x' && (vars.length < 2 || vars[1] === 'y')) return test;
      const e = { ...extra };
      return (pt) => { e[vars[0]] = pt.x; if (vars.length > 1) e[vars[1]] = pt.y; return test(e); };
    };
    const raster = (text) => layer(text, () => {
      const c = compile(text);
      if (c.error) return null;
      const test = wrap(c.test);
      const grid = rasterize(test, cols, rows, toW, extra);
      return { grid, closedness: c.closedness, segs: boundarySegments(grid, cols, rows, crossingOf(test, toW, extra)) };
    });
    if (typeof p.workspace === 'string' && p.workspace.trim()) {
      const L = raster(p.workspace);
      if (L) layers.push({ ...L, color: '#9ca3af', alpha: 0.35, invert: true });
    }
    (p.obstacles ?? []).forEach((o, i) => {
      if (hidden.has(i) || typeof o?.region !== 'string') return;
      const L = raster(o.region);
      if (L) layers.push({ ...L, color: PALETTE[i % PALETTE.length], alpha: 0.3 });
    });
    this.layerCache = { viewKey, map: fresh };
    if (layers.length === 0) return { image: null, cols, rows, outlines: [] };
    const image = new OffscreenCanvas(cols, rows);
    const g = image.getContext('2d');
    const data = g.createImageData(cols, rows);
    const px = data.data;
    for (let k = 0; k < cols * rows; k++) {
      let r = 255, gg = 255, b = 255, hit = false;
      for (const L of layers) {
        const inside = L.invert ? !L.grid[k] : L.grid[k];
        if (!inside) continue;
        const [cr, cg, cb] = L.rgb ?? (L.rgb = hexRgb(L.color));
        r = r * (1 - L.alpha) + cr * L.alpha; gg = gg * (1 - L.alpha) + cg * L.alpha; b = b * (1 - L.alpha) + cb * L.alpha;
        hit = true;
      }
      px[4 * k] = r; px[4 * k + 1] = gg; px[4 * k + 2] = b; px[4 * k + 3] = hit ? 255 : 0;
    }
    g.putImageData(data, 0, 0);
    const outlines = layers.map((L) => ({ color: L.color, closedness: L.closedness, segs: L.segs }));
    return { image, cols, rows, outlines };
  }

  drawPath() {
    const { ctx, view: v } = this;
    const pts = this.points();
    const res = this.result;
    ctx.lineWidth = 2.5;
    ctx.lineJoin = 'round';
    if (!res || res.segments.every((s) => !s)) {
      ctx.setLineDash([5, 5]);
      ctx.strokeStyle = '#94a3b8';
      ctx.beginPath();
      pts.forEach(([x, y], i) => { const [sx, sy] = toScreen(v, x, y); if (i) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy); });
      ctx.stroke();
      ctx.setLineDash([]);
    } else {
      res.segments.forEach((s, i) => {
        const decision = res.decisions[i] ?? 'none';
        ctx.strokeStyle = SEG_COLORS[decision] ?? SEG_COLORS.none;
        if (!s) {
          const a = pts[i], b = pts[i + 1];
          if (!a || !b) return;
          ctx.setLineDash([4, 4]);
          ctx.beginPath(); ctx.moveTo(...toScreen(v, ...a)); ctx.lineTo(...toScreen(v, ...b)); ctx.stroke();
          ctx.setLineDash([]);
          return;
        }
        ctx.beginPath();
        for (let k = 0; k <= 80; k++) {
          const [x, y] = this.sample(s, (s.T * k) / 80);
          const [sx, sy] = toScreen(v, x, y);
          if (k) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy);
        }
        ctx.stroke();
      });
    }
    // The parameter region's member under the pointer (floats, drawing only: the solver decides on a click).
    const pre = this.preview;
    if (pre) {
      ctx.save();
      ctx.setLineDash([6, 4]);
      ctx.lineWidth = 2;
      ctx.strokeStyle = pre.ok === false ? '#a3291f' : '#2457a6';
      ctx.beginPath();
      for (let k = 0; k <= 100; k++) {
        const [x, y] = this.sample(pre, (pre.T * k) / 100);
        const [sx, sy] = toScreen(v, x, y);
        if (k) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy);
      }
      ctx.stroke();
      ctx.restore();
    }
    for (const m of res?.marks ?? []) this.cross(m, '#a3291f', 6);
    if (res?.contact) {
      const [sx, sy] = toScreen(v, ...res.contact);
      ctx.strokeStyle = '#a3291f'; ctx.lineWidth = 2.5;
      ctx.beginPath(); ctx.arc(sx, sy, 9, 0, 2 * Math.PI); ctx.stroke();
      this.cross(res.contact, '#a3291f', 6);
      ctx.fillStyle = '#a3291f'; ctx.font = 'bold 12px system-ui, sans-serif';
      ctx.fillText('first contact', sx + 12, sy - 10);
    }
  }

  cross([x, y], color, r) {
    const { ctx, view: v } = this;
    const [sx, sy] = toScreen(v, x, y);
    ctx.strokeStyle = color; ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.moveTo(sx - r, sy - r); ctx.lineTo(sx + r, sy + r); ctx.moveTo(sx + r, sy - r); ctx.lineTo(sx - r, sy + r); ctx.stroke();
  }

  drawMarkers() {
    const { ctx, view: v } = this;
    const pts = this.points();
    ctx.font = 'bold 11px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    pts.forEach(([x, y], i) => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      const [sx, sy] = toScreen(v, x, y);
      const last = i === pts.length - 1;
      const fill = i === 0 ? '#1f7a3a' : last ? '#a3291f' : '#2457a6';
      ctx.fillStyle = fill;
      ctx.beginPath();
      if (last) ctx.rect(sx - 8, sy - 8, 16, 16); else ctx.arc(sx, sy, 8, 0, 2 * Math.PI);
      ctx.fill();
      if (i === this.selected) { ctx.strokeStyle = '#c2410c'; ctx.lineWidth = 3; ctx.stroke(); }
      ctx.fillStyle = '#fff';
      ctx.fillText(i === 0 ? 'S' : last ? 'G' : String(i), sx, sy + 0.5);
    });
    ctx.textAlign = 'start';
    ctx.textBaseline = 'alphabetic';
  }

  drawDraft() {
    const { ctx, view: v } = this;
    ctx.strokeStyle = '#111827'; ctx.lineWidth = 1.5; ctx.setLineDash([4, 3]);
    const d = this.draft;
    if (d) {
      const [ax, ay] = toScreen(v, toNumber(d.a[0]), toNumber(d.a[1]));
      const [bx, by] = toScreen(v, toNumber(d.b[0]), toNumber(d.b[1]));
      ctx.beginPath();
      if (d.kind === 'disk') ctx.arc(ax, ay, Math.hypot(bx - ax, by - ay), 0, 2 * Math.PI);
      else if (d.kind === 'box') ctx.rect(Math.min(ax, bx), Math.min(ay, by), Math.abs(bx - ax), Math.abs(by - ay));
      else if (d.kind === 'ellipse') ctx.ellipse(ax, ay, Math.abs(bx - ax) || 0.1, Math.abs(by - ay) || 0.1, 0, 0, 2 * Math.PI);
      else if (d.kind === 'halfplane') {
        ctx.moveTo(ax, ay); ctx.lineTo(bx, by);
        // An arrow to the obstacle's side (the left of a -> b).
        const nx = -(by - ay), ny = bx - ax, len = Math.hypot(nx, ny) || 1;
        const mx = (ax + bx) / 2, my = (ay + by) / 2;
        ctx.moveTo(mx, my); ctx.lineTo(mx - (nx / len) * 25, my - (ny / len) * 25);
      }
      ctx.stroke();
    }
    if (this.poly.length) {
      ctx.beginPath();
      this.poly.forEach((q, i) => { const [sx, sy] = toScreen(v, toNumber(q[0]), toNumber(q[1])); if (i) ctx.lineTo(sx, sy); else ctx.moveTo(sx, sy); });
      if (this.hover) ctx.lineTo(...toScreen(v, toNumber(this.hover[0]), toNumber(this.hover[1])));
      ctx.stroke();
      for (const q of this.poly) { const [sx, sy] = toScreen(v, toNumber(q[0]), toNumber(q[1])); ctx.fillStyle = '#111827'; ctx.fillRect(sx - 3, sy - 3, 6, 6); }
    }
    ctx.setLineDash([]);
  }

  // ----- interaction -------------------------------------------------------------------------
  snapped(sx, sy) {
    const [x, y] = toWorld(this.view, sx, sy);
    const step = this.host.snapStep();
    return [snap(x, step), snap(y, step)];
  }

  hit(sx, sy) {
    const pts = this.points();
    let best = -1, bestD = HIT;
    pts.forEach(([x, y], i) => {
      const [px, py] = toScreen(this.view, x, y);
      const d = Math.hypot(px - sx, py - sy);
      if (d <= bestD) { best = i; bestD = d; }
    });
    return best;
  }

  /** The segment nearest to a screen point (where a new waypoint goes). */
  nearestSegment(sx, sy) {
    const pts = this.points().map(([x, y]) => toScreen(this.view, x, y));
    let best = pts.length - 2, bestD = Infinity;
    for (let i = 0; i + 1 < pts.length; i++) {
      const [ax, ay] = pts[i], [bx, by] = pts[i + 1];
      const dx = bx - ax, dy = by - ay, L = dx * dx + dy * dy || 1;
      const t = Math.max(0, Math.min(1, ((sx - ax) * dx + (sy - ay) * dy) / L));
      const d = Math.hypot(sx - ax - t * dx, sy - ay - t * dy);
      if (d < bestD) { bestD = d; best = i; }
    }
    return Math.max(0, best);
  }

  select(i) {
    this.selected = i;
    if (i >= 0) this.selectObstacle(-1);
    this.host.select(i);
    this.render();
  }

  /** Selects obstacle `i` (-1: none); a selected obstacle shows its handles. */
  selectObstacle(i) {
    if (i === this.selectedObstacle) return;
    this.selectedObstacle = i;
    if (i >= 0 && this.selected >= 0) { this.selected = -1; this.host.select(-1); }
    this.host.selectObstacle(i);
    this.render();
  }

  /** The handle of the selected obstacle under a screen point, or null. */
  hitHandle(sx, sy) {
    if (this.selectedObstacle < 0) return null;
    let best = null, bestD = HIT;
    for (const h of this.host.handles(this.selectedObstacle)) {
      const [px, py] = toScreen(this.view, h.at[0], h.at[1]);
      const d = Math.hypot(px - sx, py - sy);
      if (d <= bestD) { best = h.id; bestD = d; }
    }
    return best;
  }

  cursorText(q) {
    const names = this.host.variables();
    this.host.cursor(`${names[0]} = ${toText(q[0])}, ${names[1] ?? 'y'} = ${toText(q[1])}  (snapped to ${toText(this.host.snapStep())})`);
  }

  attach() {
    const c = this.canvas;
    const local = (e) => { const r = c.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; };
    c.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      c.focus({ focusVisible: false }); // a pointer press: no keyboard focus ring (the option is ignored where unknown)
      const [sx, sy] = local(e);
      const tool = this.host.tool();
      const q = this.snapped(sx, sy);
      const hit = this.hit(sx, sy);
      try { c.setPointerCapture(e.pointerId); } catch { /* a synthetic pointer has nothing to capture */ }
      const handle = tool === 'select' ? this.hitHandle(sx, sy) : null;
      const obstacle = tool === 'select' && handle === null && hit < 0 ? this.host.obstacleAt(...toWorld(this.view, sx, sy), this.view.scale) : -1;
      if (handle !== null) {
        this.drag = { kind: 'obstacle', index: this.selectedObstacle, handle, from: q, moved: false };
      } else if (obstacle >= 0) {
        this.selectObstacle(obstacle);
        this.drag = { kind: 'obstacle', index: obstacle, handle: null, from: q, moved: false };
      } else if ((tool === 'select' || tool === 'waypoint') && hit >= 0) {
        this.select(hit);
        this.drag = { kind: 'point', index: hit, moved: false };
      } else if (tool === 'waypoint') {
        const i = this.host.addPoint(this.nearestSegment(sx, sy), q);
        this.select(i);
        this.drag = { kind: 'point', index: i, moved: true };
      } else if (tool === 'select') {
        this.selectObstacle(-1);
        this.drag = { kind: 'pan', x: sx, y: sy };
      } else if (tool === 'polygon') {
        if (this.poly.length >= 3) {
          const [fx, fy] = toScreen(this.view, toNumber(this.poly[0][0]), toNumber(this.poly[0][1]));
          if (Math.hypot(fx - sx, fy - sy) <= HIT) { this.closePolygon(); return; }
        }
        this.poly.push(q);
        this.host.hint(`${this.poly.length} corner(s): click the first corner, double-click or press Enter to close; Escape cancels`);
        this.render();
      } else {
        this.draft = { kind: tool, a: q, b: q };
      }
    });
    c.addEventListener('pointermove', (e) => {
      const [sx, sy] = local(e);
      const q = this.snapped(sx, sy);
      this.cursorText(q);
      const d = this.drag;
      if (d?.kind === 'point') {
        d.moved = true;
        this.host.movePoint(d.index, q, 'drag');
        this.render();
      } else if (d?.kind === 'obstacle') {
        if (toText(q[0]) === toText(d.to?.[0] ?? d.from[0]) && toText(q[1]) === toText(d.to?.[1] ?? d.from[1])) return;
        d.moved = true;
        d.to = q;
        this.host.dragObstacle(d.index, d, 'drag');
      } else if (d?.kind === 'pan') {
        this.view = pan(this.view, sx - d.x, sy - d.y);
        d.x = sx; d.y = sy;
        this.render();
      } else if (this.draft) {
        this.draft.b = q;
        this.render();
      } else if (this.poly.length) {
        this.hover = q;
        this.render();
      } else if (this.host.tool() === 'select') {
        // What a press here would take: a handle, a point, an obstacle, or the view.
        const what = this.hitHandle(sx, sy) !== null ? 'nwse-resize' : this.hit(sx, sy) >= 0 ? 'grab'
          : this.host.obstacleAt(...toWorld(this.view, sx, sy), this.view.scale) >= 0 ? 'move' : 'default';
        if (c.style.cursor !== what) c.style.cursor = what;
      }
    });
    const end = (e) => {
      const d = this.drag;
      this.drag = null;
      if (d?.kind === 'point' && d.moved) this.host.movePoint(d.index, null, 'end');
      if (d?.kind === 'obstacle' && d.moved) this.host.dragObstacle(d.index, d, 'end');
      if (this.draft) {
        const dr = this.draft;
        this.draft = null;
        if (e.type === 'pointerup' && (toNumber(dr.a[0]) !== toNumber(dr.b[0]) || toNumber(dr.a[1]) !== toNumber(dr.b[1]))) this.host.addObstacle(dr.kind, dr);
        this.render();
      }
    };
    c.addEventListener('pointerup', end);
    c.addEventListener('pointercancel', end);
    c.addEventListener('dblclick', () => { if (this.poly.length >= 3) this.closePolygon(); });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const [sx, sy] = local(e);
      this.view = zoomAt(this.view, sx, sy, Math.exp(-e.deltaY * 0.0015));
      this.render();
    }, { passive: false });
    c.addEventListener('keydown', (e) => this.key(e));
  }

  closePolygon() {
    // A double-click also registered its two clicks as corners: drop trailing repeats.
    const pts = [];
    for (const q of this.poly) {
      const last = pts[pts.length - 1];
      if (!last || toText(last[0]) !== toText(q[0]) || toText(last[1]) !== toText(q[1])) pts.push(q);
    }
    this.poly = [];
    this.hover = null;
    this.host.addObstacle('polygon', { points: pts });
    this.render();
  }

  zoom(factor) {
    this.view = zoomAt(this.view, this.view.width / 2, this.view.height / 2, factor);
    this.render();
  }

  key(e) {
    const n = this.points().length;
    const stepPx = 40;
    const step = this.host.snapStep();
    const k = e.key;
    if (k === 'Escape' && this.selectedObstacle >= 0 && !this.poly.length) { this.selectObstacle(-1); e.preventDefault(); return; }
    if ((k === 'o' || k === 'O') && (this.host.problem().obstacles ?? []).length) {
      const m = this.host.problem().obstacles.length, dir = e.shiftKey ? -1 : 1;
      this.selectObstacle(((this.selectedObstacle < 0 ? (dir > 0 ? -1 : 0) : this.selectedObstacle) + dir + m) % m);
      e.preventDefault();
      return;
    }
    if (k === 'Escape' && this.poly.length) { this.poly = []; this.host.hint('polygon cancelled'); this.render(); e.preventDefault(); return; }
    if (k === 'Enter' && this.poly.length >= 3) { this.closePolygon(); e.preventDefault(); return; }
    if (k.startsWith('Arrow')) {
      const dx = k === 'ArrowLeft' ? -1 : k === 'ArrowRight' ? 1 : 0;
      const dy = k === 'ArrowUp' ? 1 : k === 'ArrowDown' ? -1 : 0;
      if (e.shiftKey && this.selectedObstacle >= 0) {
        const mv = (s) => (s === 0 ? rat(0) : s > 0 ? step : neg(step));
        this.host.dragObstacle(this.selectedObstacle, { handle: null, from: [rat(0), rat(0)], to: [mv(dx), mv(dy)] }, 'key');
      } else if (e.shiftKey && this.selected >= 0) {
        const p = this.host.problem();
        const list = [p.start, ...(p.waypoints ?? []), p.goal];
        const pos = list[this.selected]?.position ?? [];
        const x = parseRat(String(pos[0] ?? '0')) ?? parseRat('0');
        const y = parseRat(String(pos[1] ?? '0')) ?? parseRat('0');
        const mv = (a, s) => (s === 0 ? a : add(a, s > 0 ? step : neg(step)));
        this.host.movePoint(this.selected, [mv(x, dx), mv(y, dy)], 'key');
      } else {
        this.view = pan(this.view, -dx * stepPx, dy * stepPx);
      }
      this.render();
      e.preventDefault();
      return;
    }
    if (k === '+' || k === '=') { this.zoom(1.25); e.preventDefault(); return; }
    if (k === '-' || k === '_') { this.zoom(0.8); e.preventDefault(); return; }
    if (k === 'f' || k === 'F') { this.fitScene(); e.preventDefault(); return; }
    if (k === 'n' || k === 'N' || k === 'p' || k === 'P') {
      const dir = k.toLowerCase() === 'n' ? 1 : -1;
      this.select(((this.selected < 0 ? (dir > 0 ? -1 : 0) : this.selected) + dir + n) % n);
      e.preventDefault();
      return;
    }
    if ((k === 'Delete' || k === 'Backspace') && this.selected > 0 && this.selected < n - 1) {
      this.host.removePoint(this.selected);
      this.select(Math.min(this.selected, n - 2));
      e.preventDefault();
      return;
    }
    if ((k === 'a' || k === 'A') && n >= 2) {
      const seg = Math.min(Math.max(this.selected, 0), n - 2);
      const pts = this.points();
      const mid = [(pts[seg][0] + pts[seg + 1][0]) / 2, (pts[seg][1] + pts[seg + 1][1]) / 2];
      const q = [snap(mid[0], step), snap(mid[1], step)];
      this.select(this.host.addPoint(seg, q));
      e.preventDefault();
    }
  }
}

