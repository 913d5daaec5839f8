// node --test tests/js/ — the scene and its edits (www/js/scene.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { Scene, fieldTarget, renameAxes } from '../../www/js/scene.js';
import { parseRat } from '../../www/js/rational.js';
import { SCENES } from '../../www/js/scenes.js';

const worked = () => new Scene(structuredClone(SCENES.find((s) => s.name === 'worked-example').problem));
const Q = (a, b) => [parseRat(a), parseRat(b)];
const positions = (s) => s.points().map((p) => p.position.join(' '));

test('a scene knows its dimension, variables, points and names', () => {
  const s = worked();
  assert.equal(s.dimension(), 2);
  assert.deepEqual(s.variables(), ['x', 'y']);
  assert.deepEqual(positions(s), ['1 1', '3/2 1/2', '19/12 2', '3/2 4']);
  assert.deepEqual([0, 1, 3].map((i) => s.pointName(i)), ['start', 'waypoint 1', 'goal']);
  assert.equal(new Scene({ start: { position: ['0', '0', '0'] }, goal: { position: ['1', '1', '1'] } }).dimension(), 3);
  assert.deepEqual(new Scene({ dimension: 2, variables: ['px', 'py'] }).variables(), ['px', 'py']);
  assert.equal(s.solveOp('full'), 'plan');
  assert.equal(s.solveOp('live'), 'replan');
  assert.equal(new Scene(structuredClone(SCENES[1].problem)).solveOp('live'), 'verify');
});

test('moving, inserting, appending, reordering and removing points; fixed durations follow', () => {
  const s = worked();
  s.problem.durations = ['1', '2', '3'];
  assert.ok(s.movePoint(1, Q('7/4', '1/2')));
  assert.equal(s.points()[1].position.join(' '), '7/4 1/2');
  assert.equal(s.movePoint(9, Q('0', '0')), false);
  assert.equal(s.insertWaypoint(0, Q('1', '3/4')), 1);
  assert.deepEqual(positions(s), ['1 1', '1 3/4', '7/4 1/2', '19/12 2', '3/2 4']);
  assert.deepEqual(s.problem.durations, [null, null, '2', '3']);
  assert.equal(s.appendWaypoint(), 4);
  assert.equal(positions(s)[4], '37/24 3');
  assert.deepEqual(s.problem.durations, [null, null, '2', null, null]);
  s.moveWaypoint(2, 1);
  assert.deepEqual(positions(s).slice(1, 4), ['1 3/4', '19/12 2', '7/4 1/2']);
  assert.deepEqual(s.problem.durations, [null, null, null, null, null]);
  assert.equal(s.removeWaypoint(0), false);
  assert.equal(s.removeWaypoint(5), false);
  for (let k = 0; k < 4; k++) assert.ok(s.removeWaypoint(1));
  assert.equal('waypoints' in s.problem, false);
  assert.deepEqual(s.problem.durations, [null]);
  s.setCoordinate(0, 1, '5');
  assert.equal(s.points()[0].position.join(' '), '1 5');
});

test('a waypoint added to a 3-D scene keeps the height of its segment start', () => {
  const s = new Scene(structuredClone(SCENES.find((x) => x.name === 'space-3d').problem));
  s.insertWaypoint(1, Q('1', '1'));
  assert.deepEqual(s.points()[2].position, ['1', '1', '1']);
});

test('obstacles: names, renamed axes, removal keeps the hidden ones on their obstacles', () => {
  const s = new Scene({ dimension: 2, variables: ['p', 'q'], start: { position: ['0', '0'] }, goal: { position: ['1', '1'] } });
  assert.equal(s.nextName('disk'), 'disk 1');
  s.addObstacle('disk 1', '(x-1)^2 + (y-2)^2 <= 1');
  assert.equal(s.problem.obstacles[0].region, '(p-1)^2 + (q-2)^2 <= 1');
  s.addObstacle('box 1', 'x >= 0 and x <= 1 and y >= 0 and y <= 1');
  s.addObstacle('disk 2', 'x^2 + y^2 <= 1');
  assert.equal(s.nextName('disk'), 'disk 3');
  s.setHidden(0, true); s.setHidden(2, true);
  s.removeObstacle(1);
  assert.deepEqual([...s.hidden].sort(), [0, 1]);
  s.removeObstacle(0); s.removeObstacle(0);
  assert.equal('obstacles' in s.problem, false);
  assert.equal(s.hidden.size, 0);
  s.setWorkspace('  ');
  assert.equal('workspace' in s.problem, false);
  s.setWorkspace('p >= 0');
  assert.equal(s.problem.workspace, 'p >= 0');
  assert.equal(renameAxes('x + y + xy', ['x', 'y']), 'x + y + xy');
  assert.equal(renameAxes('x + y + xy', ['y', 'x']), 'y + x + xy');
});

test('the text of the field an error names, and what the field is', () => {
  const s = new Scene(structuredClone(SCENES.find((x) => x.name === 'figure3-waypoint').problem));
  assert.equal(s.fieldText('obstacles[0].region'), '(x-2)^2 + (y-2)^2 <= 1');
  assert.equal(s.fieldText('workspace'), 'x >= 0 and y >= 0');
  assert.equal(s.fieldText('waypoints[0].position[1]'), '3/4');
  for (const f of ['obstacles[3].region', 'start', '', null, 'a.b-c']) assert.equal(s.fieldText(f), null, String(f));
  assert.deepEqual(fieldTarget('start.position[1]', 4), { kind: 'point', index: 0, axis: 1 });
  assert.deepEqual(fieldTarget('goal.position', 4), { kind: 'point', index: 3, axis: undefined });
  assert.deepEqual(fieldTarget('waypoints[1].position[0]', 4), { kind: 'point', index: 2, axis: 0 });
  assert.deepEqual(fieldTarget('acceleration_bounds[1][0]', 4), { kind: 'bounds', key: 'acceleration_bounds', axis: 1 });
  assert.deepEqual(fieldTarget('durations[2]', 4), { kind: 'durations' });
  assert.deepEqual(fieldTarget('budget', 4), { kind: 'budget' });
  assert.deepEqual(fieldTarget('obstacles[2].name', 4), { kind: 'obstacleName', index: 2 });
  assert.deepEqual(fieldTarget('obstacles[2].region', 4), { kind: 'obstacleRegion', index: 2 });
  assert.deepEqual(fieldTarget('workspace', 4), { kind: 'workspace' });
  // Curved families: a point's velocity and higher derivatives, the family settings, the chosen member.
  assert.deepEqual(fieldTarget('goal.velocity[1]', 4), { kind: 'pointDerivative', index: 3, field: 'velocity', axis: 1 });
  assert.deepEqual(fieldTarget('waypoints[0].velocity', 4), { kind: 'pointDerivative', index: 1, field: 'velocity', axis: undefined });
  assert.deepEqual(fieldTarget('start.higher[0][1]', 4), { kind: 'pointDerivative', index: 0, field: 'higher 0', axis: 1 });
  assert.deepEqual(fieldTarget('start.higher', 4), { kind: 'pointDerivative', index: 0, field: 'higher', axis: undefined });
  for (const k of ['integrators', 'input_degree', 'initial_acceleration', 'continuity']) assert.deepEqual(fieldTarget(k, 4), { kind: 'setting', key: k });
  assert.deepEqual(fieldTarget('family_parameters[0].values[1]', 4), { kind: 'family', index: 0 });
  assert.equal(fieldTarget('version', 4), null);
  assert.equal(fieldTarget(undefined, 4), null);
});
