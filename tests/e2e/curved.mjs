// End-to-end checks of the page's curved families (issue 12), run by smoke.mjs (which owns the
// browser, the server and the bounded waits):
// - curved examples draw as curves (degree 6 positions), with the certificate in words;
// - an infeasible family's time set is in words and marked on the plots;
// - the family settings explain themselves; `continuity` is sent only when set, and planned;
// - a family no finite time set rules out, proved infeasible by the whole-segment sentence;
// - every curved example of the menu, picked in turn: feasible or infeasible as its name says
//   (never unknown), an infeasible one with its certificate in words;
// - the parameter region panel against the hand-built fixture (tests/js/fixtures/), served
//   through a worker that adds it to the real solver's reply;
// - the same panel with the real solver: Figure 1, input degree 2, free a(0), whose two-parameter
//   set the planner leaves null today (its CAD runs out of the plan's share): the labelled
//   approximation is shaded, and the clicks are decided by the solver; and a one-parameter
//   family (1-D overshoot) whose exact set the planner computes, shaded exactly, where a click
//   anywhere over the strip (and Enter) re-plans with that member, certified.
import { readFileSync } from 'node:fs';
import { encodeFragment } from '../../www/js/state.js';

const fixture = (root, name) => JSON.parse(readFileSync(`${root}/tests/js/fixtures/${name}.json`, 'utf8'));

/**
 * The worker source with `plan` wrapped: a Figure 1 degree-2 request gets the fixture's
 * parameter_region; a request with family_parameters is answered as the interface says (the
 * real plan without the field, the chosen member as the witness when the fixture's formula
 * holds there, else the fixture's "chosen member fails" reply with the chosen values).
 */
export function fixtureWorker(root) {
  const src = readFileSync(`${root}/www/js/worker.js`, 'utf8');
  const region = fixture(root, 'figure1-parameter-region').reply.segments[0].parameter_region;
  const fails = fixture(root, 'figure1-chosen-member-fails').reply;
  const line = fixture(root, 'one-variable-region').parameter_region;
  const wrapped = src.replace('const handlers = { qe, roots, plan,', 'const handlers = { qe, roots, plan: fixturePlan,');
  if (wrapped === src) throw new Error('worker.js changed: the fixture worker cannot wrap plan');
  return `${wrapped}
import { compileRegion } from './region.js';
const REGION = ${JSON.stringify(region)};
const FAILS = ${JSON.stringify(fails)};
const LINE = ${JSON.stringify(line)};
const figure1 = (p) => p && p.input_degree === 2 && p.initial_acceleration === 'free' && !p.waypoints && p.start?.position?.join() === '1,1' && p.goal?.position?.join() === '4,4';
function fixturePlan(request) {
  const { family_parameters: chosen, ...problem } = request.problem ?? {};
  const reply = plan({ ...request, problem });
  // The narrow passage gets the one-variable fixture (the panel's line view).
  if (/upper disk/.test(JSON.stringify(problem.obstacles ?? ''))) { reply.segments[0].parameter_region = chosen ? { ...LINE, witness: chosen[0].values } : LINE; return reply; }
  if (!figure1(problem)) return reply;
  // An obstacle named "... (no exact set)": the region as a planner sends it when its QE ran out (formula null).
  if (!chosen && /no exact set/.test(problem.obstacles?.[0]?.name ?? '')) { reply.segments[0].parameter_region = { ...REGION, formula: null, method: null, reason: 'not computed: the fixture leaves it out' }; return reply; }
  if (!chosen) { reply.segments[0].parameter_region = REGION; return reply; }
  const values = chosen[0].values;
  const num = (t) => { const [n, d] = String(t).split('/'); return Number(n) / Number(d ?? 1); };
  const inside = compileRegion(REGION.formula, ['p', 'q']).test({ p: num(values[0]), q: num(values[1]) });
  if (inside) { reply.segments[0].parameter_region = { ...REGION, witness: values }; return reply; }
  const out = JSON.parse(JSON.stringify(FAILS).replaceAll('(p, q) = (0, 0)', '(p, q) = (' + values.join(', ') + ')'));
  out.segments[0].parameter_region.witness = values;
  return out;
}
`;
}

export async function curvedChecks({ page, root, check, expect, loadExample, seq, afterSolve, verdict, shot, log }) {
  // Every solve asked for has finished (a second one may wait behind the first).
  const settle = () => page.waitForFunction(() => document.getElementById('cancel').disabled && document.querySelector('#verdict-word').textContent !== 'solving…');

  await check('curved: input degree 4 (a path of degree 6) is drawn as a curve and animated; the certificate says so in words', async () => {
    const v = await loadExample('curved-figure1-degree4-free');
    expect(v.word === 'feasible', `verdict ${v.word}`);
    const cert = await page.textContent('#verdict-certificate');
    expect(/Segment 1: a certified curved path was found \(\d+ candidates? of the numerical search certified exactly, then checked exactly for all times\)\. Witness input: u_x\(t\) = .* t\^4, u_y\(t\) = .* t\^4\./.test(cert), `certificate ${cert}`);
    // Halfway along, the robot is far from the straight chord (which crosses the disk), and the canvas shows the path there.
    const mid = await page.evaluate(() => { const a = window.qeplanPage.trajectoryAt(0); return window.qeplanPage.trajectoryAt(a.total / 2); });
    const off = Math.abs(mid.pos[0] - mid.pos[1]) / Math.SQRT2; // distance from the chord y = x
    expect(off > 0.9, `the midpoint ${mid.pos} is only ${off} from the chord`);
    const green = await page.evaluate(([x, y]) => {
      const c = document.getElementById('workspace'), r = c.getBoundingClientRect(), [sx, sy] = window.qeplanPage.toScreen(x, y);
      const k = c.width / r.width, d = c.getContext('2d').getImageData(Math.round((sx - r.left) * k) - 3, Math.round((sy - r.top) * k) - 3, 7, 7).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1f) < 40 && Math.abs(d[i + 1] - 0x7a) < 40 && Math.abs(d[i + 2] - 0x3a) < 40) n++;
      return n;
    }, mid.pos);
    expect(green > 0, 'no path pixels at the trajectory\'s midpoint on the canvas');
    await page.click('#play');
    await page.waitForFunction(() => !/t = 0$/.test(document.querySelector('#time-out').textContent), null, { timeout: 5000 });
    await page.click('#play');
    await shot('curved-01-degree4');
  });

  await check('curved: an infeasible family gives its time set in words, marked on the plots', async () => {
    const v = await loadExample('curved-corridor-infeasible');
    expect(v.word === 'infeasible', `verdict ${v.word}`);
    const cert = await page.textContent('#verdict-certificate');
    expect(/no path of this family exists\. Certificate: the time set S = \{1\/4, 1\/3, 1\/2, 3\/4\} \(fractions s = t\/T of the segment, marked on the plots\): every path of the family meets obstacle "disk blocking the corridor" or leaves the workspace at some time in S/.test(cert), `certificate ${cert}`);
    expect(await page.getAttribute('#plot', 'data-marks') === '4', `plot marks ${await page.getAttribute('#plot', 'data-marks')}`);
    await shot('curved-02-corridor');
  });

  await check('curved: a family ruled out beside a planned segment: its time set on a line under the plots', async () => {
    const problem = JSON.parse(readFileSync(`${root}/examples/scenes/curved-corridor-infeasible.json`, 'utf8'));
    problem.waypoints = [{ position: ['5/4', '5/4'] }];
    const base = page.url().split('#')[0];
    await page.goto(`${base}${encodeFragment(problem)}`);
    try {
      await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.solveSeq ?? 0) >= 1, null, { timeout: 20_000 });
      await settle();
      const v = await verdict();
      expect(v.word === 'infeasible', `verdict ${v.word}`);
      const cert = await page.textContent('#verdict-certificate');
      expect(/^Segment 2: no path of this family exists\. Certificate: the time set S = \{1\/4, 1\/3, 1\/2, 3\/4\}/.test(cert), `certificate ${cert}`);
      expect(await page.getAttribute('#plot', 'data-marks') === '4', 'the time set is not under the plots');
      await page.evaluate(() => document.getElementById('plots-box').scrollIntoView());
      await shot('curved-07-time-set-beside-a-segment', page, false);
    } finally {
      await page.goto(base);
      await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.solveSeq ?? 0) >= 1, null, { timeout: 20_000 });
    }
  });

  await check('curved: a family no finite time set rules out is infeasible by the whole-segment sentence, in words, with no time marks', async () => {
    const v = await loadExample('curved-figure1-goal-velocity-infeasible');
    expect(v.word === 'infeasible', `verdict ${v.word} ${v.reason.slice(0, 200)}`);
    const cert = await page.textContent('#verdict-certificate');
    // The sentence may be split into parts that share no parameter, each its own CAD.
    expect(/Segment 1: no path of this family exists, whatever its duration\. Certificate: the sentence over every time of the segment \(not a finite time set\), decided exactly by (\d+ independent parts [^:]*: )?cylindrical algebraic decomposition/.test(cert), `certificate ${cert}`);
    expect(await page.getAttribute('#plot', 'data-marks') === '0', `plot marks ${await page.getAttribute('#plot', 'data-marks')}`);
    await shot('curved-11-whole-segment');
  });

  await check('curved settings: input degree 2, 3, 4 and a(0) zero / free are explained; continuity is sent only when set', async () => {
    await loadExample('curved-figure1-degree2-free');
    await page.evaluate(() => { for (const d of document.querySelectorAll('.panel details')) if (/Settings/.test(d.querySelector('summary').textContent)) d.open = true; });
    const explain = () => page.textContent('#family-explain');
    expect(/Input degree 2: on each segment and axis u\(t\) = a0 \+ a1 t \+ a2 t\^2, so a position coordinate is a polynomial of degree 4/.test(await explain()), await explain());
    expect(/Initial acceleration free: a0 is an unknown too/.test(await explain()), await explain());
    expect(/Per segment and axis 1 coefficient is left free .* \(2 in all\)/.test(await explain()), await explain());
    for (const [deg, free] of [['3', '1'], ['4', '2']]) {
      const n = await seq();
      await page.selectOption('#initial-acceleration', 'zero');
      await page.selectOption('#input-degree', deg);
      await afterSolve(n);
      await settle();
      expect(new RegExp(`Input degree ${deg}: .* degree ${Number(deg) + 2} in time`).test(await explain()), await explain());
      expect(new RegExp(`Per segment and axis ${free} coefficients? (is|are) left free`).test(await explain()), await explain());
      const w = await verdict();
      expect(w.word === 'feasible', `degree ${deg}, a(0) = 0: ${w.word} ${w.reason.slice(0, 200)}`);
    }
    await page.selectOption('#input-degree', '2');
    await page.selectOption('#initial-acceleration', 'zero');
    expect(/one path per duration \(the straight line when the segment starts and ends at rest\)/.test(await explain()), await explain());
    // The exported problem has no continuity until it is set; then the solver gets it and plans it.
    const exported = async () => {
      const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#export')]);
      return JSON.parse(readFileSync(await dl.path(), 'utf8'));
    };
    expect(!('continuity' in await exported()), 'continuity sent before it was set');
    const n = await seq();
    await page.selectOption('#continuity', 'velocity');
    await afterSolve(n);
    await settle();
    expect((await exported()).continuity === 'velocity', 'continuity not in the problem');
    expect(/Continuity velocity: a waypoint.s velocity left empty \("free" in the points list\) is an unknown shared/.test(await explain()), await explain());
    const w = await verdict();
    log('continuity velocity:', w.word, '|', w.reason.slice(0, 160));
    expect(w.kind !== 'error' && ['feasible', 'infeasible', 'unknown'].includes(w.word), `continuity velocity: ${w.word} ${w.reason.slice(0, 200)}`);
    expect(await page.getAttribute('#continuity', 'aria-invalid') !== 'true', 'the continuity field is marked as refused');
    // A waypoint's velocity left empty is free under continuity velocity: shown so, left out of the file.
    let k = await seq();
    await page.click('#add-point');
    await afterSolve(k);
    await settle();
    const free = await page.getAttribute('#points > li:nth-child(2) input[data-deriv="velocity"]', 'placeholder');
    expect(free === 'free', `the waypoint's velocity placeholder is ${free}`);
    expect(!('velocity' in (await exported()).waypoints[0]), 'a free waypoint velocity was written to the file');
    expect(/left empty on every axis \("free"\) is chosen by the planner/.test(await page.textContent('#points-hint')), 'the points list does not say what free means');
    k = await seq();
    await page.fill('#points > li:nth-child(2) input[data-deriv="velocity"][data-axis2="0"]', '0');
    await afterSolve(k);
    await settle();
    expect(JSON.stringify((await exported()).waypoints[0].velocity) === '["0","0"]', 'a typed 0 was dropped (it would become free)');
    k = await seq();
    await page.click('#points > li:nth-child(2) button[aria-label="delete waypoint 1"]');
    await afterSolve(k);
    await settle();
    const m = await seq();
    await page.selectOption('#continuity', '');
    await afterSolve(m);
    expect(!('continuity' in await exported()), 'continuity kept after the default was chosen again');
  });

  await check('curved: a boundary velocity that is not a number is named in words and marked; a good one clears it', async () => {
    await loadExample('curved-goal-velocity');
    const field = page.locator('#points li').last().locator('input[data-deriv="velocity"]').first();
    await field.fill('fast');
    const text = await page.textContent('#points-error');
    expect(/goal velocity x: "fast" is not an exact number \(write 3, 0\.75 or 19\/12\); the last valid value .* is used/.test(text), text);
    expect(await field.getAttribute('aria-invalid') === 'true', 'not marked');
    const n = await seq();
    await field.fill('0');
    await afterSolve(n);
    await settle();
    expect(await page.isHidden('#points-error'), 'the message stays after a good value');
  });

  // The panel's checks, with the fixture worker or the real solver (exact: whether the exact set is shaded).
  async function panelCheck(label, exact = true) {
    await loadExample('curved-figure1-degree2-free');
    await settle();
    const v = await verdict();
    expect(v.word === 'feasible', `verdict ${v.word}`);
    await page.waitForSelector('#family-box:not([hidden])', { timeout: 5000 });
    // The verdict says where the panel is (under the plots) and its button brings it into view, focused.
    await page.click('#verdict-certificate .family-link button');
    expect(await page.evaluate(() => document.activeElement?.id) === 'family-canvas', 'the panel\'s canvas is not focused');
    expect(await page.isDisabled('#family-reset'), '"back to the planner\'s choice" is enabled with nothing chosen');
    const shaded = Number(await page.getAttribute('#family-canvas', 'data-shaded'));
    expect(shaded > 0, 'nothing shaded');
    if (exact) expect(await page.getAttribute('#family-canvas', 'data-approx') === '0', 'only the approximation is shaded: the exact set was not computed');
    else expect(await page.getAttribute('#family-canvas', 'data-approx') === '1', 'the region has no formula, yet the shading is not marked as the approximation');
    const axes = await page.textContent('#family-axes');
    expect(/^p adds p·\(.*\) to the input of x/.test(axes) && /q adds q·\(.*\) to the input of y/.test(axes), `axes ${axes}`);
    await shot(`curved-03-region-${label}`, page, false);
    const at = await page.evaluate(() => window.qeplanPage.familyPixel());
    expect(at, 'no witness mark');
    // Pointing at the region previews that member's path on the scene's canvas (dashed, floats), from the start.
    await page.mouse.move(at[0], at[1]);
    const pre = await page.evaluate(() => window.qeplanPage.familyPreview());
    await shot(`curved-03b-preview-${label}`, page, false);
    expect(pre && pre.T === 1 && pre.start[0] === 1 && pre.start[1] === 1 && pre.ok === true, `preview ${JSON.stringify(pre)}`);
    // A click at the witness: the simplest rationals within that pixel, planned and certified.
    let n = await seq();
    await page.mouse.click(at[0], at[1]);
    await afterSolve(n);
    await settle();
    const choice = await page.evaluate(() => window.qeplanPage.familyChoice());
    expect(choice && choice.segment === 0 && choice.values.length === 2, `choice ${JSON.stringify(choice)}`);
    let w = await verdict();
    expect(w.word === 'feasible', `the member at the witness: ${w.word} ${w.reason.slice(0, 200)}`);
    const status = await page.textContent('#family-status');
    expect(new RegExp(`The chosen member \\(p, q\\) = \\(${choice.values.join(', ').replace(/[/]/g, '\\/')}\\) gives a certified path`).test(status), status);
    const cert = await page.textContent('#verdict-certificate');
    expect(new RegExp(`Segment 1: the chosen member \\(p, q\\) = \\(${choice.values.join(', ').replace(/[/]/g, '\\/')}\\) of the family gives a certified path \\(checked exactly for all times\\)\\. Its input: u_x\\(t\\) = `).test(cert), `certificate of the chosen member: ${cert}`);
    // Near (0, 0), the straight line through the disk: the member fails, the reason says why, and the family is not called infeasible.
    const zero = await page.evaluate(() => window.qeplanPage.familyPixel(['0', '0']));
    n = await seq();
    await page.mouse.click(zero[0], zero[1]);
    await afterSolve(n);
    await settle();
    w = await verdict();
    expect(w.word === 'infeasible', `the member (0, 0): ${w.word}`);
    // (The click lands on a whole pixel: the simplest rationals within it, next to (0, 0).)
    const near = await page.evaluate(() => window.qeplanPage.familyChoice());
    const nearAt = await page.evaluate((v) => window.qeplanPage.familyPixel(v), near.values);
    expect(Math.hypot(nearAt[0] - zero[0], nearAt[1] - zero[1]) <= 2, `chosen ${near.values} at ${nearAt}, not within 2 px of (0, 0) at ${zero}`);
    const why = await page.textContent('#family-status');
    expect(why.startsWith(`The chosen member (p, q) = (${near.values.join(', ')}) fails: `) && /meets .*disk/.test(why), why);
    expect(!/every path of this family/.test(w.reason), `the family called infeasible: ${w.reason}`);
    await shot(`curved-04-member-fails-${label}`);
    // The keyboard: arrows move the cursor, Enter plans with the member under it.
    await page.focus('#family-canvas');
    await page.keyboard.press('ArrowRight');
    expect(/^\(p, q\) = \(/.test(await page.textContent('#family-readout')), 'no read-out at the keyboard cursor');
    n = await seq();
    await page.keyboard.press('Enter');
    await afterSolve(n);
    await settle();
    // Back to the planner's own witness; then an edit of the scene forgets any chosen member.
    n = await seq();
    await page.click('#family-reset');
    await afterSolve(n);
    await settle();
    expect(await page.evaluate(() => window.qeplanPage.familyChoice()) === null, 'the choice is kept after "back"');
    expect(await page.isDisabled('#family-reset'), '"back" stays enabled');
    expect((await verdict()).word === 'feasible', 'the planner\'s witness is not feasible again');
    // At 360 px the panel fits the width (the page does not scroll sideways) and still draws the region.
    await page.setViewportSize({ width: 360, height: 780 });
    try {
      await page.waitForTimeout(150);
      const w = await page.evaluate(() => ({ page: document.documentElement.scrollWidth, canvas: document.getElementById('family-canvas').getBoundingClientRect().right }));
      expect(w.page <= 362 && w.canvas <= 360, `at 360 px: ${JSON.stringify(w)}`);
      await page.evaluate(() => document.getElementById('family-box').scrollIntoView());
      await shot(`curved-05-region-360px-${label}`, page, false);
    } finally {
      await page.setViewportSize({ width: 1280, height: 900 });
    }
  }

  await check('parameter region panel, against the hand-built fixture (a worker adds parameter_region to the real reply)', async () => {
    const source = fixtureWorker(root);
    await page.route('**/www/js/worker.js', (route) => route.fulfill({ status: 200, contentType: 'text/javascript', body: source }));
    try {
      // A fresh load, so the worker comes from the route.
      await page.goto(`${page.url().split('#')[0]}`);
      // Ready, and the worked example it opens with solved (else that solve would pass for the example's).
      await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.solveSeq ?? 0) >= 1, null, { timeout: 20_000 });
      await panelCheck('fixture');
      // One variable: an interval on a line; a click chooses one value.
      await loadExample('curved-narrow-passage');
      await page.waitForSelector('#family-box:not([hidden])', { timeout: 5000 });
      await page.click('#verdict-certificate .family-link button');
      expect(Number(await page.getAttribute('#family-canvas', 'data-shaded')) > 0, 'nothing shaded on the line');
      const at = await page.evaluate(() => window.qeplanPage.familyPixel());
      await shot('curved-06-line-fixture', page, false);
      const n = await seq();
      await page.mouse.click(at[0], at[1]);
      await afterSolve(n);
      await settle();
      const c = await page.evaluate(() => window.qeplanPage.familyChoice());
      expect(c && c.values.length === 1 && c.values[0] === '4', `choice ${JSON.stringify(c)}`);
      // A region without its formula (not computed): a labelled float approximation is shaded, never called the set.
      const problem = JSON.parse(readFileSync(`${root}/examples/scenes/curved-figure1-degree2-free.json`, 'utf8'));
      problem.obstacles[0].name = 'disk (no exact set)';
      await page.goto(`${page.url().split('#')[0]}${encodeFragment(problem)}`);
      await page.waitForFunction(() => document.body.dataset.ready === '1' && Number(document.body.dataset.solveSeq ?? 0) >= 1, null, { timeout: 20_000 });
      await settle();
      await page.waitForSelector('#family-box:not([hidden])', { timeout: 5000 });
      await page.click('#verdict-certificate .family-link button');
      expect(await page.getAttribute('#family-canvas', 'data-approx') === '1', 'not marked as the approximation');
      expect(Number(await page.getAttribute('#family-canvas', 'data-shaded')) > 0, 'the approximation shades nothing');
      const what = await page.textContent('#family-what');
      expect(/not computed this time .* Shaded instead, lighter: an APPROXIMATION, for orientation only/.test(what), what);
      const w = await page.evaluate(() => window.qeplanPage.familyPixel());
      await page.mouse.move(w[0], w[1]);
      expect(/inside the approximate shading \(not a verdict\)/.test(await page.textContent('#family-readout')), await page.textContent('#family-readout'));
      await shot('curved-08-approximation-fixture', page, false);
    } finally {
      await page.unroute('**/www/js/worker.js');
      await page.goto(`${page.url().split('#')[0]}`);
      await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 20_000 });
    }
  });

  await check('parameter region panel with the real solver: Figure 1, input degree 2, free a(0) (its two-parameter region is null today: the labelled approximation is shaded, clicks decided by the solver)', async () => {
    await panelCheck('solver', false);
  });

  await check('parameter region panel with the real solver, exact: the 1-D overshoot family (one parameter, drawn as a line); a click anywhere on the strip, and Enter, re-plan with that member, certified', async () => {
    const v = await loadExample('curved-1d-overshoot-region');
    await settle();
    expect(v.word === 'feasible', `verdict ${v.word}`);
    await page.waitForSelector('#family-box:not([hidden])', { timeout: 5000 });
    await page.click('#verdict-certificate .family-link button');
    expect(await page.getAttribute('#family-canvas', 'data-approx') === '0', 'the one-parameter set is not shaded exactly');
    expect(Number(await page.getAttribute('#family-canvas', 'data-shaded')) > 0, 'nothing shaded');
    await shot('curved-09-region-1d-solver', page, false);
    const text = await page.textContent('#family-box');
    expect(/the set as an exact formula/.test(text), 'the exact formula is not offered');
    expect(/witness/.test(text) && /p adds p·/.test(text), `the panel: ${text.slice(0, 300)}`);
    // The problem the worker was last sent (family_parameters is only in the request, never the scene).
    const sent = () => page.evaluate(() => window.qeplanPage.lastRequestProblem?.() ?? null);
    const at = await page.evaluate(() => window.qeplanPage.familyPixel());
    expect(at, 'no witness mark');
    const strip = await page.evaluate(() => window.qeplanPage.familyStrip());
    // Where a student clicks on a line: at the mark, and a little above and below the thin
    // strip (the strip is 28 px of a 110 px canvas; the whole height of the canvas counts).
    for (const [label, dx, dy] of [['at the witness', 0, 0], ['on the strip', 40, 0], ['above the strip', 40, -(strip.h / 2 + 12)], ['below the strip', -40, strip.h / 2 + 20]]) {
      const n = await seq();
      const t = Date.now();
      await page.mouse.click(at[0] + dx, at[1] + dy);
      await afterSolve(n);
      await settle();
      const choice = await page.evaluate(() => window.qeplanPage.familyChoice());
      expect(choice && choice.segment === 0 && choice.values.length === 1, `${label}: choice ${JSON.stringify(choice)}`);
      const req = await sent();
      expect(JSON.stringify(req?.family_parameters) === JSON.stringify([{ segment: 0, values: choice.values }]), `${label}: the request's family_parameters ${JSON.stringify(req?.family_parameters)}`);
      const w = await verdict();
      expect(w.word === 'feasible', `${label}: the member p = ${choice.values[0]}: ${w.word} ${w.reason.slice(0, 200)}`);
      const status = await page.textContent('#family-status');
      expect(new RegExp(`^The chosen member p = ${choice.values[0].replace(/[/]/g, '\\/')} gives a certified path`).test(status), `${label}: ${status}`);
      log(`1-D strip, click ${label} (${dx}, ${dy} px): p = ${choice.values[0]}, certified in ${Date.now() - t} ms`);
    }
    // The keyboard: the cursor starts at the chosen member, arrows move it along the line, Enter plans.
    const before = (await page.evaluate(() => window.qeplanPage.familyChoice())).values[0];
    await page.focus('#family-canvas');
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('ArrowLeft');
    expect(/^p = /.test(await page.textContent('#family-readout')), 'no read-out at the keyboard cursor');
    const n = await seq();
    await page.keyboard.press('Enter');
    await afterSolve(n);
    await settle();
    const kb = await page.evaluate(() => window.qeplanPage.familyChoice());
    expect(kb && kb.values.length === 1 && kb.values[0] !== before, `Enter chose ${JSON.stringify(kb)} (before: ${before})`);
    expect((await verdict()).word === 'feasible', `the member p = ${kb.values[0]} from the keyboard: ${(await verdict()).word}`);
    // Far out on the line, past the set's end: the member fails, and the family is not called infeasible.
    const far = await page.evaluate(() => window.qeplanPage.familyPixel(['500']));
    const m = await seq();
    await page.mouse.click(far[0], far[1] - 30);
    await afterSolve(m);
    await settle();
    const farChoice = await page.evaluate(() => window.qeplanPage.familyChoice());
    const fw = await verdict();
    expect(fw.word === 'infeasible' && !/every path of this family/.test(fw.reason), `the member p = ${farChoice?.values}: ${fw.word} ${fw.reason.slice(0, 200)}`);
    await shot('curved-10-region-1d-chosen', page, false);
    const k = await seq();
    await page.click('#family-reset');
    await afterSolve(k);
    await settle();
    expect(await page.evaluate(() => window.qeplanPage.familyChoice()) === null, 'the choice is kept after "back"');
  });

  await check('every curved example of the menu, picked as a new user would, answers feasible or infeasible (never unknown), as its name says', async () => {
    const names = await page.$$eval('#examples option', (os) => os.map((o) => o.value).filter((v) => v.startsWith('curved-')));
    expect(names.length >= 20, `only ${names.length} curved examples in the menu`);
    const slow = [];
    for (const name of names) {
      const t = Date.now();
      const v = await loadExample(name);
      const want = name.endsWith('-infeasible') ? 'infeasible' : 'feasible';
      expect(v.word === want, `${name}: ${v.word} (wanted ${want}): ${v.reason.slice(0, 300)}`);
      expect(v.kind !== 'error', `${name}: an error: ${v.reason.slice(0, 300)}`);
      // An infeasible family says why in words (its certificate: a time set or the whole-segment sentence).
      const cert = await page.textContent('#verdict-certificate');
      expect(want === 'feasible' || cert.trim().length > 0, `${name}: no certificate shown`);
      slow.push(`${name} ${Date.now() - t} ms`);
    }
    log('curved examples:', slow.join(', '));
  });
}
