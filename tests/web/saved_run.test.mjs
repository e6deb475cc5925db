// Opening a saved run (web/src/saved_run.js): both shapes it comes in, and what is wrong with a bad file.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseSavedRun } from '../../web/src/replay/saved_run.js';

const row6 = (x) => [x, 0, 2 * x, 0, 0, 0];
// A POST /api/runs result: N+1 states, N controls.
const result = { spec: { model: { arm: 0.2 } }, t: [0, 0.01, 0.02], z: [row6(0), row6(1), row6(2)], u: [[1, 2], [3, 4]], z_des: [row6(0), row6(0), row6(0)] };

test('a POST /api/runs result: steps numbered from 0, the last one without control', () => {
  const { log, spec, name } = parseSavedRun(JSON.stringify(result), 'run.json');
  assert.equal(name, 'run.json');
  assert.deepEqual(spec, result.spec);
  assert.deepEqual(log.n, [0, 1, 2]);
  assert.deepEqual(log.z[2], [0, 2, 4]);
  assert.deepEqual(log.u[1], [2, 4, null]);
});

test('the dashboard\'s export: its step numbers kept', () => {
  const exported = { ...result, n: [40, 41, 42], u: [[1, 2], [3, 4], [5, 6]], dropped: 0, solver: null };
  const { log } = parseSavedRun(JSON.stringify(exported), 'export.json');
  assert.deepEqual(log.n, [40, 41, 42]);
  assert.deepEqual(log.u[0], [1, 3, 5]);
});

test('a bad file: an error naming the file and what is wrong', () => {
  const bad = (body, pattern) => assert.throws(() => parseSavedRun(typeof body === 'string' ? body : JSON.stringify(body), 'f.json'), pattern);
  bad('{"t": [0', /^Error: f\.json is not JSON/);
  bad([1, 2], /f\.json: it is not a quadlab run/);
  bad({ hello: 1 }, /f\.json: it has no t and z/);
  bad({ ...result, t: [] }, /holds no steps/);
  bad({ ...result, t: [0, 0.02, 0.01] }, /t\[2\] \(0\.01\) does not rise after t\[1\] \(0\.02\)/);
  // The first entry has nothing before it: it is named alone, not "after t[-1]".
  bad({ ...result, t: ['0', 0.01, 0.02] }, /t\[0\] is not a number$/);
  bad({ ...result, t: [0, null, 0.02] }, /t\[1\] is not a number$/);
  bad({ ...result, z: [row6(0), row6(1)] }, /z should be 3 rows/);
  bad({ ...result, z: [row6(0), [1, 2], row6(2)] }, /z\[1\] is not a row of 6 numbers/);
  bad({ ...result, u: [[1, 2]] }, /u should be 3 or 2 rows/);
  bad({ ...result, u: [[1, 'x'], [1, 2]] }, /u\[0\] is not a row of 2 numbers/);
  bad({ ...result, n: [0, 0, 1] }, /n\[1\] \(0\) does not rise after n\[0\] \(0\)/);
  bad({ ...result, spec: 3 }, /spec is not an object/);
});
