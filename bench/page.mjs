// The page's speed in headless Chromium (Debian's chromium from PATH, playwright-core):
//   node bench/page.mjs [--runs N]        (after scripts/build-wasm.sh)
// Serves the repository root from a local static server (the page at the sub-path /www/) and
// prints, with the targets of issue 4:
//   load      navigation start -> solver ready (Solve enabled), fresh browser context each run   (< 1 s)
//   startup   inside the worker: fetch, compile and instantiate the wasm module (init()), same runs
//   first     navigation start -> first verdict and plot of the worked example
//   solve     Solve pressed -> verdict, path and plots drawn, 3-segment worked example           (< 100 ms)
//   live      verdict updates per second while a waypoint is dragged, 10 waypoints, 10 obstacles (>= 30 /s);
//             pointer events are dispatched in the page every 8 ms, and every one moves the waypoint
//   full      Solve pressed -> drawn for that 10 x 10 scene (the whole-problem plan, for comparison)
//   obstacle  dragging an obstacle of that scene: verdict updates per second, frame times (median, p95)
//   wasm      www/pkg/qeplan_bg.wasm size and gzip -9 size                                      (< 1.5 MB)
// Medians over the runs; the last line is the figures as JSON.
import { chromiumPath } from '../tests/e2e/browser.mjs';
import { chromium } from 'playwright-core';
import { spawn } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { gzipSync } from 'node:zlib';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const runsArg = process.argv.indexOf('--runs');
const RUNS = runsArg > 0 ? Math.max(1, Number(process.argv[runsArg + 1]) || 5) : 5;
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2; };

const port = await new Promise((resolve, reject) => {
  const srv = net.createServer();
  srv.on('error', reject);
  srv.listen(0, '127.0.0.1', () => { const { port: p } = srv.address(); srv.close(() => resolve(p)); });
});
const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', root], { stdio: 'ignore' });
process.on('exit', () => { if (server.exitCode === null) server.kill('SIGTERM'); });
for (let k = 0; k < 100; k++) {
  const up = await new Promise((r) => { const s = net.connect(port, '127.0.0.1', () => { s.destroy(); r(true); }); s.on('error', () => r(false)); });
  if (up) break;
  await new Promise((r) => setTimeout(r, 100));
}
const base = `http://127.0.0.1:${port}/www/`;
const browser = await chromium.launch({
  executablePath: chromiumPath(), headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
const out = {};
try {
  // 1. Load to interactive, fresh context (empty cache) each run.
  const loads = [], firsts = [], starts = [];
  for (let r = 0; r < RUNS; r++) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
    const page = await ctx.newPage();
    await page.goto(`${base}index.html`);
    await page.waitForFunction(() => document.body.dataset.readyMs && Number(document.body.dataset.solveSeq ?? 0) > 0, null, { timeout: 30000 });
    loads.push(Number(await page.getAttribute('body', 'data-ready-ms')));
    starts.push(Number(await page.getAttribute('body', 'data-wasm-start-ms')));
    firsts.push(await page.evaluate(() => performance.getEntriesByType('navigation')[0] && performance.now()));
    const firstVerdict = await page.evaluate(() => Number(document.body.dataset.firstVerdictMs ?? NaN));
    if (Number.isFinite(firstVerdict)) firsts[firsts.length - 1] = firstVerdict;
    await ctx.close();
  }
  out.load_ms = median(loads);
  out.wasm_startup_ms = median(starts);
  out.first_verdict_ms = median(firsts);

  const ctx = await browser.newContext({ viewport: { width: 1280, height: 900 } });
  const page = await ctx.newPage();
  await page.goto(`${base}index.html`);
  await page.waitForFunction(() => Number(document.body.dataset.solveSeq ?? 0) > 0, null, { timeout: 30000 });
  const solveOnce = async () => {
    const n = await page.evaluate(() => Number(document.body.dataset.solveSeq));
    await page.click('#solve');
    await page.waitForFunction((k) => Number(document.body.dataset.solveSeq) > k, n, { timeout: 30000 });
    return Number(await page.getAttribute('body', 'data-solve-to-plot-ms'));
  };

  // 2. Solve to plot, worked example (3 segments).
  const solves = [];
  for (let r = 0; r < Math.max(10, RUNS * 4); r++) solves.push(await solveOnce());
  out.solve_to_plot_ms = median(solves);
  if ((await page.textContent('#verdict-word')).trim() !== 'feasible') throw new Error('the worked example did not solve as feasible');

  // 3. Live re-solve while dragging: 10 waypoints, 10 obstacles.
  const waypoints = Array.from({ length: 10 }, (_, i) => ({ position: [String(i + 1), String(i % 2 ? 2 : 0)] }));
  const obstacles = Array.from({ length: 10 }, (_, i) => ({ name: `disk ${i + 1}`, region: `(x - ${i + 1})^2 + (y - 6)^2 <= 1/4` }));
  const scene = { version: 1, dimension: 2, integrators: 2, input_degree: 2, initial_acceleration: 'zero',
    start: { position: ['0', '0'] }, goal: { position: ['11', '0'] }, waypoints,
    acceleration_bounds: [['-1', '1'], ['-1', '1']], workspace: 'y >= -3', obstacles };
  const hash = `#scene=${Buffer.from(JSON.stringify(scene)).toString('base64url')}`;
  await page.goto(`${base}index.html${hash}`);
  await page.waitForFunction(() => Number(document.body.dataset.solveSeq ?? 0) > 0 && document.querySelector('#verdict-word').textContent === 'feasible', null, { timeout: 30000 });
  const fulls = [];
  for (let r = 0; r < Math.max(5, RUNS); r++) fulls.push(await solveOnce());
  out.full_solve_10x10_ms = median(fulls);
  await page.selectOption('#snap', '1/100');
  // The drag is driven from inside the page (pointer events every 8 ms, as a fast mouse sends
  // them), so the figure is the page's rate, not the rate at which the test harness can send input.
  const rates = [];
  for (let r = 0; r < 3; r++) {
    const [sx, sy] = await page.evaluate(() => window.qeplanPage.toScreen(5, 0));
    const [, ty] = await page.evaluate(() => window.qeplanPage.toScreen(5, 3));
    const m = await page.evaluate(([x, y, yTop]) => new Promise((resolve) => {
      const c = document.querySelector('#workspace');
      const fire = (type, px, py) => c.dispatchEvent(new PointerEvent(type, { clientX: px, clientY: py, button: 0, buttons: 1, pointerId: 1, bubbles: true, isPrimary: true, pointerType: 'mouse' }));
      fire('pointerdown', x, y);
      const n0 = Number(document.body.dataset.solveSeq);
      const t0 = performance.now();
      let k = 0;
      const step = () => {
        k++;
        fire('pointermove', x + 15 * Math.sin(k / 5), y + (yTop - y) * (0.5 - 0.5 * Math.cos(k / 9)));
        if (performance.now() - t0 < 3000) { setTimeout(step, 8); return; }
        const secs = (performance.now() - t0) / 1000;
        const solves = Number(document.body.dataset.solveSeq) - n0;
        fire('pointerup', x, y);
        resolve({ moves: k, solves, secs });
      };
      step();
    }), [sx, sy, ty]);
    rates.push(m.solves / m.secs);
    out.drag_events_per_s = Math.round(m.moves / m.secs);
    // Let the full plan after the release finish, and put the waypoint back.
    await page.waitForTimeout(500);
    await page.fill('#points li:nth-child(6) input[data-axis="0"]', '5');
    await page.fill('#points li:nth-child(6) input[data-axis="1"]', '0');
    await page.waitForTimeout(600);
  }
  out.live_updates_per_s = median(rates);

  // 3b. Dragging an obstacle (disk 5, centre (5, 6)) in the same scene for 3 s: verdict updates
  // per second and the page's frame times (requestAnimationFrame intervals) while it moves; each
  // move makes the formula again and re-rasterises the regions.
  {
    const [sx, sy] = await page.evaluate(() => window.qeplanPage.toScreen(5, 6));
    const m = await page.evaluate(([x, y]) => new Promise((resolve) => {
      const c = document.querySelector('#workspace');
      const fire = (type, px, py) => c.dispatchEvent(new PointerEvent(type, { clientX: px, clientY: py, button: 0, buttons: 1, pointerId: 1, bubbles: true, isPrimary: true, pointerType: 'mouse' }));
      const frames = [];
      let last = performance.now(), on = true;
      const tick = (t) => { frames.push(t - last); last = t; if (on) requestAnimationFrame(tick); };
      requestAnimationFrame(tick);
      fire('pointerdown', x, y);
      const n0 = Number(document.body.dataset.solveSeq);
      const s0 = { ...window.qeplanPage.stats() };
      const t0 = performance.now();
      let k = 0;
      const step = () => {
        k++;
        fire('pointermove', x + 40 * Math.sin(k / 7), y + 20 * (0.5 - 0.5 * Math.cos(k / 9)));
        if (performance.now() - t0 < 3000) { setTimeout(step, 8); return; }
        const secs = (performance.now() - t0) / 1000;
        const s1 = window.qeplanPage.stats();
        on = false;
        fire('pointerup', x, y);
        resolve({ moves: k, solves: Number(document.body.dataset.solveSeq) - n0, secs, frames, rasters: s1.regionBuilds - s0.regionBuilds, rasterMs: s1.lastRegionMs, drawMs: (s1.drawMs - s0.drawMs) / Math.max(1, s1.draws - s0.draws) });
      };
      step();
    }), [sx, sy]);
    const fr = [...m.frames].sort((a, b) => a - b);
    out.obstacle_drag_updates_per_s = m.solves / m.secs;
    out.obstacle_drag_frame_ms_median = median(fr);
    out.obstacle_drag_frame_ms_p95 = fr[Math.floor(fr.length * 0.95)];
    out.obstacle_drag_draw_ms = m.drawMs;
    out.obstacle_drag_rasters_per_s = m.rasters / m.secs;
    await page.waitForTimeout(500);
  }
  await ctx.close();

  // 4. Size.
  const wasm = readFileSync(path.join(root, 'www/pkg/qeplan_bg.wasm'));
  out.wasm_bytes = wasm.length;
  out.wasm_gzip_bytes = gzipSync(wasm, { level: 9 }).length;
} finally {
  await browser.close();
}

const f1 = (x) => (Number.isFinite(x) ? x.toFixed(1) : String(x));
const mb = (b) => `${(b / 1e6).toFixed(2)} MB`;
console.log(`page speed (headless Chromium, localhost, medians of ${RUNS} runs)`);
console.log(`  load to interactive (solver ready)      ${f1(out.load_ms)} ms      target < 1000 ms   ${out.load_ms < 1000 ? 'ok' : 'MISSED'}`);
console.log(`  wasm start-up (fetch, compile, instantiate in the worker) ${f1(out.wasm_startup_ms)} ms`);
console.log(`  load to first verdict + plot            ${f1(out.first_verdict_ms)} ms`);
console.log(`  solve to plot, 3-segment worked example ${f1(out.solve_to_plot_ms)} ms      target < 100 ms    ${out.solve_to_plot_ms < 100 ? 'ok' : 'MISSED'}`);
console.log(`  live re-solve while dragging, 10 + 10   ${f1(out.live_updates_per_s)} updates/s (${out.drag_events_per_s} pointer moves/s)   target >= 30   ${out.live_updates_per_s >= 30 ? 'ok' : 'MISSED'}`);
console.log(`  full solve to plot of that scene        ${f1(out.full_solve_10x10_ms)} ms`);
console.log(`  dragging an obstacle in that scene      ${f1(out.obstacle_drag_updates_per_s)} updates/s; frames ${f1(out.obstacle_drag_frame_ms_median)} ms median, ${f1(out.obstacle_drag_frame_ms_p95)} ms p95; canvas draw ${f1(out.obstacle_drag_draw_ms)} ms; ${f1(out.obstacle_drag_rasters_per_s)} region rasters/s`);
console.log(`  wasm                                    ${mb(out.wasm_bytes)} (${mb(out.wasm_gzip_bytes)} gzip -9)   target < 1.5 MB   ${out.wasm_bytes < 1.5e6 ? 'ok' : 'MISSED'}`);
console.log(JSON.stringify(out));
process.exit(0);
