// Curved families on the page (www/js/family.js): the parameter region of a plan reply read and
// checked, the window mapping, a click turned into the simplest rationals within its pixel, the
// re-plan request, and the certificate in words; against the hand-built fixtures (interface of
// README "Planning") and a real reply of the corridor scene.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { choiceWords, curvedCertificate, familyRequest, familySegments, insideBox, LINE_SLACK, memberInput, pixelValues, plotBox, pointedPixel, polyText, readRegion, simplestBetween, timeMarks, toPixel, toValues, variableMeaning } from '../../www/js/family.js';
import { compileRegion } from '../../www/js/region.js';
import { cmp, parseRat, rat, toNumber, toText } from '../../www/js/rational.js';
import { trajectoryView } from '../../www/js/format.js';

const fixture = (name) => JSON.parse(readFileSync(new URL(`./fixtures/${name}.json`, import.meta.url), 'utf8'));
const F1 = fixture('figure1-parameter-region');
const FAILS = fixture('figure1-chosen-member-fails');
const ONE_VAR = fixture('one-variable-region').parameter_region;

test('the fixture reply is read: two variables, exact window and witness, the directions', () => {
  const fam = familySegments(F1.reply);
  assert.equal(fam.length, 1);
  const { segment, region, problem } = fam[0];
  assert.equal(problem, undefined);
  assert.equal(segment, 0);
  assert.deepEqual(region.variables, ['p', 'q']);
  assert.deepEqual(region.window.map((w) => w.map(toText)), [['-60', '60'], ['-60', '60']]);
  assert.deepEqual(region.witness.map(toText), ['71/2', '-113/3']);
  assert.equal(region.method, 'cad');
  // The witness's input is particular + p D1 + q D2: the solver's witness input, exactly.
  assert.deepEqual(memberInput(region, region.witness), F1.reply.segments[0].curved.witness_input);
  // The fixture's formula holds at its witness (drawn by the page's evaluator, floats).
  const c = compileRegion(region.formula, region.variables);
  assert.equal(c.error, undefined);
  assert.equal(c.test({ p: 35.5, q: -113 / 3 }), true);
  assert.equal(c.test({ p: 0, q: 0 }), false); // the straight line meets the disk
});

test('a region the page cannot read is named by its field, never drawn half', () => {
  const base = F1.reply.segments[0].parameter_region;
  const cases = [
    [{ ...base, variables: ['p', 'q', 'r'] }, /variables: 3 names; the page draws 1 or 2/],
    [{ ...base, variables: ['p', 'p'] }, /appears twice/],
    [{ ...base, variables: ['p', '2q'] }, /variables\[1\]: "2q" is not a variable name/],
    [{ ...base, window: [['-1', '1']] }, /window: needs one \[low, high\] per variable \(2\)/],
    [{ ...base, window: [['1', '1'], ['0', '1']] }, /window\[0\]: the low end 1 is not below the high end 1/],
    [{ ...base, window: [['a', '1'], ['0', '1']] }, /window\[0\]: \["a","1"\] is not two exact numbers/],
    [{ ...base, witness: ['1'] }, /witness: needs 2 value\(s\) or null/],
    [{ ...base, witness: ['1', '0.5'] }, /witness\[1\]: "0.5" is not an exact rational/],
    [{ ...base, formula: 7 }, /formula: is neither a formula nor null/],
    [{ ...base, exact: 'yes' }, /exact: missing/],
    [{ ...base, direction_inputs: [[['1']]] }, /direction_inputs: needs one input per variable/],
  ];
  for (const [pr, re] of cases) {
    const r = readRegion(pr, 'segments[0].parameter_region');
    assert.equal(r.region, undefined, String(re));
    assert.match(r.problem, re);
    assert.match(r.problem, /^segments\[0\]\.parameter_region/);
  }
  // Not exact: no formula to draw, but the reason and the window are kept.
  const approx = readRegion({ ...base, exact: false, formula: null });
  assert.equal(approx.region.exact, false);
  assert.equal(approx.region.formula, null);
  // A formula not computed (null) keeps the rest: the panel says the reason, clicks still choose.
  assert.equal(readRegion({ ...base, formula: null }).region.formula, null);
  // null is "not computed": no entry at all.
  assert.deepEqual(familySegments({ segments: [{ parameter_region: null }, {}] }), []);
  assert.equal(familySegments({ segments: [{ parameter_region: { variables: [] } }] })[0].problem, 'segments[0].parameter_region.variables: 0 names; the page draws 1 or 2');
});

test('the simplest rational in an interval', () => {
  const s = (a, b) => toText(simplestBetween(parseRat(a), parseRat(b)));
  assert.equal(s('-1/3', '1/2'), '0');
  assert.equal(s('3/10', '2/5'), '1/3');
  assert.equal(s('2/5', '3/10'), '1/3'); // either order
  assert.equal(s('-2/5', '-3/10'), '-1/3');
  assert.equal(s('7/2', '7/2'), '7/2');
  assert.equal(s('3', '17/5'), '3');
  assert.equal(s('2.9', '3.1'), '3');
  assert.equal(s('1.41', '1.42'), '17/12');
  assert.equal(s('3.14159', '3.1416'), '355/113');
  assert.equal(s('-100.5', '-99.6'), '-100');
  // Brute force over small denominators: nothing simpler lies in the interval.
  for (const [a, b] of [['13/97', '14/97'], ['-5/7', '-9/13'], ['22/7', '3.15'], ['1/1000', '1/999']]) {
    const lo = parseRat(a), hi = parseRat(b), r = simplestBetween(lo, hi);
    assert.ok(cmp(lo, r) <= 0 && cmp(r, hi) <= 0, `${a}..${b}: ${toText(r)} inside`);
    for (let d = 1n; d < r.d; d++) for (let n = -2000n; n <= 2000n; n++) {
      const q = rat(n, d);
      assert.ok(!(cmp(lo, q) <= 0 && cmp(q, hi) <= 0), `${toText(q)} is simpler than ${toText(r)} in [${a}, ${b}]`);
    }
  }
});

test('the window maps to pixels and back; a click is the simplest rational within its pixel', () => {
  const { region } = familySegments(F1.reply)[0];
  const box = plotBox(400, 300, 2);
  assert.deepEqual(box, { left: 52, top: 14, w: 334, h: 246 });
  // Corners: the window's low ends at the bottom left, high ends at the top right.
  assert.deepEqual(toPixel(box, region, [-60, -60]), [52, 260]);
  assert.deepEqual(toPixel(box, region, [60, 60]), [386, 14]);
  assert.deepEqual(toPixel(box, region, [0, 0]), [219, 137]);
  assert.deepEqual(toValues(box, region, 219, 137), [0, 0]);
  assert.equal(insideBox(box, 51, 100), false);
  assert.equal(insideBox(box, 200, 100), true);
  // The witness' pixel gives back simple rationals within half a pixel of it.
  const [px, py] = toPixel(box, region, region.witness);
  const v = pixelValues(box, region, px, py);
  const halfX = 120 / 334 / 2, halfY = 120 / 246 / 2;
  assert.ok(Math.abs(toNumber(v[0]) - 35.5) <= halfX + 1e-9, toText(v[0]));
  assert.ok(Math.abs(toNumber(v[1]) + 113 / 3) <= halfY + 1e-9, toText(v[1]));
  // A pixel is about 0.36 wide across p and 0.49 across q: no integer within it, halves are.
  assert.equal(toText(v[0]), '71/2');
  assert.equal(toText(v[1]), '-75/2');
  // The centre pixel is 0 exactly; a zoomed-in window gives fractions.
  assert.deepEqual(pixelValues(box, region, 219, 137).map(toText), ['0', '0']);
  const fine = { ...region, window: [[rat(0), rat(1)], [rat(0), rat(1)]] };
  assert.deepEqual(pixelValues(box, fine, 52 + 334 / 3, 14 + 246 / 2).map(toText), ['1/3', '1/2']);
});

test('one variable: a strip, the click gives one value', () => {
  const { region } = readRegion(ONE_VAR);
  const box = plotBox(400, 120, 1);
  assert.equal(box.h, 28);
  const [x, y] = toPixel(box, region, [rat(4)]);
  assert.equal(y, box.top + 14);
  assert.deepEqual(pixelValues(box, region, x, y).map(toText), ['4']);
  assert.equal(choiceWords(region.variables, [rat(4)]), 'p = 4');
  assert.deepEqual(memberInput(region, [rat(4)]), [['4', '-18', '18'], ['0', '0', '0']]);
  assert.equal(variableMeaning(region, 0, ['x']), 'p adds p·(1 - 6 t + 6 t^2) to the input of x');
  // The strip is 28 px of the 120 px canvas: a click above or below it picks the member under
  // it (the line's middle), as does one a few pixels past an end; far off the line nothing.
  for (const py of [0.5, y, box.top - 20, box.top + box.h + 30, 119.5]) {
    assert.deepEqual(pointedPixel(box, 1, x, py), [x, y], `at height ${py}`);
    assert.deepEqual(pixelValues(box, region, ...pointedPixel(box, 1, x, py)).map(toText), ['4']);
  }
  assert.deepEqual(pointedPixel(box, 1, box.left - LINE_SLACK + 1, 3), [box.left + 0.5, y]);
  assert.deepEqual(pointedPixel(box, 1, box.left + box.w + 2, y), [box.left + box.w - 0.5, y]);
  assert.equal(pointedPixel(box, 1, box.left - LINE_SLACK - 1, y), null);
  // Two variables: the box itself.
  const plane = plotBox(400, 300, 2);
  assert.equal(pointedPixel(plane, 2, plane.left + 5, plane.top - 1), null);
  assert.deepEqual(pointedPixel(plane, 2, plane.left + 5, plane.top + 1), [plane.left + 5, plane.top + 1]);
});

test('the re-plan request carries family_parameters; the scene is untouched', () => {
  const problem = F1.request.problem;
  const req = familyRequest(problem, { segment: 0, values: [rat(3, 2), rat(-7)] });
  assert.deepEqual(req.family_parameters, [{ segment: 0, values: ['3/2', '-7'] }]);
  assert.equal(problem.family_parameters, undefined);
  assert.deepEqual({ ...req, family_parameters: undefined }, { ...problem, family_parameters: undefined });
  assert.equal(familyRequest(problem, null).family_parameters, undefined);
  assert.equal(choiceWords(['p', 'q'], [rat(3, 2), rat(-7)]), '(p, q) = (3/2, -7)');
  // The failing member's reply names the chosen values and keeps the region to choose again.
  const fam = familySegments(FAILS.reply)[0];
  assert.equal(fam.decision, 'infeasible');
  assert.match(fam.reason, /the chosen parameters \(p, q\) = \(0, 0\)/);
  assert.deepEqual(fam.region.witness.map(toText), ['0', '0']);
});

test('what each variable means, and polynomials as a student writes them', () => {
  const { region } = familySegments(F1.reply)[0];
  assert.equal(variableMeaning(region, 0), 'p adds p·(1 - 6 t + 6 t^2) to the input of x');
  assert.equal(variableMeaning(region, 1), 'q adds q·(1 - 6 t + 6 t^2) to the input of y');
  assert.equal(polyText(['71/2', '-141', '105']), '71/2 - 141 t + 105 t^2');
  assert.equal(polyText(['0', '-1', '0', '1/2']), '-t + 1/2 t^3');
  assert.equal(polyText(['0', '0']), '0');
});

test('the certificate in words: the witness of a feasible curved segment, the time set of an infeasible family', () => {
  const w = curvedCertificate(F1.reply.segments[0], 0);
  assert.equal(w.kind, 'witness');
  assert.equal(w.text, 'Segment 1: a certified curved path was found (1 candidate of the numerical search certified exactly, then checked exactly for all times). Witness input: u_x(t) = 71/2 - 141 t + 105 t^2, u_y(t) = -113/3 + 298 t - 334 t^2.');
  // The corridor scene's real reply (examples/scenes/curved-corridor-infeasible.json).
  const corridor = {
    decision: 'infeasible',
    reason: 'every path of this family meets obstacle "disk blocking the corridor" or leaves the workspace at some time in {1/4, 1/3, 1/2, 3/4} (fractions s = t/T of the segment): the sentence ... is false',
    curved: { candidates_tried: 3, witness_input: null, times: ['1/4', '1/3', '1/2', '3/4'], times_are: 'fractions s = t/T of the segment', refinement_rounds: 4, refinement_method: 'virtual substitution (1 variable), one-variable decision (1 variable)' },
  };
  const t = curvedCertificate(corridor, 0);
  assert.equal(t.kind, 'times');
  assert.equal(t.text, 'Segment 1: no path of this family exists. Certificate: the time set S = {1/4, 1/3, 1/2, 3/4} (fractions s = t/T of the segment, marked on the plots): every path of the family meets obstacle "disk blocking the corridor" or leaves the workspace at some time in S, decided exactly by virtual substitution (1 variable), one-variable decision (1 variable) after 4 refinement round(s); 3 candidates of the numerical search certified exactly before.');
  assert.equal(curvedCertificate({ decision: 'feasible', curved: null }, 0), null);
  // The times as plot marks: no trajectory, so fractions of the segment; with one, global times.
  const marks = timeMarks({ segments: [corridor] }, trajectoryView([{}]));
  assert.deepEqual(marks.map((m) => [m.t, m.fraction, m.text]), [[null, 0.25, 's = 1/4'], [null, 1 / 3, 's = 1/3'], [null, 0.5, 's = 1/2'], [null, 0.75, 's = 3/4']]);
  const fixed = { ...corridor, curved: { ...corridor.curved, times: ['1', '2', '3'], times_are: 'local time t in [0, T]' } };
  assert.deepEqual(timeMarks({ segments: [fixed] }, trajectoryView([{}]), ['4']).map((m) => [m.fraction, m.text]), [[0.25, 't = 1'], [0.5, 't = 2'], [0.75, 't = 3']]);
  // A feasible segment's refinement times certify nothing: not marked.
  assert.deepEqual(timeMarks({ segments: [{ ...corridor, decision: 'feasible' }] }, trajectoryView([{}])), []);
  const placed = timeMarks({ segments: [{ duration: '1', position: [['0', '1']] }, { ...F1.reply.segments[0], decision: 'infeasible', curved: { ...corridor.curved } }] },
    trajectoryView([{ duration: '1', position: [['0', '1']] }, { duration: '2', position: [['1', '1']] }]));
  assert.deepEqual(placed.map((m) => m.t), [1.5, 1 + 2 / 3, 2, 2.5]);
});

test('the certificate in words: a family ruled out by the whole-segment sentence (no time set), its times not marked', () => {
  // The real reply of examples/scenes/curved-figure1-goal-velocity-infeasible.json (segment 0).
  const whole = {"decision": "infeasible", "reason": "every path of this family meets obstacle \"disk\" or leaves the workspace at some time of the segment, whatever its duration: the whole-segment sentence 'ex duration T > 0 and free coefficients: for every fraction s in [0, 1] the path avoids every obstacle and stays in the workspace' is false (decided exactly by cylindrical algebraic decomposition (order T, s; projection: McCallum; 78 cells); with the scaled coefficients c_j T^(j+2) and s = t/T its degrees stay low); before it: 8 rounded candidate(s) were certified exactly and none passed; the refinement with the duration as an unknown reached |S| = 9 time(s) (fractions s = t/T of the segment 27/257, 19/151, 17/129, 12/79, 11/65, 7/33, 5/17, 1/3, 1/2) in 8 round(s) without a proof either way (the candidates' durations: 9, 17, 33, 65, 129, 79, 257, 151; they grow while the violations move towards the start, which no finite set of fractions excludes)", "curved": {"candidates_tried": 8, "witness_input": null, "times": ["27/257", "19/151", "17/129", "12/79", "11/65", "7/33", "5/17", "1/3", "1/2"], "times_are": "fractions s = t/T of the segment", "refinement_rounds": 8, "refinement_method": "one-variable decision (exact real root isolation and sign evaluation)", "whole_segment": {"sentence": "ex T: T > 0 and all s: s < 0 or s - 1 > 0 or not 16*T^2*s^8 - 32*T^2*s^7 + 72*T*s^8 + 16*T^2*s^6 - 168*T*s^7 + 162*s^8 + 96*T*s^6 - 432*s^7 + 288*s^6 + 8*T*s^4 - 8*T*s^3 + 36*s^4 - 48*s^3 + 1 <= 0 and -9*s^4 + 12*s^3 + 1 >= 0 and -4*T*s^4 + 4*T*s^3 - 9*s^4 + 12*s^3 + 1 >= 0", "method": "cylindrical algebraic decomposition (order T, s; projection: McCallum; 78 cells)"}}};
  const c = curvedCertificate(whole, 0);
  assert.equal(c.kind, 'whole');
  assert.match(c.text, /^Segment 1: no path of this family exists, whatever its duration\. Certificate: the sentence over every time of the segment \(not a finite time set\), decided exactly by cylindrical algebraic decomposition .*: every path of the family meets obstacle "disk" or leaves the workspace at some time of the segment; \d+ candidates of the numerical search certified exactly before\.$/);
  assert.equal(c.sentence, whole.curved.whole_segment.sentence);
  // The refinement's times it reached are no certificate: nothing on the plots.
  assert.ok(whole.curved.times.length > 0);
  assert.deepEqual(timeMarks({ segments: [whole] }, trajectoryView([{}])), []);
  // No member at all (the boundary equations are inconsistent): said so, not as an obstacle.
  const none = curvedCertificate({ decision: 'infeasible', reason: 'the boundary equations, with the duration as an unknown, have no solution', curved: { ...whole.curved, candidates_tried: 0, times: [], whole_segment: { sentence: 'false', method: 'exact linear algebra over Q' } } }, 0);
  assert.equal(none.text, 'Segment 1: no path of this family exists: no input of this degree joins the two states for any duration (the boundary equations have no solution, by exact linear algebra); 0 candidates of the numerical search certified exactly before.');
});

test('the family settings in words: input, degree, a(0), the free coefficients left, continuity', async () => {
  const { familyExplanation } = await import('../../www/js/settings.js');
  const words = (p) => familyExplanation({ start: { position: ['0', '0'] }, ...p }).join(' ');
  // The solver's defaults: 2 integrators, degree 2, a(0) = 0: the straight line at rest.
  assert.match(words({}), /input u is its acceleration \(2 integrators\)\. Input degree 2: on each segment and axis u\(t\) = a0 \+ a1 t \+ a2 t\^2, so a position coordinate is a polynomial of degree 4 in time\./);
  assert.match(words({}), /Initial acceleration zero: every segment starts with u\(0\) = a0 = 0/);
  assert.match(words({}), /fix every coefficient: one path per duration \(the straight line when the segment starts and ends at rest\)/);
  assert.match(words({}), /Continuity \(default: position\): every waypoint's state is the one the points list gives \(a velocity left empty is 0, at rest\), so each segment is planned on its own/);
  // Free a(0): Figure 1's family of formula (10), one free coefficient per axis, two in the plane.
  assert.match(words({ initial_acceleration: 'free' }), /Per segment and axis 1 coefficient is left free after the 2 end conditions \(2 in all\): a family of curved paths/);
  assert.match(words({ input_degree: 3 }), /1 coefficient is left free/);
  assert.match(words({ input_degree: 4 }), /2 coefficients are left free .*\(4 in all\)/);
  assert.match(words({ input_degree: 4 }), /u\(t\) = a0 \+ a1 t \+ a2 t\^2 \+ a3 t\^3 \+ … \+ a4 t\^4, so a position coordinate is a polynomial of degree 6/);
  assert.match(words({ input_degree: 0, initial_acceleration: 'zero' }), /u\(t\) = a0 \(a constant\).*0 unknown coefficients per axis but 2 end conditions .* usually none fits; raise the input degree/);
  assert.match(words({ integrators: 3, input_degree: 3 }), /input u is its jerk .*this setting changes nothing here.*1 coefficient is left free after the 3 end conditions/);
  assert.match(words({ integrators: 1, input_degree: 2 }), /input u is its velocity .*a1 = 0.*1 coefficient is left free after the 1 end condition /);
  assert.match(words({ continuity: 'velocity' }), /Continuity velocity: a waypoint's velocity left empty \("free" in the points list\) is an unknown shared by the two segments meeting there/);
  assert.match(words({ continuity: 'velocity', integrators: 1 }), /Continuity velocity needs a velocity state: use 2 or more integrators/);
  assert.match(words({ continuity: 'acceleration' }), /Continuity acceleration with 2 integrators: the acceleration is the input u, so at every waypoint the input where one segment ends equals the input where the next starts .*with initial acceleration zero it is 0/);
  assert.doesNotMatch(words({ continuity: 'acceleration' }), /use 3 or more integrators/);
  assert.match(words({ continuity: 'acceleration', waypoints: [{}, {}] }), /needs input degree 3 or more/);
  assert.doesNotMatch(words({ continuity: 'acceleration', input_degree: 3, waypoints: [{}, {}] }), /needs input degree/);
  assert.doesNotMatch(words({ continuity: 'acceleration', initial_acceleration: 'free', waypoints: [{}] }), /needs input degree/);
  assert.match(words({ continuity: 'acceleration', integrators: 1 }), /use 2 or more integrators/);
  assert.match(words({ continuity: 'acceleration', integrators: 3, dimension: 3 }), /velocity or acceleration left empty \("free"\) is an unknown shared/);
  assert.match(words({ continuity: 'position' }), /^.*Continuity position: every waypoint's state/);
});

test('a member\'s path from its input and the start state: the witness gives the planner\'s own position, exactly', async () => {
  const { memberPosition } = await import('../../www/js/family.js');
  const seg = F1.reply.segments[0];
  const { region } = familySegments(F1.reply)[0];
  const pos = memberPosition(memberInput(region, region.witness), F1.request.problem.start, 2);
  assert.deepEqual(pos.map((axis) => axis.map(toText)), seg.position);
  // Three integrators, a start with a velocity and an acceleration: x = 1 + 2 t + 3/2 t^2 + (6 t^0 input) t^3.
  assert.deepEqual(memberPosition([['6']], { position: ['1'], velocity: ['2'], higher: [['3']] }, 3)[0].map(toText), ['1', '2', '3/2', '1']);
  assert.equal(memberPosition([['x']], { position: ['0'] }, 2), null);
});

test('the certificate of a chosen member: certified like any witness, named with its values', () => {
  const seg = { decision: 'feasible', curved: null, input: [['71/2', '-141', '105'], ['-113/3', '298', '-334']], parameter_region: { variables: ['p', 'q'] } };
  assert.equal(curvedCertificate(seg, 0, ['x', 'y'], ['105', '-334']).text, 'Segment 1: the chosen member (p, q) = (105, -334) of the family gives a certified path (checked exactly for all times). Its input: u_x(t) = 71/2 - 141 t + 105 t^2, u_y(t) = -113/3 + 298 t - 334 t^2.');
  assert.equal(curvedCertificate(seg, 0, ['x', 'y'], null), null); // no curved decision, nothing chosen
  assert.equal(curvedCertificate({ ...seg, decision: 'infeasible' }, 0, ['x', 'y'], ['0', '0']), null); // the verdict and the panel say why it fails
});

test('the verdict\'s certificate lines: numbered from 1 once (not renumbered by the explanations), a chosen member from the sent problem', async () => {
  const { certificateLines } = await import('../../www/js/ui/results.js');
  const lines = certificateLines('plan', F1.reply, ['x', 'y'], F1.request.problem);
  assert.equal(lines.length, 1);
  assert.match(lines[0].text, /^Segment 1: a certified curved path was found/); // it read "Segment 2" once
  const chosen = certificateLines('plan', F1.reply, ['x', 'y'], { ...F1.request.problem, family_parameters: [{ segment: 0, values: ['71/2', '-113/3'] }] });
  assert.match(chosen[0].text, /^Segment 1: the chosen member \(p, q\) = \(71\/2, -113\/3\) of the family gives a certified path/);
  assert.deepEqual(certificateLines('verify', F1.reply, ['x', 'y']), []);
});

test('an approximate picture when the exact set was not computed: the witness passes, the straight line fails', async () => {
  const { approximateTest } = await import('../../www/js/family.js');
  const { region } = familySegments(F1.reply)[0];
  const p = F1.request.problem;
  const test = approximateTest(region, { start: p.start, integrators: 2, variables: ['x', 'y'], obstacles: p.obstacles.map((o) => o.region), workspace: p.workspace, T: 1 });
  assert.equal(test([35.5, -113 / 3]), true);
  assert.equal(test([0, 0]), false); // the straight line through the disk
  assert.equal(test([-200, -200]), false); // a big swing leaves the workspace x >= 0, y >= 0
  // It agrees with the solver's own trajectory: the witness's path is the one the planner certified.
  assert.equal(approximateTest({ ...region, directions: null }, {}), null);
  assert.equal(approximateTest(region, { start: p.start, variables: ['x', 'y'], obstacles: ['x +* y'] }), null);
  // Fixed durations: the bounds count too (|a| <= 1 fails this member).
  const bounded = approximateTest(region, { start: p.start, integrators: 2, variables: ['x', 'y'], obstacles: [], T: 1, bounds: { acc: [[-1, 1], [-1, 1]] } }, { fixed: true });
  assert.equal(bounded([35.5, -113 / 3]), false);
});
