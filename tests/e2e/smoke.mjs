// End-to-end test of the page in headless Debian Chromium (playwright-core).
//   node tests/e2e/smoke.mjs        (after scripts/build-wasm.sh)
// Serves the REPOSITORY ROOT, so the page is loaded from the sub-path /www/index.html, exactly as
// it would be from a project page, and the embed demo from another directory (examples/embed/).
// Covers every example scene, dragging, drawing obstacles, cancel, budget errors, import, share
// links (hostile and broken ones too), embedding, the QE console (answers, generic, at values,
// needs CAD, cancel), the CAD view (a formula and a scene's free space, hover), keyboard editing and focus, settings entries that cannot be used, the
// verdict on the first screen, the 360 px layout, and curved families (tests/e2e/curved.mjs: the
// certificates, the time set on the plots, the whole-segment certificate, the family settings with
// continuity planned, the parameter region panel against the hand-built fixture and with the real
// solver: Figure 1's two-parameter region, which the planner leaves null today (the labelled
// approximation is shaded), and the exact one-parameter strip, clicked and certified).
// Fails on any page error, failed request, HTTP error or console error. Writes screenshots to
// tests/e2e/artifacts/ (git-ignored). Every wait is bounded.
import { chromiumPath } from './browser.mjs';
import { curvedChecks } from './curved.mjs';
import { chromium } from 'playwright-core';
import { spawn } from 'node:child_process';
import { mkdirSync, readFileSync } from 'node:fs';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { derivativeExact, evalExact } from '../../www/js/format.js';
import { parseRat, sub, toText } from '../../www/js/rational.js';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const artifacts = path.join(root, 'tests/e2e/artifacts');
const TIMEOUT = 20_000;
const t0 = Date.now();
const log = (...a) => console.log(`[e2e ${((Date.now() - t0) / 1000).toFixed(1)}s]`, ...a);

// The whole run is bounded, whatever hangs.
const watchdog = setTimeout(() => {
  console.log('e2e: watchdog fired after 150 s');
  console.log('e2e: 0 passed, 1 failed');
  process.exit(1);
}, 150_000);

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

async function waitForPort(port, ms) {
  const deadline = Date.now() + ms;
  while (Date.now() < deadline) {
    const up = await new Promise((resolve) => {
      const s = net.connect(port, '127.0.0.1', () => { s.destroy(); resolve(true); });
      s.on('error', () => resolve(false));
    });
    if (up) return;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error(`server did not listen on ${port} within ${ms} ms`);
}

const port = await freePort();
const server = spawn('python3', ['-m', 'http.server', String(port), '--bind', '127.0.0.1', '--directory', root], {
  stdio: ['ignore', 'ignore', 'pipe'],
});
let serverLog = '';
server.stderr.on('data', (d) => { serverLog = (serverLog + d).slice(-4000); });
const stopServer = () => { if (server.exitCode === null) server.kill('SIGTERM'); };
process.on('exit', stopServer);

const problems = [];
let passed = 0;
let failed = 0;
let browser;

// E2E_ONLY=regex runs only the checks whose names match (and the first, which loads the page).
const only = process.env.E2E_ONLY ? new RegExp(process.env.E2E_ONLY) : null;
async function check(name, fn) {
  if (only && passed + failed > 0 && !only.test(name)) return;
  try {
    await fn();
    passed++;
    log(`ok   ${name}`);
  } catch (err) {
    failed++;
    log(`FAIL ${name}: ${err && err.message ? err.message : err}`);
    // A check that fails half-way may leave the page on another tab: go back to the scene, so
    // the next checks test what they name instead of failing on a hidden control.
    if (afterFailure) await afterFailure().catch(() => {});
  }
}
let afterFailure = null;

const expect = (cond, message) => { if (!cond) throw new Error(message); };

try {
  await waitForPort(port, 10_000);
  const base = `http://127.0.0.1:${port}/www/`;
  log('serving', root, 'at', base);

  browser = await chromium.launch({
    executablePath: chromiumPath(),
    headless: true,
    timeout: 30_000,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic'],
  });
  const context = await browser.newContext({ viewport: { width: 1280, height: 900 }, acceptDownloads: true });
  const page = await context.newPage();
  afterFailure = async () => { if (await page.isVisible('#tab-scene')) await page.click('#tab-scene', { timeout: 3000 }); };
  page.setDefaultTimeout(TIMEOUT);
  page.on('pageerror', (e) => problems.push(`pageerror: ${e}`));
  page.on('requestfailed', (r) => problems.push(`request failed: ${r.url()} ${r.failure()?.errorText ?? ''}`));
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console error: ${m.text()}`);
    else log(`[console.${m.type()}] ${m.text()}`);
  });
  page.on('worker', (w) => log('worker started:', w.url().replace(base, '')));
  mkdirSync(artifacts, { recursive: true });
  const shot = (name, p = page, fullPage = true) => p.screenshot({ path: path.join(artifacts, `${name}.png`), fullPage });


  const seq = () => page.evaluate(() => Number(document.body.dataset.solveSeq ?? 0));
  const afterSolve = (n, p = page) => p.waitForFunction((k) => Number(document.body.dataset.solveSeq ?? 0) > k, n, { timeout: TIMEOUT });
  const verdict = async (p = page) => ({
    word: (await p.textContent('#verdict-word')).trim(),
    reason: (await p.textContent('#verdict-reason')).trim(),
    kind: await p.getAttribute('#verdict', 'data-verdict'),
  });
  async function loadExample(name) {
    const n = await seq();
    await page.selectOption('#examples', name);
    await afterSolve(n);
    // A live re-solve may still follow; settle on the last one.
    await page.waitForFunction(() => !document.querySelector('#status').dataset.busy || document.querySelector('#status').dataset.busy === '0');
    return verdict();
  }
  const tableText = async () => (await page.textContent('#segments')) + (await page.textContent('#violations'));
  // Drags from world point a to b on the canvas, in steps, then releases.
  async function dragWorld(a, b, steps = 12) {
    const [x0, y0] = await page.evaluate(([x, y]) => window.qeplanPage.toScreen(x, y), a);
    const [x1, y1] = await page.evaluate(([x, y]) => window.qeplanPage.toScreen(x, y), b);
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    for (let k = 1; k <= steps; k++) await page.mouse.move(x0 + ((x1 - x0) * k) / steps, y0 + ((y1 - y0) * k) / steps);
    await page.mouse.up();
  }
  async function settle() {
    await page.waitForFunction(() => document.querySelector('#status').dataset.busy !== '1' && !document.querySelector('#cancel').disabled === false, null, { timeout: TIMEOUT });
  }

  await check('page loads from a sub-path, the solver becomes ready, the worked example is feasible', async () => {
    const resp = await page.goto(`${base}index.html`, { waitUntil: 'load', timeout: TIMEOUT });
    expect(resp && resp.ok(), `index.html: HTTP ${resp && resp.status()}`);
    const wasm = await page.request.head(`${base}pkg/qeplan_bg.wasm`);
    expect(wasm.headers()['content-type'] === 'application/wasm', `wasm served as ${wasm.headers()['content-type']}`);
    await afterSolve(0);
    const v = await verdict();
    log('verdict:', v.word, '|', v.reason.slice(0, 120), '| ready at', await page.getAttribute('body', 'data-ready-ms'), 'ms');
    expect(v.word === 'feasible' && /3 segment/.test(v.reason), `got ${v.word}: ${v.reason}`);
    expect(/sqrt\(6\)/.test(await tableText()), 'no exact minimal duration sqrt(6) in the table');
    // Copy buttons are told apart by screen readers, and their outcome is announced.
    const copyNames = await page.$$eval('#segments button.icon', (bs) => bs.map((b) => b.getAttribute('aria-label')));
    expect(copyNames.includes('copy the coefficients of segment 1') && new Set(copyNames).size === copyNames.length, `copy buttons ${copyNames}`);
    await page.click('#segments tbody tr:first-child details summary');
    await page.click('#segments button[aria-label="copy the coefficients of segment 1"]');
    await page.waitForFunction(() => /copied the coefficients of segment 1|could not copy/.test(document.querySelector('#status').textContent));
    await page.click('#segments tbody tr:first-child details summary');
    await page.evaluate(() => window.scrollTo(0, 0)); // the checks below use the window's first screen
    // The verdict is on the first screen (it used to start below the fold at 1280 x 900), and
    // its word is also at the top of the page.
    const fold = await page.evaluate(() => ({ bottom: document.querySelector('#verdict-word').getBoundingClientRect().bottom, h: innerHeight }));
    expect(fold.bottom <= fold.h, `the verdict ends at ${fold.bottom} px, below the ${fold.h} px window`);
    expect((await page.textContent('#verdict-chip')) === 'feasible' && await page.isVisible('#verdict-chip'), 'no verdict chip at the top');
    await shot('01-worked-example-desktop');
  });

  // Element rectangles (getBoundingClientRect) of a page, for the layout checks.
  const rects = (p, sel) => p.evaluate((ids) => ids.map((q) => { const r = document.querySelector(q).getBoundingClientRect(); return { q, top: r.top, bottom: r.bottom, left: r.left, right: r.right, w: innerWidth, h: innerHeight }; }), sel);
  const inView = (list) => list.filter((r) => !(r.top >= 0 && r.left >= 0 && r.bottom <= r.h + 0.5 && r.right <= r.w + 0.5 && r.bottom > r.top)).map((r) => `${r.q} at ${Math.round(r.left)},${Math.round(r.top)}-${Math.round(r.right)},${Math.round(r.bottom)} (window ${r.w}x${r.h})`);

  await check('layout: at 1280x800 and 1920x1080 the canvas, the verdict, the plots and the editor are on the first screen', async () => {
    for (const [w, h] of [[1280, 800], [1920, 1080]]) {
      await page.setViewportSize({ width: w, height: h });
      await page.evaluate(() => window.scrollTo(0, 0));
      await page.waitForTimeout(150);
      const out = inView(await rects(page, ['#workspace', '#verdict', '#verdict-word', '#plot', '#plot-readout', '#time', '#points', '#solve']));
      expect(out.length === 0, `off the first screen: ${out.join('; ')}`);
      const [canvas, plot] = await rects(page, ['#workspace', '#plot']);
      expect(canvas.right - canvas.left >= 420 && plot.bottom - plot.top >= 280, `canvas ${canvas.right - canvas.left} px wide, plots ${plot.bottom - plot.top} px high`);
      await shot(`00-layout-${w}x${h}`, page, false);
    }
    // The plots fold away (a details element) and come back.
    await page.click('#plots-box > summary');
    expect(await page.isHidden('#plot'), 'the plots did not fold');
    await page.click('#plots-box > summary');
    await page.setViewportSize({ width: 1280, height: 900 });
  });

  const EXAMPLES = [
    ['worked-example', 'feasible', /3 segment/, /2\*sqrt\(6\)[\s\S]*T\^2 >= 24/],
    ['worked-example-paper-numbers', '5 violations', /acceleration on axis x leaves \[-1, 1\]/, /worst 24[\s\S]*"--", but its velocity pattern is "-\+"/],
    ['figure3-waypoint', 'feasible', /2 segment/, /sqrt\(39\)/],
    ['figure1-direct', 'infeasible', /meets obstacle "disk"[\s\S]*no duration can fix it/, /obstacle 1 "disk"[\s\S]*the root of [^x]*s\^8[^x]* = 0 with s in \(0\.317612415187, 0\.317612415188\)/],
    ['tangent-closed', 'infeasible', /closed disk touching the path/, /infeasible/],
    ['tangent-open', 'feasible', /1 segment/, /feasible/],
    ['space-3d', 'feasible', /2 segment/, /\+0\+/],
  ];
  for (const [name, word, reason, table] of EXAMPLES) {
    await check(`example ${name}: ${word}`, async () => {
      const v = await loadExample(name);
      log(`${name}:`, v.word, '|', v.reason.slice(0, 100));
      expect(v.word === word, `verdict ${JSON.stringify(v.word)}, wanted ${word}`);
      expect(reason.test(v.reason), `reason ${JSON.stringify(v.reason.slice(0, 300))}`);
      expect(table.test(await tableText()), `table lacks ${table}`);
      if (name === 'figure1-direct' || name === 'worked-example-paper-numbers' || name === 'space-3d') await shot(`02-example-${name}`);
    });
  }

  await check('dragging a waypoint so the path crosses the disk makes it infeasible live, dragging it back feasible again', async () => {
    await loadExample('figure3-waypoint');
    const [x0, y0] = await page.evaluate(() => window.qeplanPage.toScreen(51 / 16, 3 / 4));
    const [x1, y1] = await page.evaluate(() => window.qeplanPage.toScreen(3, 3));
    await page.mouse.move(x0, y0);
    await page.mouse.down();
    let live = '';
    try {
      for (let k = 1; k <= 10; k++) await page.mouse.move(x0 + ((x1 - x0) * k) / 10, y0 + ((y1 - y0) * k) / 10);
      // While the button is still down, the live verdict follows the drag.
      await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'infeasible' && /live preview/.test(document.querySelector('#verdict-time').textContent), null, { timeout: TIMEOUT });
      live = await page.textContent('#verdict-time');
      expect((await page.getAttribute('#verdict', 'aria-busy')) === 'true', 'the live previews are announced while dragging');
      await shot('03-dragged-across-disk');
    } finally {
      await page.mouse.up();
    }
    // The full plan follows the release; it agrees.
    await page.waitForFunction(() => !/live preview/.test(document.querySelector('#verdict-time').textContent) && document.querySelector('#verdict-word').textContent === 'infeasible', null, { timeout: TIMEOUT });
    const wp = await page.inputValue('#points li:nth-child(2) input[data-axis="0"]');
    expect(wp === '3', `waypoint x is ${wp}`);
    expect((await page.getAttribute('#verdict', 'aria-busy')) === null, 'the verdict stays aria-busy after the release');
    // A pointer press focuses the canvas without the keyboard focus ring (after the examples menu it showed one).
    const f = await page.evaluate(() => [document.activeElement.id, document.activeElement.matches(':focus-visible')]);
    expect(f[0] === 'workspace' && f[1] === false, `canvas focus after a drag: ${f}`);
    expect((await page.inputValue('#examples')) === '', 'the examples menu still names the example after an edit');
    // A coordinate the page cannot read is named in words (the last valid value stays in use).
    await page.fill('#points li:nth-child(2) input[data-axis="1"]', '1e5');
    expect(/waypoint 1 y: "1e5" is not an exact number.*the last valid value 3 is used/.test(await page.textContent('#points-error')), `points error: ${await page.textContent('#points-error')}`);
    await page.fill('#points li:nth-child(2) input[data-axis="1"]', '3');
    expect(await page.isHidden('#points-error'), 'the points error stays after a fix');
    log('while dragging:', live);
    await dragWorld([3, 3], [13 / 4, 3 / 4]);
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'feasible', null, { timeout: TIMEOUT });
    expect((await page.inputValue('#points li:nth-child(2) input[data-axis="0"]')) === '13/4', 'waypoint did not snap to 13/4');
  });

  await check('drawing a disk and a polygon adds exact obstacles; a bad formula is underlined', async () => {
    await loadExample('tangent-open');
    const count = () => page.locator('#obstacles > li').count();
    const before = await count();
    await page.click('[data-tool="disk"]');
    expect(/without a mouse: "Add a formula"/.test(await page.textContent('#tool-hint')), 'the disk tool does not say how to add one without a mouse');
    await dragWorld([1, -1], [1, -3 / 2], 4);
    await page.click('[data-tool="select"]');
    await page.waitForFunction((n) => document.querySelectorAll('#obstacles > li').length > n, before);
    const disk = await page.inputValue('#obstacles > li:last-child .region');
    expect(disk === '(x - 1)^2 + (y + 1)^2 <= 1/4', `disk ${disk}`);
    await page.click('[data-tool="ellipse"]');
    await dragWorld([3, -1], [7 / 2, -5 / 4], 4);
    await page.waitForFunction((n) => document.querySelectorAll('#obstacles > li').length > n + 1, before);
    const ellipse = await page.inputValue('#obstacles > li:last-child .region');
    expect(ellipse === '1/16*(x - 3)^2 + 1/4*(y + 1)^2 <= 1/64', `ellipse ${ellipse}`);
    await page.click('[data-tool="halfplane"]');
    await page.uncheck('#closed');
    await dragWorld([-1, 1], [3, 1], 4);
    await page.waitForFunction((n) => document.querySelectorAll('#obstacles > li').length > n + 2, before);
    const half = await page.inputValue('#obstacles > li:last-child .region');
    expect(half === 'y - 1 > 0', `half-plane ${half}`);
    expect((await page.textContent('#obstacles > li:last-child .kind')) === 'open (dashed)', 'the half-plane is not drawn as open');
    await page.check('#closed');
    // Delete the two, so the polygon below is the last one again.
    for (let k = 0; k < 2; k++) await page.click('#obstacles > li:last-child button[aria-label^="delete"]');
    await page.click('[data-tool="polygon"]');
    await page.focus('#workspace');
    for (const [x, y] of [[0, -1 / 2], [2, -1 / 2], [2, -1], [1, -3 / 4], [0, -1]]) {
      const [sx, sy] = await page.evaluate(([a, b]) => window.qeplanPage.toScreen(a, b), [x, y]);
      await page.mouse.click(sx, sy);
    }
    await page.keyboard.press('Enter');
    await page.waitForFunction((n) => document.querySelectorAll('#obstacles > li').length > n + 1, before);
    const poly = await page.inputValue('#obstacles > li:last-child .region');
    log('polygon:', poly);
    expect(/ or /.test(poly) && />= 0/.test(poly), `polygon formula ${poly}`);
    // The long formula stays in the list: the hint under the canvas (which pushed the verdict down) stays short.
    const hint = await page.textContent('#tool-hint');
    expect(hint.length < 100 && /added polygon/.test(hint), `tool hint: ${hint}`);
    await page.click('[data-tool="select"]');
    await page.fill('#obstacles > li:last-child .region', 'x +* 1 > 0');
    const mark = await page.textContent('#obstacles > li:last-child .src-error mark');
    expect(mark === '*', `underlined ${JSON.stringify(mark)}`);
    await page.fill('#obstacles > li:last-child .oname', '<img src=x onerror=alert(1)>');
    await page.click('#solve');
    await page.waitForFunction(() => document.querySelector('#verdict').dataset.verdict === 'error');
    expect(/obstacle 3's region/.test(await page.textContent('#verdict-reason')), 'the region error does not name its field');
    // Under an error the canvas drops the last solve's verdict colours and contact mark, and its exports.
    expect(await page.evaluate(() => window.qeplanPage.canvasDecisions()) === null, 'the canvas still shows the previous verdict under an error');
    expect(await page.isDisabled('#export-csv'), 'the stale trajectory can still be exported after an error');
    expect(await page.locator('main img').count() === 0, 'an <img> element was made from user text');
    await shot('04-drawn-obstacles');
  });

  await check('"Add a formula" on the worked example does not put its disk on the start', async () => {
    await loadExample('worked-example');
    const n = await seq();
    await page.click('#add-obstacle');
    await afterSolve(n);
    await settle();
    const v = await verdict();
    expect(v.kind !== 'error', `adding a formula made the scene invalid: ${v.reason.slice(0, 160)}`);
    await page.click('#obstacles > li:last-child button[aria-label^="delete"]');
  });

  await check('settings: velocity bounds change the minimal durations; a fixed short duration is infeasible; the animation plays', async () => {
    await loadExample('worked-example');
    await page.evaluate(() => { document.querySelector('#panel-scene .panel details:nth-of-type(3)').open = true; });
    for (const [axis, side, v] of [[0, 0, '-1/10'], [0, 1, '1/10'], [1, 0, '-1/10'], [1, 1, '1/10']]) {
      await page.fill(`[data-key="velocity_bounds"][data-axis="${axis}"][data-side="${side}"]`, v);
    }
    await page.waitForFunction(() => /80\/9/.test(document.querySelector('#segments').textContent), null, { timeout: TIMEOUT });
    expect(/320\/9/.test(await tableText()), 'minimal duration 320/9 missing');
    // Half a bound is not applied, and the page says so next to the fields (it used to say nothing).
    await page.fill('[data-key="acceleration_bounds"][data-axis="0"][data-side="1"]', '');
    await page.waitForSelector('#settings-error:not([hidden])');
    expect(/acceleration bounds on x: the upper bound is missing/.test(await page.textContent('#settings-error')), `settings error ${await page.textContent('#settings-error')}`);
    const border = await page.$eval('[data-key="acceleration_bounds"][data-axis="0"][data-side="1"]', (e) => getComputedStyle(e).borderTopColor);
    expect(border === 'rgb(163, 41, 31)', `an invalid field is not marked: border ${border}`);
    await page.fill('[data-key="acceleration_bounds"][data-axis="0"][data-side="1"]', '1');
    await page.waitForSelector('#settings-error', { state: 'hidden' });
    await page.selectOption('#durations-mode', 'fixed');
    await page.fill('#durations', '1, abc, ');
    expect(/segment 1: "abc" is not an exact number/.test(await page.textContent('#settings-error')), 'a bad duration is not named');
    // Adding a waypoint keeps one fixed duration per segment (it used to make the scene invalid).
    await page.fill('#durations', '40, 40, 40');
    await page.click('#add-point');
    expect((await page.inputValue('#durations')) === '40, 40, , ', `durations after adding a point: ${await page.inputValue('#durations')}`);
    await page.waitForFunction(() => document.querySelector('#status').dataset.busy !== '1' && document.querySelector('#verdict').dataset.verdict !== 'busy');
    expect((await verdict()).kind !== 'error', `adding a point with fixed durations: ${(await verdict()).reason}`);
    await page.click('#points > li:nth-last-child(2) button[aria-label^="delete"]');
    await page.fill('#durations', '1, , ');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'infeasible', null, { timeout: TIMEOUT });
    const v = await verdict();
    expect(/fixed duration 1 is below the minimal duration/.test(v.reason), `reason ${v.reason}`);
    await page.selectOption('#durations-mode', 'free');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'feasible', null, { timeout: TIMEOUT });
    await page.click('#play');
    await page.waitForFunction(() => Number(document.querySelector('#time').value) > 50, null, { timeout: TIMEOUT });
    await page.click('#play');
    expect(/t ≈ [1-9]/.test(await page.textContent('#time-out')), `time ${await page.textContent('#time-out')}`);
    await page.fill('#time', '500');
    await shot('04b-settings-animation');
  });

  await check('with live re-solve off, an edit marks the last verdict as out of date until Solve', async () => {
    await loadExample('figure3-waypoint');
    await page.uncheck('#live');
    try {
      await page.fill('#points li:nth-child(2) input[data-axis="1"]', '3');
      await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'not solved', null, { timeout: 3000 });
      expect(/press Solve/.test(await page.textContent('#verdict-reason')), 'no advice to press Solve');
      expect(await page.evaluate(() => window.qeplanPage.canvasDecisions()) === null, 'the canvas keeps the old verdict colours');
      const n = await seq();
      await page.click('#solve');
      await afterSolve(n);
      expect((await verdict()).word === 'infeasible', `after Solve: ${(await verdict()).word}`);
      // The work budget is not part of the scene, but the verdict was reached under it.
      await page.evaluate(() => { document.querySelector('#panel-scene .panel details:nth-of-type(3)').open = true; });
      await page.fill('#budget', '123456789');
      await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'not solved', null, { timeout: 3000 });
      expect((await page.inputValue('#examples')) === 'figure3-waypoint' || (await page.inputValue('#examples')) === '', 'examples menu');
      await page.fill('#budget', '');
    } finally {
      await page.check('#live');
    }
  });

  await check('an unknown verdict is shown as unknown, with the reason', async () => {
    // Infeasible (y = 0 is forced and touches the closed disk) by the whole-segment sentence,
    // which a work budget of 1M steps does not cover: then the answer is unknown.
    const scene = { version: 1, dimension: 2, integrators: 2, input_degree: 2, start: { position: ['0', '0'], velocity: ['1', '0'] }, goal: { position: ['2', '0'] },
      acceleration_bounds: [['-1/10', '1/10'], ['-1/10', '1/10']], obstacles: [{ name: 'd', region: '(x-1)^2+(y-1/2)^2<=1/4' }] };
    await page.evaluate(() => { document.querySelector('#panel-scene .panel details:nth-of-type(3)').open = true; });
    await page.fill('#budget', '1000000');
    // The budget edit re-solves the previous scene live: let that finish first, so its verdict
    // cannot be taken for this file's.
    await page.waitForFunction(() => document.querySelector('#status').dataset.busy !== '1', null, { timeout: TIMEOUT });
    await page.setInputFiles('#import-file', { name: 'moving-start.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scene)) });
    // A solve the import cancels shows as unknown (cancelled) for a moment: wait for this file's.
    await page.waitForFunction(() => document.querySelector('#verdict').dataset.verdict === 'unknown' && /not a proof of infeasibility/.test(document.querySelector('#verdict-reason').textContent), null, { timeout: TIMEOUT }).catch(() => {});
    const v = await verdict();
    // A file whose mistake is in a point: the error names the field and marks that input.
    const bad = { ...scene, goal: { position: ['2', 'abc'] } };
    await page.setInputFiles('#import-file', { name: 'bad-goal.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(bad)) });
    // Wait for this file's error (a stale verdict of the previous solve may show for a moment).
    await page.waitForFunction(() => document.querySelector('#verdict').dataset.verdict === 'error' && /goal\.position\[1\]/.test(document.querySelector('#verdict-reason').textContent), null, { timeout: TIMEOUT }).catch(() => {});
    const said = `${await page.getAttribute('#verdict', 'data-verdict')}: ${await page.textContent('#verdict-reason')}`;
    expect(/goal\.position\[1\]/.test(said), `the error does not name goal.position[1]: ${said.slice(0, 300)}`);
    expect((await page.getAttribute('#points > li:last-child input[data-axis="1"]', 'aria-invalid')) === 'true', 'the goal y input is not marked');
    expect((await page.getAttribute('#points > li:last-child input[data-axis="0"]', 'aria-invalid')) !== 'true', 'the goal x input is marked');
    expect(v.word === 'unknown' && /not a proof of infeasibility/.test(v.reason) && /whole-segment sentence .* ran out of its share/.test(v.reason), `got ${v.word}: ${v.reason}`);
    await page.fill('#budget', '');
  });

  await check('a budget overrun is an error and the page keeps working', async () => {
    await loadExample('figure3-waypoint');
    await page.evaluate(() => { document.querySelector('#panel-scene .panel details:nth-of-type(3)').open = true; });
    // The time slider half way: after the error its thumb must be back at 0 with its label.
    await page.evaluate(() => { const t = document.querySelector('#time'); t.value = '500'; t.dispatchEvent(new Event('input', { bubbles: true })); });
    expect(/^t ≈ [1-9]/.test(await page.textContent('#time-out')), `slider moved: ${await page.textContent('#time-out')}`);
    // The budget field itself re-solves (it used to need Solve).
    await page.fill('#budget', '200');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'budget exceeded');
    expect(/raise the work budget under Settings/.test(await page.textContent('#verdict-hint')), 'no advice after a budget overrun');
    const slider = [await page.inputValue('#time'), await page.textContent('#time-out')];
    expect(slider[0] === '0' && slider[1] === 't = 0', `the slider after an error: ${slider}`);
    await page.fill('#budget', 'lots');
    expect(/work budget: "lots" is not a positive whole number/.test(await page.textContent('#settings-error')), 'a bad budget is not named');
    await page.fill('#budget', '');
    await page.click('#solve');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'feasible');
  });

  await check('importing a file that is not JSON says so, naming the file, and keeps the scene', async () => {
    const before = await page.inputValue('#points li:nth-child(1) input[data-axis="0"]');
    await page.setInputFiles('#import-file', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"version": 1, dimension: 2}') });
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'import failed');
    const v = await verdict();
    expect(/^broken\.json: the file is not JSON: .*line 1 column \d+.*unchanged/.test(v.reason), `import failed: ${v.reason}`);
    expect((await page.inputValue('#points li:nth-child(1) input[data-axis="0"]')) === before, 'the scene changed');
    // A key given twice (issue 9): JSON.parse would keep the last "obstacles" and drop the disk
    // silently; the file is refused in the solver's own words (asked here of a worker directly).
    const twice = '{\n  "version": 1,\n  "dimension": 2,\n  "start": {"position": ["0", "0"]},\n  "goal": {"position": ["4", "4"]},\n  "obstacles": [{"name": "disk", "region": "(x - 2)^2 + (y - 2)^2 <= 1"}],\n  "obstacles": []\n}\n';
    // A re-solve still owed from an earlier edit may replace the verdict soon after: record
    // every reason shown (a MutationObserver sees each one) instead of polling for it.
    await page.evaluate(() => {
      window.e2eReasons = [];
      const box = document.querySelector('#verdict-reason');
      new MutationObserver(() => window.e2eReasons.push(`${document.querySelector('#verdict-word').textContent}|${box.textContent.trim()}`))
        .observe(box, { childList: true, characterData: true, subtree: true });
    });
    await page.setInputFiles('#import-file', { name: 'twice.json', mimeType: 'application/json', buffer: Buffer.from(twice) });
    const shown = await (await page.waitForFunction(() => window.e2eReasons.find((r) => r.startsWith('import failed|twice.json')) ?? null)).jsonValue();
    const solverSays = await page.evaluate((text) => new Promise((resolve) => {
      const w = new Worker(new URL('js/worker.js', document.baseURI), { type: 'module' });
      w.onmessage = (e) => { if ('id' in e.data) { w.terminate(); resolve(e.data.error?.message ?? 'accepted'); } };
      w.postMessage({ id: 1, op: 'plan', request: { problem: text } });
    }), twice);
    const refused = shown.slice('import failed|'.length);
    expect(solverSays === 'obstacles: appears twice in the same object (the second time at line 7, column 13)' && refused.startsWith(`twice.json: ${solverSays} (hint: keep one "obstacles"`) && /unchanged/.test(refused),
      `a repeated key: the page says ${refused}; the solver ${solverSays}`);
    expect((await page.inputValue('#points li:nth-child(1) input[data-axis="0"]')) === before, 'the scene changed after a repeated key');
  });

  await check('importing a file loads it; cancelling a long job restarts the solver, and solving works again', async () => {
    const waypoints = Array.from({ length: 900 }, (_, i) => ({ position: [String(i + 1), String(i % 2)] }));
    const long = { version: 1, dimension: 2, start: { position: ['0', '0'] }, goal: { position: ['1000', '0'] }, waypoints,
      acceleration_bounds: [['-1', '1'], ['-1', '1']], obstacles: [{ name: 'far disk', region: '(x-100)^2 + (y-5)^2 <= 1' }] };
    await page.setInputFiles('#import-file', { name: 'long.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(long)) });
    await page.waitForFunction(() => document.querySelector('#status').dataset.busy === '1');
    // The 900 waypoints take about 0.4-0.6 s in wasm now (they took several seconds before the
    // planner's and the gcd's speed-ups): cancel soon after the job has started.
    await page.waitForTimeout(30);
    expect(!(await page.isDisabled('#cancel')), 'cancel is disabled during a long job (did it finish within 30 ms?)');
    const t = Date.now();
    await page.click('#cancel');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'cancelled');
    log(`cancelled after ${Date.now() - t} ms`);
    const why = await page.textContent('#verdict-reason');
    expect(/stopped this solve[\s\S]*Press Solve/.test(why), `the cancel says only ${JSON.stringify(why)}`);
    expect((await page.textContent('#time-out')) === 't = 0', 'the animation label still shows the previous scene');
    await shot('05-cancelled', page, false); // 900 waypoints: the full page is very long
    const scene = readFileSync(path.join(root, 'examples/scenes/figure3-waypoint.json'));
    await page.setInputFiles('#import-file', { name: 'figure3-waypoint.json', mimeType: 'application/json', buffer: scene });
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'feasible');
    expect((await page.inputValue('#points li:nth-child(2) input[data-axis="0"]')) === '51/16', 'imported waypoint');
    expect(/imported figure3-waypoint\.json|ready/.test(await page.textContent('#status')), 'status');
  });

  await check('exports: the problem file equals the example; trajectory JSON and CSV download', async () => {
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export')]);
    const text = readFileSync(await dl.path(), 'utf8');
    expect(JSON.stringify(JSON.parse(text)) === JSON.stringify(JSON.parse(readFileSync(path.join(root, 'examples/scenes/figure3-waypoint.json'), 'utf8'))), 'exported problem differs');
    const [csv] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
    const rows = readFileSync(await csv.path(), 'utf8').trim().split('\n');
    expect(rows[0] === 'segment,t,x,y,vx,vy,ax,ay' && rows.length > 50, `csv ${rows[0]} (${rows.length} rows)`);
    const [tj] = await Promise.all([page.waitForEvent('download'), page.click('#export-traj')]);
    expect(JSON.parse(readFileSync(await tj.path(), 'utf8')).segments.length === 2, 'trajectory JSON');
  });

  await check('the formulas view shows (10) in all three syntaxes', async () => {
    await page.click('#formulas-box summary');
    await page.click('#show-formulas');
    await page.waitForSelector('pre[data-syntax="smtlib"]');
    const q = await page.textContent('pre[data-syntax="qeplan"]');
    const c = await page.textContent('pre[data-syntax="qepcad"]');
    const s = await page.textContent('pre[data-syntax="smtlib"]');
    expect(/^ex /.test(q) && /\(x-2\)|x - 2|x-2/.test(q.replace(/\s+/g, ' ')) || q.length > 20, `qeplan ${q.slice(0, 80)}`);
    expect(c.length > 20 && /\(assert|declare-fun|declare-const/.test(s), 'qepcad/smtlib texts');
    await shot('06-formulas');
    // A segment that does not exist: one message, not one per syntax.
    await page.fill('#form-segment', '9');
    await page.click('#show-formulas');
    await page.waitForFunction(() => /does not exist/.test(document.querySelector('#formula-texts').textContent));
    expect((await page.locator('#formula-texts p').count()) === 1, 'the same error is shown per syntax');
    await page.fill('#form-segment', '0');
  });

  let shareUrl;
  await check('a share link reopens the same scene; a hostile link is refused politely', async () => {
    await page.click('#share');
    shareUrl = page.url();
    expect(/#scene=[A-Za-z0-9_-]+$/.test(shareUrl), `url ${shareUrl}`);
    const p2 = await context.newPage();
    p2.on('pageerror', (e) => problems.push(`pageerror (shared): ${e}`));
    await p2.goto(shareUrl);
    await afterSolve(0, p2);
    const v = await verdict(p2);
    expect(v.word === 'feasible', `shared page: ${v.word}`);
    // The verdict chip (an in-page link) used to replace #scene=... in the address bar with #verdict.
    await p2.click('#verdict-chip');
    expect(p2.url() === shareUrl, `the chip changed the URL to ${p2.url()}`);
    expect((await p2.inputValue('#points li:nth-child(2) input[data-axis="0"]')) === '51/16', 'shared waypoint');
    const bad = Buffer.from('{"__proto__": {"x": 1}, "obstacles": [{"name": "<script>alert(1)</script>", "region": "x < 1"}], "start": 7}').toString('base64url');
    await p2.goto(`${base}index.html#scene=${bad}`);
    await p2.waitForFunction(() => document.querySelector('#verdict').dataset.verdict === 'error', null, { timeout: TIMEOUT });
    expect(await p2.locator('main script').count() === 0, 'a <script> element was made from the fragment');
    await p2.goto(`${base}index.html#scene=%%%`);
    await p2.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'bad link', null, { timeout: TIMEOUT });
    // A link whose scene repeats a key (issue 9) is refused, naming the key and where.
    const twice = Buffer.from('{"dimension": 2, "start": {"position": ["0", "0"]}, "goal": {"position": ["1", "1"], "position": ["2", "2"]}}').toString('base64url');
    await p2.goto(`${base}index.html#scene=${twice}`);
    await p2.waitForFunction(() => /goal\.position: appears twice in the same object \(the second time at line 1, column 95\)/.test(document.querySelector('#verdict-reason').textContent), null, { timeout: TIMEOUT });
    await p2.close();
    // Opened fresh, a broken link used to be replaced by the default example, solved: "feasible".
    const p4 = await context.newPage();
    p4.on('pageerror', (e) => problems.push(`pageerror (broken link): ${e}`));
    await p4.goto(`${base}index.html#scene=eyJ2ZXJzaW9uIjo`);
    await p4.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: TIMEOUT });
    await p4.waitForTimeout(300);
    const broken = await verdict(p4);
    expect(broken.word === 'bad link' && /not JSON[\s\S]*not solved yet/.test(broken.reason), `a fresh broken link shows ${broken.word}: ${broken.reason}`);
    await p4.close();
  });

  await check('a solver that is ready before the page script runs still solves the scene', async () => {
    // boot.js starts the worker early; when it is ready before main.js runs (cached wasm, two
    // embeds at once), the client replays 'ready' inside its constructor. That solve used to
    // fail on uninitialised bindings (seen as a flaky pageerror in the embed check).
    const p5 = await context.newPage();
    const errors = [];
    p5.on('pageerror', (e) => errors.push(String(e)));
    await p5.route('**/www/js/main.js', async (route) => { await new Promise((r) => setTimeout(r, 1500)); await route.continue(); });
    await p5.goto(`${base}index.html`);
    await p5.waitForFunction(() => Number(document.body.dataset.solveSeq ?? 0) > 0, null, { timeout: TIMEOUT });
    const v = await verdict(p5);
    await p5.close();
    expect(errors.length === 0 && v.word === 'feasible', `late page script: ${v.word} ${v.reason.slice(0, 100)} ${errors.join('; ')}`);
  });

  await check('the embed snippet works from another directory', async () => {
    const p3 = await context.newPage();
    p3.on('pageerror', (e) => problems.push(`pageerror (embed): ${e}`));
    p3.on('console', (m) => { if (m.type() === 'error') problems.push(`console error (embed): ${m.text()}`); });
    await p3.goto(`http://127.0.0.1:${port}/examples/embed/index.html`);
    await p3.waitForFunction(() => document.querySelectorAll('iframe').length === 2, null, { timeout: TIMEOUT });
    // In document order: Figure 1 first, then Figure 3.
    const frames = [];
    for (const handle of await p3.$$('iframe')) {
      let f = await handle.contentFrame();
      for (let k = 0; k < 100 && !(f && f.url().includes('/www/index.html')); k++) { await p3.waitForTimeout(100); f = await handle.contentFrame(); }
      frames.push(f);
    }
    expect(frames.length === 2 && frames.every((f) => f && f.url().includes('/www/index.html#scene=')), 'checker frames did not load');
    const words = [];
    for (const f of frames) {
      await f.waitForFunction(() => Number(document.body.dataset.solveSeq ?? 0) > 0, null, { timeout: TIMEOUT });
      words.push((await f.textContent('#verdict-word')).trim());
      expect(await f.evaluate(() => document.body.dataset.embed === '1' && getComputedStyle(document.querySelector('.panel')).display === 'none'), 'editing chrome is shown');
    }
    expect(words.join() === 'infeasible,feasible', `embedded verdicts ${words}`);
    // Compact: the default height, or data-height, is kept (the frames used to grow to 1.2-1.3k
    // px), and the canvas, the verdict and the plots are all inside the frame.
    const heights = await p3.$$eval('iframe', (fs) => fs.map((f) => Math.round(f.getBoundingClientRect().height)));
    expect(heights.join() === '480,420', `embed heights ${heights}`);
    for (const f of frames) {
      const out = inView(await rects(f, ['#workspace', '#verdict-word', '#plot', '#play', '#time']));
      expect(out.length === 0, `in the embed, off the frame: ${out.join('; ')}`);
    }
    await p3.waitForTimeout(200);
    await shot('07-embed', p3, false);
    await p3.close();
  });

  await check('QE console: decides, shows the counterexample, underlines a parse error, explains unsupported', async () => {
    await page.click('#tab-qe');
    const decide = async (f) => {
      const t = Date.now();
      await page.fill('#qe-input', f);
      await page.click('#qe-run');
      await page.waitForFunction(() => document.querySelector('#qe-output').dataset.state !== 'busy');
      log(`qe ${f.slice(0, 40)}: ${Date.now() - t} ms`);
      return (await page.textContent('#qe-output')).trim();
    };
    let out = await decide('all t: 0 <= t <= 1 ==> t^2 - t + 1/4 >= 0');
    expect(/^true/.test(out) && /method/.test(out), `got ${out.slice(0, 120)}`);
    out = await decide('all t: 0 <= t <= 1 ==> t^2 - t + 1/4 > 0');
    expect(/^false/.test(out) && /t = 1\/2/.test(out), `got ${out.slice(0, 120)}`);
    out = await decide('ex x: x^2 = 2 and x > 0');
    expect(/^true/.test(out) && /root\(/.test(out), `got ${out.slice(0, 160)}`);
    await shot('08-qe-console');
    // Parameters: virtual substitution gives the condition on a, b, c and the witness terms.
    await page.check('#qe-answer');
    out = await decide('ex x: a*x^2 + b*x + c = 0');
    expect(/b\^2/.test(out) && /sqrt\(/.test(out) && /virtual substitution/.test(out), `got ${out.slice(0, 200)}`);
    await page.check('#qe-generic');
    out = await decide('ex x: a*x^2 + b*x + c = 0');
    expect(/a <> 0/.test(out) && !/a = 0/.test(out), `generic: got ${out.slice(0, 200)}`);
    await page.uncheck('#qe-generic');
    await page.uncheck('#qe-answer');
    await shot('08b-qe-parametric');
    // The optional "at values" field: the request's `at`, decided with an exact witness.
    await page.fill('#qe-at', 'a = 1, b = -3, c = 2');
    out = await decide('ex x: a*x^2 + b*x + c < 0');
    expect(/at a = 1, b = -3, c = 2: true, witness x = 3\/2/.test(out), `at: got ${out.slice(0, 300)}`);
    // Ctrl+Enter decides from the at values field too.
    await page.fill('#qe-input', 'ex x: a*x^2 + b*x + c = 0');
    await page.fill('#qe-at', 'a = 1, b = 0, c = 1');
    await page.focus('#qe-at');
    await page.keyboard.press('Control+Enter');
    await page.waitForFunction(() => /at a = 1, b = 0, c = 1: false/.test(document.querySelector('#qe-output').textContent), null, { timeout: TIMEOUT });
    await page.fill('#qe-at', 'a = zz');
    out = await decide('ex x: a*x + b = 0');
    expect(/a: "zz" is not a number/.test(out) && await page.isVisible('#qe-at-error'), `bad at: got ${out.slice(0, 160)}`);
    // The API's number grammar (issue 9): `.5` is refused at the field, as the solver refuses it.
    await page.fill('#qe-at', 'a = .5, b = 1');
    out = await decide('ex x: a*x + b = 0');
    expect(/a: "\.5" is not a number/.test(await page.textContent('#qe-at-error')) && await page.getAttribute('#qe-at', 'aria-invalid') === 'true', `.5: got ${out.slice(0, 160)}`);
    await page.fill('#qe-at', 'a = 0');
    out = await decide('ex x: a*x + b = 0');
    expect(/no value for the free variable b/.test(await page.textContent('#qe-at-error')), `missing at value: got ${out.slice(0, 160)}`);
    await page.fill('#qe-at', '');
    // Needs CAD: said so, the hint once, and no stale "this release decides closed formulas only".
    // (Once the CAD engine is in, `auto` answers it instead: then a result, not an error.)
    out = await decide('ex x: x^5 + a*x + 1 = 0');
    const cadAnswers = await page.getAttribute('#qe-output', 'data-state') === 'done';
    expect(cadAnswers ? /method/.test(out) : /^needs CAD/.test(out) && out.split('give values to some parameters').length === 2 && !/closed formulas in one variable/.test(out), `needs CAD: got ${out.slice(0, 400)}`);
    // With at values the instance is decided although the formula with parameters needs CAD
    // (issue 9): its answer is the headline, the parametric failure beside it.
    await page.fill('#qe-at', 'p = 0, q = 0, r = -1');
    out = await decide('all x: x^4 + p*x^2 + q*x + r >= 0');
    const head = await page.textContent('#qe-output .qe-result');
    if (cadAnswers) {
      // With CAD the formula with parameters is eliminated too; the instance's answer is a detail.
      expect(/at p = 0, q = 0, r = -1: false, counterexample x = 0/.test(out), `at with CAD: headline ${head}; got ${out.slice(0, 400)}`);
    } else {
      expect(head === 'false at p = 0, q = 0, r = -1' && await page.getAttribute('#qe-output', 'data-truth') === 'false' &&
        /counterexample x = 0/.test(out) && /the formula with parameters: needs CAD/.test(await page.textContent('#qe-output .qe-parametric')),
      `parametric_error: headline ${head}; got ${out.slice(0, 400)}`);
    }
    await shot('08c-qe-parametric-error');
    await page.fill('#qe-at', '');
    out = await decide('x +* 1 > 0');
    expect(/parse error/.test(out), `got ${out.slice(0, 120)}`);
    const caret = await page.textContent('#qe-caret');
    expect(/^x \+\* 1 > 0\n\s*\^+$/.test(caret), `caret ${JSON.stringify(caret)}`);
    // A long decision can be cancelled (the console had no Cancel), and the next one works.
    // qe's own default budget (5M steps) stops this within seconds; the Settings budget applies
    // to the console too, so a large one makes it a long job.
    const setBudget = (v) => page.evaluate((v) => {
      const b = document.querySelector('#budget');
      b.value = v;
      b.dispatchEvent(new Event('input', { bubbles: true }));
    }, v);
    await setBudget('2000000000');
    await page.fill('#qe-input', 'ex x: (x^7 - 2*x + 1)^200 - 1/3 = 0');
    await page.click('#qe-run');
    await page.waitForTimeout(300);
    expect(!(await page.isDisabled('#qe-cancel')), 'QE Cancel is disabled during a long decision');
    await page.click('#qe-cancel');
    await page.waitForFunction(() => document.querySelector('#qe-output .qe-result')?.textContent === 'cancelled', null, { timeout: 3000 });
    expect(/Press Decide/.test(await page.textContent('#qe-output')) && await page.isDisabled('#qe-cancel'), 'after the QE cancel');
    await setBudget('');
    out = await decide('ex x: x^2 = 2 and x > 0');
    expect(/^true/.test(out), `after a cancel: ${out.slice(0, 80)}`);
    await page.fill('#qe-at', 'a = 1');
    await page.click('#qe-form [data-form="10"]');
    await page.waitForFunction(() => /^ex /.test(document.querySelector('#qe-input').value) && /formula \(10\)/.test(document.querySelector('#qe-status').textContent));
    expect((await page.inputValue('#qe-at')) === '', 'at values left over for the closed paper formula');
    out = await decide(await page.inputValue('#qe-input'));
    log('paper formula (10):', out.slice(0, 120));
    expect(/not decided by this release|^true|^false|\S/.test(out), `got ${out.slice(0, 120)}`);
    await shot('09-qe-unsupported');
    await page.click('#tab-scene');
  });

  await check('CAD view: the unit disk is drawn cell by cell, hover names a cell and its exact sample; the scene\'s free space too', async () => {
    await page.click('#tab-qe');
    await page.fill('#qe-input', 'x^2 + y^2 < 1');
    await page.fill('#cad-window', '-2, 2, -2, 2');
    const drawn = async (button) => {
      await page.click(button);
      await page.waitForFunction(() => document.querySelector('#cad-box').dataset.state !== 'busy', null, { timeout: TIMEOUT });
      const state = await page.getAttribute('#cad-box', 'data-state');
      expect(state === 'done', `the CAD view ended ${state}: ${await page.textContent('#cad-status')}`);
      return Number(await page.getAttribute('#cad-canvas', 'data-cells'));
    };
    const cells = await drawn('#cad-draw');
    expect(cells >= 9, `only ${cells} cells drawn`);
    expect(/cells in 5 columns/.test(await page.textContent('#cad-status')), `status: ${await page.textContent('#cad-status')}`);
    expect(/order x, y/.test(await page.textContent('#cad-figures')), `figures: ${await page.textContent('#cad-figures')}`);
    // The centre of the canvas is the origin, inside the disk: cell (3, 3), true, sample x = 0.
    await page.locator('#cad-canvas').scrollIntoViewIfNeeded();
    const box = await page.$eval('#cad-canvas', (c) => { const r = c.getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; });
    await page.mouse.move(box.x + 3, box.y + 3);
    await page.waitForFunction(() => /\(\d+, \d+\)/.test(document.querySelector('#cad-readout').textContent), null, { timeout: 3000 });
    const readout = await page.textContent('#cad-readout');
    expect(/^cell \(3, 3\): a region \(sector over a sector\), true; sample x = /.test(readout), `hover: ${readout}`);
    await shot('08d-cad-view-disk');
    // The arrow keys step to the cell above (the upper half circle, a section).
    await page.focus('#cad-canvas');
    // Focusing may scroll, and Chromium then sends the pointer's cell a move of its own: point at
    // the centre again (where the canvas is now) so the keys start from cell (3, 3) whatever the
    // scroll did.
    const again = await page.$eval('#cad-canvas', (c) => { const r = c.getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; });
    await page.mouse.move(again.x + 3, again.y + 3);
    await page.waitForFunction(() => /^cell \(3, 3\)/.test(document.querySelector('#cad-readout').textContent), null, { timeout: 3000 });
    await page.keyboard.press('ArrowUp');
    expect(/^cell \(3, 4\): a curve/.test(await page.textContent('#cad-readout')), `ArrowUp: ${await page.textContent('#cad-readout')}`);
    // Hide and show again.
    await page.uncheck('#cad-show');
    expect(await page.isHidden('#cad-canvas'), 'the toggle does not hide the view');
    await page.check('#cad-show');
    // A bad window is named at the field before anything is sent.
    await page.fill('#cad-window', '2, -2, -2, 2');
    await page.click('#cad-draw');
    expect(/x_min \(2\) is not below x_max/.test(await page.textContent('#cad-window-error')) && await page.getAttribute('#cad-window', 'aria-invalid') === 'true', 'bad window');
    // The console's method CAD with an order: the figures per level are listed; a bad order is
    // marked at its field with the solver's words.
    await page.selectOption('#qe-method', 'cad');
    await page.fill('#qe-order', 'x, y');
    await page.fill('#qe-input', 'ex y: x^2 + y^2 < 1');
    await page.click('#qe-run');
    await page.waitForFunction(() => document.querySelector('#qe-output').dataset.state !== 'busy', null, { timeout: TIMEOUT });
    let qeOut = await page.textContent('#qe-output');
    expect(/x\^2 - 1 < 0/.test(qeOut) && /CAD: order x, y \(lowest level first\) · cells per level \d+, \d+/.test(qeOut), `method CAD: ${qeOut.slice(0, 300)}`);
    await page.fill('#qe-order', 'x, z');
    await page.click('#qe-run');
    await page.waitForFunction(() => document.querySelector('#qe-output').dataset.state !== 'busy', null, { timeout: TIMEOUT });
    expect(/order\[1\]: `z` does not occur in the formula/.test(await page.textContent('#qe-order-error')) && await page.getAttribute('#qe-order', 'aria-invalid') === 'true',
      `order error: ${await page.textContent('#qe-order-error')}`);
    await page.fill('#qe-order', '');
    await page.selectOption('#qe-method', 'auto');
    // The free space of Figure 1 (the quadrant without the disk).
    await page.click('#tab-scene');
    await loadExample('figure1-direct');
    await page.click('#tab-qe');
    const free = await drawn('#cad-scene');
    expect(free >= 9 && /not \(\(x-2\)\^2 \+ \(y-2\)\^2 <= 1\)/.test(await page.textContent('#cad-what')), `free space: ${free} cells, ${await page.textContent('#cad-what')}`);
    await shot('08e-cad-view-free-space');
    await page.click('#tab-scene');
  });

  await check('keyboard: select a point, add, move and delete waypoints from the canvas', async () => {
    await loadExample('worked-example');
    const n = () => page.locator('#points > li').count();
    // Reach the canvas with Tab: its focus ring must be drawn inside the clipping box.
    await page.focus('#fit');
    await page.keyboard.press('Tab');
    const ring = await page.evaluate(() => { const c = document.activeElement; const s = getComputedStyle(c); return { id: c.id, visible: c.matches(':focus-visible'), style: s.outlineStyle, offset: parseFloat(s.outlineOffset), width: parseFloat(s.outlineWidth) }; });
    expect(ring.id === 'workspace' && ring.visible && ring.style === 'solid' && ring.offset + ring.width <= 0, `canvas focus ring ${JSON.stringify(ring)}`);
    await page.focus('#workspace');
    await page.keyboard.press('n');
    await page.keyboard.press('n');
    expect((await page.getAttribute('#points > li:nth-child(2)', 'aria-current')) === 'true', 'n did not select waypoint 1');
    await page.keyboard.press('a');
    expect(await n() === 5, 'a did not add a waypoint');
    await page.keyboard.press('Shift+ArrowRight');
    await page.keyboard.press('Delete');
    expect(await n() === 4, 'Delete did not remove it');
    const focused = await page.evaluate(() => document.activeElement.id);
    expect(focused === 'workspace', `focus moved to ${focused}`);
    await page.keyboard.press('Control+Enter');
    await page.waitForFunction(() => document.querySelector('#verdict-word').textContent === 'feasible');
    // Reorder with the list's buttons: waypoint 1 after waypoint 2.
    await page.click('#points > li:nth-child(2) button[aria-label="move waypoint 1 later"]');
    const order = await page.evaluate(() => [...document.querySelectorAll('#points > li input[data-axis="0"]')].map((i) => i.value).join(' '));
    expect(order === '1 19/12 3/2 3/2', `order after moving: ${order}`);
    const focusedAfter = await page.evaluate(() => document.activeElement.getAttribute('aria-label'));
    expect(focusedAfter === 'move waypoint 2 earlier', `focus after reordering: ${focusedAfter}`);
  });

  await check('scene editing: each obstacle kind moves and resizes on the canvas with exact formulas; undo and redo; New scene', async () => {
    const scene = { version: 1, dimension: 2, start: { position: ['0', '0'] }, goal: { position: ['12', '0'] }, obstacles: [
      { name: 'disk', region: '(x-2)^2 + (y-2)^2 <= 1' }, { name: 'box', region: '4 <= x <= 5 and 0 <= y <= 1' },
      { name: 'ellipse', region: '1/4*(x - 7)^2 + (y - 1)^2 <= 1/4' }, { name: 'wall', region: 'y - 3 >= 0' },
      { name: 'triangle', region: 'y - 4 >= 0 and -2*x - y + 24 >= 0 and 2*x - y - 12 >= 0' }, { name: 'blob', region: 'x^4 + (y - 4)^4 <= 1/16' }] };
    const n0 = await seq();
    await page.setInputFiles('#import-file', { name: 'kinds.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scene)) });
    await afterSolve(n0);
    await page.selectOption('#snap', '1/4');
    const region = (i) => page.inputValue(`#obstacles > li:nth-child(${i + 1}) .region`);
    const handle = async (id) => (await page.evaluate(() => window.qeplanPage.handles())).find((h) => h.id === id)?.at;
    // [obstacle, a point inside it, the body's drag, the handle, where it goes, formula after the move, after the resize]
    const CASES = [
      [0, [2, 2], [1 / 2, 0], 'radius', [4, 2], '(x - 5/2)^2 + (y - 2)^2 <= 1', '(x - 5/2)^2 + (y - 2)^2 <= 9/4'],
      [1, [4.5, 0.5], [0, 1 / 2], 'corner11', [6, 2], '4 <= x <= 5 and 1/2 <= y <= 3/2', '4 <= x <= 6 and 1/2 <= y <= 2'],
      [2, [7, 1], [1 / 2, 0], 'rx', [19 / 2, 1], '1/4*(x - 15/2)^2 + (y - 1)^2 <= 1/4', '1/4*(x - 15/2)^2 + 4*(y - 1)^2 <= 1'],
      [4, [9, 4.5], [1 / 2, 0], 'v2', [19 / 2, 7], 'y - 4 >= 0 and -2*x - y + 25 >= 0 and 2*x - y - 13 >= 0', 'y - 4 >= 0 and -6*x - 2*y + 71 >= 0 and 6*x - 2*y - 43 >= 0'],
      [5, [0, 4], [1 / 2, 0], null, null, '(x - 1/2)^4 + (y - 4)^4 <= 1/16', null],
    ];
    for (const [i, inside, [dx, dy], id, to, moved, resized] of CASES) {
      await dragWorld(inside, [inside[0] + dx, inside[1] + dy], 6);
      expect((await page.evaluate(() => window.qeplanPage.selectedObstacle())) === i, `obstacle ${i} not selected`);
      expect((await page.getAttribute(`#obstacles > li:nth-child(${i + 1})`, 'aria-current')) === 'true', `obstacle ${i}'s row not marked`);
      expect((await region(i)) === moved, `obstacle ${i} moved: ${await region(i)}`);
      if (!id) continue;
      await dragWorld(await handle(id), to, 6);
      expect((await region(i)) === resized, `obstacle ${i} resized: ${await region(i)}`);
    }
    // The half-plane: picked near its line, moved, then one end of its line dragged (exact either way).
    await dragWorld([10, 3], [10, 3.5], 6);
    expect((await region(3)) === '2*y - 7 >= 0', `the half-plane moved: ${await region(3)}`);
    const [px, py] = await handle('p');
    await dragWorld(await handle('q'), [px + 2, py + 1], 6);
    const wall = await region(3);
    expect(/^-?x? ?[-+]? ?\d*\*?y? ?[-+]? ?\d* >= 0$/.test(wall) && wall !== '2*y - 7 >= 0', `the half-plane's line end: ${wall}`);
    // Shift+arrows move the selected obstacle by one snap step (the keyboard path).
    await page.focus('#workspace');
    await page.keyboard.press('Escape');
    await page.keyboard.press('o');
    await page.keyboard.press('Shift+ArrowLeft');
    expect((await region(0)) === '(x - 9/4)^2 + (y - 2)^2 <= 9/4', `Shift+Left on the disk: ${await region(0)}`);
    await shot('11-obstacle-handles', page, false);
    // Undo and redo, by keys and buttons.
    await page.keyboard.press('Control+z');
    expect((await region(0)) === '(x - 5/2)^2 + (y - 2)^2 <= 9/4', `undo: ${await region(0)}`);
    for (let k = 0; k < 10; k++) await page.click('#undo'); // back over the other eleven edits but the disk's move
    expect((await region(0)) === '(x - 5/2)^2 + (y - 2)^2 <= 1', `undo x11: ${await region(0)}`);
    await page.focus('#workspace');
    await page.keyboard.press('Control+y');
    expect((await region(0)) === '(x - 5/2)^2 + (y - 2)^2 <= 9/4', `redo: ${await region(0)}`);
    await page.keyboard.press('Control+Shift+z');
    expect((await region(1)) === '4 <= x <= 5 and 1/2 <= y <= 3/2', `redo again: ${await region(1)}`);
    // New scene: start and goal only; undo brings the scene back.
    await page.click('#new-scene');
    expect(await page.locator('#points > li').count() === 2 && await page.locator('#obstacles > li').count() === 0, 'New scene left points or obstacles');
    await page.click('#undo');
    expect(await page.locator('#obstacles > li').count() === 6, 'undo after New scene');
    await page.click('#redo');
    expect(await page.locator('#obstacles > li').count() === 0 && !(await page.isDisabled('#undo')) && await page.isDisabled('#redo'), 'redo after New scene');
  });

  await check('a waypoint velocity is edited in the list, drawn as an arrow, kept by the exported file and a share link', async () => {
    await loadExample('figure3-waypoint');
    const vx = '#points > li:nth-child(2) input[data-deriv="velocity"][data-axis2="0"]';
    const n = await seq();
    await page.fill(vx, '1/2');
    await afterSolve(n);
    await page.waitForTimeout(100);
    expect((await page.evaluate(() => window.qeplanPage.stats().arrows)) === 1, 'no velocity arrow on the canvas');
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export')]);
    const file = JSON.parse(readFileSync(await dl.path(), 'utf8'));
    expect(JSON.stringify(file.waypoints[0].velocity) === '["1/2","0"]', `exported velocity ${JSON.stringify(file.waypoints[0])}`);
    await page.click('#share');
    const p2 = await context.newPage();
    p2.on('pageerror', (e) => problems.push(`pageerror (velocity link): ${e}`));
    await p2.goto(page.url());
    await afterSolve(0, p2);
    const back = await p2.inputValue(vx);
    const vy = await p2.inputValue(vx.replace('axis2="0"', 'axis2="1"'));
    await p2.close();
    expect(back === '1/2' && vy === '0', `velocity after the link: ${back}, ${vy}`);
  });

  await check('plots: the hover read-out gives exact x, v, a at an exact time, as the table\'s coefficients do; the animation time is marked', async () => {
    await loadExample('worked-example');
    const box = await page.$eval('#plot', (c) => { const r = c.getBoundingClientRect(); return [r.left, r.top, r.width]; });
    let compared = 0;
    for (const f of [0.3, 0.75]) {
      await page.mouse.move(box[0] + 46 + f * (box[2] - 56), box[1] + 40);
      const text = await page.textContent('#plot-readout');
      const m = /^t = (\S+)(?: [=≈] \S+)? \(segment (\d+), local time (\S+)/.exec(text);
      expect(m, `read-out ${text}`);
      const seg = Number(m[2]);
      const coeff = await page.$eval(`#segments tbody tr:nth-child(${seg}) pre`, (pre) => pre.textContent);
      const t0 = (await page.$$eval('#segments tbody tr', (rows) => rows.map((r) => r.children[4].querySelector('.exact').textContent.replace('−', '-')))).slice(0, seg - 1);
      const local = sub(parseRat(m[1]), t0.reduce((acc, d) => ({ n: acc.n * parseRat(d).d + parseRat(d).n * acc.d, d: acc.d * parseRat(d).d }), parseRat('0')));
      expect(toText(parseRat(m[3])) === toText(parseRat(`${local.n}/${local.d}`)), `local time ${m[3]} vs ${local.n}/${local.d}`);
      for (const [axis, name] of [['x', 'x'], ['y', 'y']]) {
        const cs = /position (\w): \[(.*)\]/g;
        let c;
        while ((c = cs.exec(coeff))) {
          if (c[1] !== axis) continue;
          const poly = c[2].split(', ').map(parseRat);
          const want = [evalExact(poly, parseRat(m[3])), evalExact(derivativeExact(poly), parseRat(m[3])), evalExact(derivativeExact(derivativeExact(poly)), parseRat(m[3]))].map(toText);
          const got = ['', 'v', 'a'].map((p) => new RegExp(`(?:^| )${p}${name} = (\\S+?)[, ]`).exec(`${text} `)?.[1]);
          expect(got.join() === want.join(), `at t = ${m[1]}: ${name} ${got} vs the table's ${want}`);
          compared++;
        }
      }
    }
    expect(compared === 4, `compared ${compared} axes with the table`);
    await page.mouse.move(box[0] + 46 + 0.3 * (box[2] - 56), box[1] + 40);
    await shot('12-plot-hover', page, false);
    // Keyboard: the focused plot moves its read-out with the arrows.
    await page.focus('#plot');
    await page.keyboard.press('End');
    expect(/^t = 11\.6|^t = 58\/5/.test(await page.textContent('#plot-readout')) || /segment 3/.test(await page.textContent('#plot-readout')), `End: ${await page.textContent('#plot-readout')}`);
    await page.mouse.move(0, 0);
  });

  await check('explanations in a student\'s notation: numbered from 1, the root in s with its interval, one time base, long formulas folded', async () => {
    const v = await loadExample('tangent-closed');
    expect(/^Segment 1 /.test(v.reason) && /s = t\/T = the root of 6\*s\^4 - 8\*s\^3 \+ 1 = 0 with s in \(0\.\d+, 0\.\d+\), s ≈ 0\.61427/.test(v.reason) && !/root\(|\bx\^/.test(v.reason), `reason ${v.reason}`);
    const issues = await page.textContent('#violations');
    expect(/obstacle 1 "closed disk/.test(issues) && !/at t ≈/.test(issues), `issue lines mix time bases: ${issues}`);
    await shot('13-explanation', page, false);
    // A point inside an obstacle with a long formula: the formula is folded behind "show formula".
    const scene = { version: 1, dimension: 2, start: { position: ['0', '0'] }, goal: { position: ['3', '1'] }, obstacles: [
      { name: 'L wall', region: '(-x + 4 >= 0 and 3*x - 2*y - 4 >= 0 and x + 2*y - 4 >= 0) or (y + 1 >= 0 and -2*x - y + 6 >= 0 and 2*x - y - 2 >= 0)' }] };
    const n = await seq();
    await page.setInputFiles('#import-file', { name: 'inside.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(scene)) });
    await afterSolve(n);
    const fold = await page.$eval('#verdict-reason', (r) => ({ text: r.textContent, folded: r.querySelector('details.fold:not([open]) summary')?.textContent, code: r.querySelector('details.fold code')?.checkVisibility() }));
    expect(fold.folded === 'show formula' && fold.code === false && /obstacle 1 "L wall"/.test(fold.text), `fold ${JSON.stringify(fold)}`);
    await page.click('#verdict-reason details.fold summary');
    expect(await page.$eval('#verdict-reason details.fold code', (c) => c.checkVisibility()), 'show formula does not open');
  });

  await check('sliders: a disk\'s radius and a waypoint coordinate bound to sliders move exactly and re-solve', async () => {
    await loadExample('figure3-waypoint');
    await page.click('#sliders-box > summary');
    await page.selectOption('#param-pick', { label: 'obstacle 1 "disk" radius' });
    await page.click('#add-slider');
    const n = await seq();
    await page.keyboard.press('ArrowRight'); // the new slider has the focus
    await afterSolve(n);
    const region = await page.inputValue('#obstacles > li:nth-child(1) .region');
    const out = await page.textContent('#sliders li:nth-child(1) output');
    expect(region === '(x - 2)^2 + (y - 2)^2 <= 25/16' && out === '= 5/4 (1.25)', `radius slider: ${region}, ${out}`);
    await page.selectOption('#param-pick', { label: 'waypoint 1 x' });
    await page.click('#add-slider');
    await page.keyboard.press('ArrowLeft');
    await page.waitForFunction(() => document.querySelector('#points > li:nth-child(2) input[data-axis="0"]').value === '3');
    await page.waitForFunction(() => document.querySelector('#status').dataset.busy !== '1');
    const v = await verdict();
    log('with radius 5/4 and the waypoint at x = 3:', v.word);
    expect(['feasible', 'infeasible'].includes(v.word), `after the sliders: ${v.word} ${v.reason}`);
    await shot('14-sliders', page, false);
    await page.click('#undo');
    expect((await page.inputValue('#points > li:nth-child(2) input[data-axis="0"]')) === '51/16', 'undo after a slider');
    expect((await page.textContent('#sliders li:nth-child(2) output')) === '= 51/16 (3.1875)', 'the slider does not follow the undo');
  });

  // Curved families (issue 12): tests/e2e/curved.mjs.
  await curvedChecks({ page, root, check, expect, loadExample, seq, afterSolve, verdict, shot, log });

  await check('readable at 360 px: no horizontal scrolling', async () => {
    await page.setViewportSize({ width: 360, height: 780 });
    await loadExample('figure1-direct');
    await page.waitForTimeout(150);
    const w = await page.evaluate(() => document.documentElement.scrollWidth);
    expect(w <= 362, `page is ${w} px wide at 360`);
    // The table scrolls sideways inside its box at this width: keyboard users must reach it.
    const wrap = await page.$eval('.table-wrap', (e) => ({ scrolls: e.scrollWidth > e.clientWidth, tab: e.tabIndex, label: e.getAttribute('aria-label') }));
    expect(!wrap.scrolls || (wrap.tab === 0 && wrap.label), `the sideways-scrolling table is not focusable: ${JSON.stringify(wrap)}`);
    const chip = await page.evaluate(() => { const c = document.querySelector('#verdict-chip'); return { text: c.textContent, bottom: c.getBoundingClientRect().bottom, h: innerHeight }; });
    expect(chip.text === 'infeasible' && chip.bottom <= chip.h, `at 360 px the verdict is not on the first screen: ${JSON.stringify(chip)}`);
    await shot('10-figure1-360px');
    await page.setViewportSize({ width: 1280, height: 900 });
  });

  expect(problems.length === 0, 'problems');
} catch (err) {
  if (err && err.message !== 'problems') {
    failed++;
    log('FAIL (setup):', err && err.stack ? err.stack : err);
  }
} finally {
  if (browser) await browser.close().catch(() => {});
  stopServer();
  clearTimeout(watchdog);
}

if (problems.length) {
  failed++;
  log(`FAIL ${problems.length} page problem(s):`);
  for (const p of problems) log('  ', p);
  if (serverLog) log('server log tail:\n' + serverLog);
}
console.log(`e2e: ${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
