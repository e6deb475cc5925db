// The scene's pure parts: where the off-screen arrow goes, which targets drag and the edit a
// drag makes, the push a click gives, and the plan path reusing its buffer.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { edgeArrow } from '../../web/src/scene/offscreen.js';
import { draggableTargets, targetPatch } from '../../web/src/scene/target_drag.js';
import { pushToward } from '../../web/src/scene/scene_pointer.js';
import { PlanPath } from '../../web/src/scene/plan_path.js';
import { deepFreeze } from './freeze.mjs';

const near = (a, b, tol = 1e-9) => Math.abs(a - b) <= tol;

test('the arrow: none while the vehicle is inside; else on the inset edge, pointing at it', () => {
  assert.equal(edgeArrow(400, 300, 200, 150, 30), null);
  assert.equal(edgeArrow(400, 300, 0, 300, 30), null, 'on the edge is inside');
  const right = edgeArrow(400, 300, 1400, 150, 30);
  assert.deepEqual(right, { x: 370, y: 150, angle: 0 });
  const up = edgeArrow(400, 300, 200, -500, 30);
  assert.ok(near(up.x, 200) && near(up.y, 30) && near(up.angle, -Math.PI / 2), JSON.stringify(up));
  // Down-left at 45° on a wide scene: the bottom inset edge is met first.
  const corner = edgeArrow(400, 300, -800, 1150, 30);
  assert.ok(near(corner.y, 270) && near(corner.x, 200 - 120) && near(corner.angle, (3 * Math.PI) / 4), JSON.stringify(corner));
});

const schedule = (targets) => targets.map((target, i) => ({ from: 100 * i, to: 100 * (i + 1), Q: [1, 1, 1, 1, 1, 1], target }));

test('draggable targets: the setpoint; one per distinct schedule pose; none for a circle', () => {
  const setpoint = { reference: { type: 'setpoint', target: [1, 0, 2, 0, 0.5, 0] } };
  assert.deepEqual(draggableTargets(setpoint), [{ x: 1, y: 2, theta: 0.5, segments: null }]);
  const vertical = {
    reference: { type: 'schedule' },
    controller: { schedule: schedule([[0, 0, 0, 0, 0, 0], [3, 0, 3, 0, 1.57, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]) },
  };
  assert.deepEqual(draggableTargets(vertical), [
    { x: 0, y: 0, theta: 0, segments: [0, 2, 3] },
    { x: 3, y: 3, theta: 1.57, segments: [1] },
  ]);
  assert.deepEqual(draggableTargets({ reference: { type: 'circle', radius: 1 } }), []);
  assert.deepEqual(draggableTargets(null), []);
});

test('a drag edits x and y (to the centimetre) and keeps θ and the velocities', () => {
  const spec = deepFreeze({ reference: { type: 'setpoint', target: [1, 0.1, 2, 0.2, 0.5, 0.3] } });
  assert.deepEqual(targetPatch(spec, { segments: null }, 2.3456, -1.0049),
    { reference: { target: [2.35, 0.1, -1, 0.2, 0.5, 0.3] } });
  const flip = deepFreeze({
    reference: { type: 'schedule' },
    controller: { schedule: schedule([[0, 0, 0, 0, 0, 0], [1.5, 0, 3, 0, 3.14, 0], [3, 0, 0, 0, 6.28, 0]]) },
  });
  const last = draggableTargets(flip).at(-1);
  const patch = targetPatch(flip, last, 4, 1);
  assert.deepEqual(patch.controller.schedule.map((s) => s.target), [[0, 0, 0, 0, 0, 0], [1.5, 0, 3, 0, 3.14, 0], [4, 0, 1, 0, 6.28, 0]]);
  assert.deepEqual(patch.controller.schedule[2].Q, flip.controller.schedule[2].Q, 'the segment keeps its weights');
});

test('a click pushes toward itself, 1 m/s per metre up to 3 m/s', () => {
  assert.deepEqual(pushToward({ x: 0, y: 0 }, { x: 1.5, y: 0 }), [1.5, 0, 0]);
  const far = pushToward({ x: 1, y: 1 }, { x: 1, y: -9 });
  assert.ok(near(far[0], 0) && near(far[1], -3), String(far));
  assert.equal(pushToward({ x: 1, y: 1 }, { x: 1, y: 1 }), null);
});

test('the plan path rewrites one buffer for many plans and grows it only for a longer plan', () => {
  const path = new PlanPath(null);
  const plan = (n, x0) => Array.from({ length: n }, (_, i) => [x0 + i, 0, 2 * i, 0, 0, 0]);
  const first = path.line.geometry.attributes.position;
  for (let k = 0; k < 300; k++) path.set(plan(100, k)); // an MPC window, 300 times
  assert.equal(path.allocations, 1);
  assert.equal(path.line.geometry.attributes.position, first, 'the same attribute');
  assert.equal(path.length, 100);
  assert.deepEqual([...first.array.slice(0, 6)], [299, 0, 0, 300, 2, 0]);
  path.set(plan(1001, 0)); // a whole 1000-step iLQR plan: 256 → 512 → 1024 in one go
  assert.equal(path.allocations, 2);
  assert.equal(path.capacity, 1024);
  path.set(plan(20, 0));
  assert.deepEqual([path.allocations, path.length], [2, 20]);
});

test('the rotors and thrust arrows: u1 at body +r, u2 at −r, in u\'s order, for any arm', async () => {
  const { rotorLayout } = await import('../../web/src/scene/rotors.js');
  for (const arm of [0.2, 0.5, 1.25]) {
    const [first, second] = rotorLayout(arm);
    assert.equal(first.rotor, 1);
    assert.equal(first.x, arm, `u1's arrow base at +r for r = ${arm}`);
    assert.equal(second.rotor, 2);
    assert.equal(second.x, -arm, `u2's arrow base at −r for r = ${arm}`);
    assert.ok(first.arrowY > first.rotorY && second.arrowY > second.rotorY, 'each arrow starts above its rotor');
  }
  assert.equal(rotorLayout(0.2).length, 2);
});
