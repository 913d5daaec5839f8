// Plots of position, velocity and acceleration against time (one panel each, one colour per
// axis), with the bounds drawn dashed, segment boundaries and the animation's current time.
// Float drawing of the exact coefficients; nothing here decides.
import { evalPoly } from '../format.js';
import { gridStep } from '../view.js';

const AXIS_COLORS = ['#2457a6', '#c2410c', '#047857'];
const LEFT = 46, RIGHT = 10; // the panels' margins (labels on the left)

/** The time under the horizontal CSS pixel `x` of a plot `widthPx` wide showing [0, total] (clamped). */
export function timeAtPixel(x, widthPx, total) {
  const f = (x - LEFT) / Math.max(1, widthPx - LEFT - RIGHT);
  return Math.min(Math.max(f, 0), 1) * total;
}

/**
 * The time axis' labelled ticks for a plot `widthPx` wide showing [0, total]: multiples of a
 * 1-2-5 step at least `minPx` apart, those that would crowd the end label (`t = total`) left out.
 */
export function timeTicks(total, widthPx, minPx = 50) {
  if (!(total > 0) || !(widthPx > 0)) return [];
  const step = gridStep(widthPx / total, minPx);
  const out = [];
  for (let k = 0; k * step <= total + 1e-9 * total; k++) {
    const t = Number((k * step).toPrecision(12));
    if ((total - t) * (widthPx / total) < 70 && t !== 0) continue; // the end label ("t = 4.9") starts 60 px before the end; a tick label 6 px either side of its tick
    out.push(t);
  }
  return out;
}

/**
 * The labels of the bound lines of one plot: per axis with a bound, its two values as the
 * problem wrote them (`texts`, exact: "-1/2"), else as floats: [{axis, value, text}].
 */
export function boundLabels(bounds, texts, names) {
  const out = [];
  (bounds ?? []).forEach((b, a) => {
    if (!b) return;
    b.forEach((v, k) => { if (Number.isFinite(v)) out.push({ axis: a, value: v, upper: k === 1, text: `${names[a] ?? `q${a}`} ${k === 0 ? '≥' : '≤'} ${texts?.[a]?.[k] ?? fmt(v)}` }); });
  });
  return out;
}

/**
 * Draws `view` (format.trajectoryView) on `canvas`; `bounds` = {vel: [[lo, hi] | null], acc:
 * [...]} as floats, `boundTexts` the same as the problem's exact text (for the labels); `time`
 * the animation's time (a line and a dot on every curve), `hover` the hovered time (dotted).
 */
export function drawPlots(canvas, view, { bounds = {}, boundTexts = {}, names = ['x', 'y', 'z'], time = null, hover = null, marks = [] } = {}) {
  const dpr = window.devicePixelRatio || 1;
  const r = canvas.getBoundingClientRect();
  const W = Math.max(100, Math.round(r.width)), H = Math.max(100, Math.round(r.height));
  if (canvas.width !== Math.round(W * dpr) || canvas.height !== Math.round(H * dpr)) {
    canvas.width = Math.round(W * dpr);
    canvas.height = Math.round(H * dpr);
  }
  const ctx = canvas.getContext('2d');
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, W, H);
  ctx.font = '11px system-ui, sans-serif';
  const live = (view?.segments ?? []).filter(Boolean);
  const loose = (marks ?? []).filter((m) => m.t === null && m.fraction !== null);
  canvas.dataset.marks = '0';
  if (live.length === 0) {
    if (loose.length) { canvas.dataset.marks = String(loose.length); drawTimeSet(ctx, W, H, loose, 0); return; }
    ctx.fillStyle = '#6b7280';
    ctx.fillText('solve a scene to plot its trajectory', 12, 20);
    return;
  }
  const placed = (marks ?? []).filter((m) => m.t !== null);
  canvas.dataset.marks = String(placed.length + loose.length); // the certificate's times drawn (the tests read it)
  const total = view.total;
  const panels = [['position', 'pos', null, null], ['velocity', 'vel', bounds.vel, boundTexts.vel], ['acceleration', 'acc', bounds.acc, boundTexts.acc]];
  const left = LEFT, right = RIGHT, gap = 18, top = 6;
  // A family ruled out beside planned segments: its time set on a line under the plots.
  const stripH = loose.length ? 34 + 44 * new Set(loose.map((m) => m.segment)).size : 0;
  const ph = (H - stripH - top - gap * panels.length) / panels.length;
  if (stripH) drawTimeSet(ctx, W, H, loose, H - stripH);
  const dim = live[0].pos.length;
  panels.forEach(([title, key, bnd, bndTexts], p) => {
    const y0 = top + p * (ph + gap);
    // Sample every axis on every segment.
    const series = [];
    let lo = Infinity, hi = -Infinity;
    for (let a = 0; a < dim; a++) {
      const pts = [];
      for (const s of live) {
        const n = 60;
        for (let k = 0; k <= n; k++) {
          const t = (s.T * k) / n;
          const v = evalPoly(s[key][a] ?? [], t);
          pts.push([s.t0 + t, v]);
          lo = Math.min(lo, v); hi = Math.max(hi, v);
        }
      }
      series.push(pts);
    }
    const bvals = [];
    (bnd ?? []).forEach((b) => { if (b) for (const v of b) if (Number.isFinite(v)) bvals.push(v); });
    for (const v of bvals) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
    if (!(hi > lo)) { hi = lo + 1; lo -= 1; }
    const pad = (hi - lo) * 0.08;
    lo -= pad; hi += pad;
    const X = (t) => left + ((W - left - right) * t) / total;
    const Y = (v) => y0 + ph - ((v - lo) / (hi - lo)) * ph;
    ctx.strokeStyle = '#d4d8dc'; ctx.lineWidth = 1;
    ctx.strokeRect(left + 0.5, y0 + 0.5, W - left - right, ph);
    ctx.fillStyle = '#374151';
    ctx.fillText(title, left + 4, y0 + 12);
    ctx.fillStyle = '#6b7280';
    ctx.fillText(fmt(hi), 2, y0 + 10);
    ctx.fillText(fmt(lo), 2, y0 + ph);
    if (lo < 0 && hi > 0) { ctx.strokeStyle = '#9ca3af'; ctx.beginPath(); ctx.moveTo(left, Y(0)); ctx.lineTo(W - right, Y(0)); ctx.stroke(); }
    // Segment boundaries.
    ctx.strokeStyle = '#e5e7eb';
    for (const s of live) { ctx.beginPath(); ctx.moveTo(X(s.t0), y0); ctx.lineTo(X(s.t0), y0 + ph); ctx.stroke(); }
    // Bounds, each labelled with its value.
    ctx.setLineDash([5, 4]);
    for (const { axis, value, upper, text } of boundLabels(bnd, bndTexts, names)) {
      ctx.strokeStyle = AXIS_COLORS[axis % 3];
      ctx.beginPath(); ctx.moveTo(left, Y(value)); ctx.lineTo(W - right, Y(value)); ctx.stroke();
      // Inside the band between the bounds, clear of the panel's title and of its neighbours.
      ctx.fillStyle = AXIS_COLORS[axis % 3];
      ctx.fillText(text, left + 90 + 80 * axis, Y(value) + (upper ? 11 : -3));
    }
    ctx.setLineDash([]);
    // Time ticks on every panel, labelled under the last.
    const ticks = timeTicks(total, W - left - right);
    ctx.strokeStyle = '#9ca3af';
    for (const t of ticks) { ctx.beginPath(); ctx.moveTo(X(t), y0 + ph); ctx.lineTo(X(t), y0 + ph - 4); ctx.stroke(); }
    series.forEach((pts, a) => {
      ctx.strokeStyle = AXIS_COLORS[a % 3]; ctx.lineWidth = 1.8;
      ctx.beginPath();
      pts.forEach(([t, v], k) => (k ? ctx.lineTo(X(t), Y(v)) : ctx.moveTo(X(t), Y(v))));
      ctx.stroke();
      ctx.lineWidth = 1;
      ctx.fillStyle = AXIS_COLORS[a % 3];
      ctx.fillText(names[a] ?? `q${a}`, W - right - 12 * (dim - a), y0 + 12);
    });
    // The certificate's times (a curved family ruled out at them), on every panel, labelled on the first.
    ctx.strokeStyle = MARK_COLOR; ctx.setLineDash([3, 3]);
    for (const m of placed) { ctx.beginPath(); ctx.moveTo(X(m.t), y0); ctx.lineTo(X(m.t), y0 + ph); ctx.stroke(); }
    ctx.setLineDash([]);
    if (p === 0) { ctx.fillStyle = MARK_COLOR; placed.forEach((m, k) => ctx.fillText(m.text, X(m.t) + 3, y0 + 24 + 11 * (k % 3))); }
    if (time !== null) {
      ctx.strokeStyle = '#111827';
      ctx.beginPath(); ctx.moveTo(X(time), y0); ctx.lineTo(X(time), y0 + ph); ctx.stroke();
      // Where each curve is at that time: the robot on the canvas is at these values.
      const s = live.find((g) => time <= g.t0 + g.T) ?? live[live.length - 1];
      const local = Math.min(Math.max(time - s.t0, 0), s.T);
      for (let a = 0; a < dim; a++) {
        ctx.fillStyle = AXIS_COLORS[a % 3];
        ctx.beginPath(); ctx.arc(X(time), Y(evalPoly(s[key][a] ?? [], local)), 3.5, 0, 2 * Math.PI); ctx.fill();
      }
    }
    if (hover !== null) {
      ctx.strokeStyle = '#6b7280'; ctx.setLineDash([2, 3]);
      ctx.beginPath(); ctx.moveTo(X(hover), y0); ctx.lineTo(X(hover), y0 + ph); ctx.stroke();
      ctx.setLineDash([]);
    }
    if (p === panels.length - 1) {
      ctx.fillStyle = '#6b7280';
      for (const t of ticks) ctx.fillText(fmt(t), X(t) - (t === 0 ? 0 : 6), y0 + ph + 12);
      ctx.fillText(`t = ${fmt(total)}`, W - right - 60, y0 + ph + 12);
    }
  });
}

const MARK_COLOR = '#a3291f';

/**
 * The time set of an infeasible curved family when no trajectory exists to plot: one time line
 * per segment (fractions of it, 0 to 1) with the certificate's times marked and labelled exactly.
 */
function drawTimeSet(ctx, W, H, marks, top) {
  const segs = [...new Set(marks.map((m) => m.segment))];
  const left = 24, right = 24;
  ctx.fillStyle = '#374151';
  ctx.fillStyle = '#374151';
  if (top === 0) ctx.fillText('No path of this family exists: no trajectory to plot.', 12, 18);
  ctx.fillText('Certificate: every path of the family fails at one of the marked times.', 12, top + (top === 0 ? 32 : 14));
  segs.forEach((seg, k) => {
    const y = top + (top === 0 ? 70 : 44) + k * (top === 0 ? 60 : 44);
    if (y > H - 20) return;
    const X = (u) => left + (W - left - right) * u;
    ctx.strokeStyle = '#6b7280'; ctx.lineWidth = 1.5;
    ctx.beginPath(); ctx.moveTo(X(0), y); ctx.lineTo(X(1), y); ctx.stroke();
    ctx.fillStyle = '#6b7280';
    const own = marks.filter((m) => m.segment === seg);
    const local = own[0].text.startsWith('t');
    ctx.fillText(`segment ${seg + 1}: ${local ? 'local time t, 0 to T' : 's = t/T, 0 to 1'}`, X(0), y - 10);
    ctx.fillText(local ? 't = 0' : '0', X(0) - 4, y + 16);
    ctx.fillText(local ? 'T' : '1', X(1) - 4, y + 16);
    ctx.strokeStyle = MARK_COLOR; ctx.fillStyle = MARK_COLOR; ctx.lineWidth = 2;
    own.forEach((m, i) => {
      ctx.beginPath(); ctx.moveTo(X(m.fraction), y - 7); ctx.lineTo(X(m.fraction), y + 7); ctx.stroke();
      ctx.fillText(m.text, X(m.fraction) - 12, y + 18 + 11 * (i % 2));
    });
    ctx.lineWidth = 1;
  });
}

export function fmt(v) {
  if (!Number.isFinite(v)) return '';
  const a = Math.abs(v);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(2) : String(Number(v.toPrecision(3)));
}
