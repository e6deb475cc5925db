// The pins' ghosts (scene/ghosts.js): the step shown for a replayed t is the pin's last step at or
// before it, and a ghost is placed at that step's recorded pose; none before a run's start or live.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import * as THREE from '../../web/node_modules/three/build/three.module.js'; // the module ghosts.js resolves
import { RunLog } from '../../web/src/core/state.js';
import { createGhosts, stepAtTime } from '../../web/src/scene/ghosts.js';

const logOf = (rows) => {
  const log = new RunLog();
  log.add({ steps: rows.map(([n, x, y, theta]) => ({ n, t: n * 0.01, z: [x, 0, y, 0, theta, 0], u: [0, 0] })) });
  return log;
};

test('the step at a t: the last one at or before it, whatever the rounding', () => {
  const log = logOf([[0, 0, 0, 0], [1, 1, 0, 0], [2, 2, 0, 0]]);
  assert.equal(stepAtTime(log, 0.01), 1);
  assert.equal(stepAtTime(log, 0.02 - 1e-12), 2, 'a t a rounding below step 2\'s is step 2');
  assert.equal(stepAtTime(log, 0.015), 1);
  assert.equal(stepAtTime(log, 5), 2, 'past its end: its last step');
  assert.equal(stepAtTime(log, -1), -1, 'before its start: none');
});

test('each pin\'s ghost at its recorded pose; none live, none for a diverged step', () => {
  const group = new THREE.Group();
  const ghosts = createGhosts(group);
  const a = logOf([[0, 0, 0, 0], [1, 1, 2, 0.5]]);
  const b = logOf([[0, 5, 5, 0], [1, null, null, null]]);
  ghosts.setPins([{ colour: '#ff0000', log: a }, { colour: '#00ff00', log: b }]);
  ghosts.place(0.01, 0.25);
  assert.deepEqual(ghosts.shown().map((g) => [g.colour, g.t, g.z[0], g.z[2], g.z[4]]), [['#ff0000', 0.01, 1, 2, 0.5]]);
  const [body] = group.children;
  assert.deepEqual([body.position.x, body.position.y, body.rotation.z], [1, 2, 0.5]);
  ghosts.place(null, 0.25);
  assert.deepEqual(ghosts.shown(), []);
  assert.ok(group.children.every((g) => !g.visible), 'live: every ghost hidden');
});
