// The workspace's coordinate transforms: world units (y up) to CSS pixels (y down) and back,
// zoom about a point, pan, fit a box, and the grid step for the current zoom. Pure; the canvas
// multiplies by devicePixelRatio itself (HiDPI).

/** A view: world point (cx, cy) at the centre of a width x height CSS-pixel canvas, `scale` px per unit. */
export function makeView(width, height, cx = 0, cy = 0, scale = 50) {
  return { width, height, cx, cy, scale };
}

export const toScreen = (v, x, y) => [v.width / 2 + (x - v.cx) * v.scale, v.height / 2 - (y - v.cy) * v.scale];
export const toWorld = (v, sx, sy) => [v.cx + (sx - v.width / 2) / v.scale, v.cy - (sy - v.height / 2) / v.scale];

export const MIN_SCALE = 2;
export const MAX_SCALE = 20000;

/** Zooms by `factor` keeping the world point under (sx, sy) fixed. */
export function zoomAt(v, sx, sy, factor) {
  const [wx, wy] = toWorld(v, sx, sy);
  const scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, v.scale * factor));
  // Solve toScreen(v', wx, wy) = (sx, sy) for the new centre.
  const cx = wx - (sx - v.width / 2) / scale;
  const cy = wy + (sy - v.height / 2) / scale;
  return { ...v, scale, cx, cy };
}

/** Moves the view by (dx, dy) CSS pixels (content follows the pointer). */
export const pan = (v, dx, dy) => ({ ...v, cx: v.cx - dx / v.scale, cy: v.cy + dy / v.scale });

/** The view showing the box [x0, x1] x [y0, y1] with `margin` px around it. */
export function fit(v, [x0, y0, x1, y1], margin = 30) {
  const w = Math.max(x1 - x0, 1e-9), h = Math.max(y1 - y0, 1e-9);
  const scale = Math.min(MAX_SCALE, Math.max(MIN_SCALE, Math.min((v.width - 2 * margin) / w, (v.height - 2 * margin) / h)));
  return { ...v, scale, cx: (x0 + x1) / 2, cy: (y0 + y1) / 2 };
}

/** A grid step of the form {1, 2, 5} x 10^k whose lines are at least `minPx` apart. */
export function gridStep(scale, minPx = 40) {
  const raw = minPx / scale;
  const p = 10 ** Math.floor(Math.log10(raw));
  for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
  return 10 * p;
}

/** The visible world box [x0, y0, x1, y1]. */
export function visibleBox(v) {
  const [x0, y1] = toWorld(v, 0, 0);
  const [x1, y0] = toWorld(v, v.width, v.height);
  return [x0, y0, x1, y1];
}
