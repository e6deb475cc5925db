// The panel's typed values against what the server takes (docs/API.md "Ranges"): outside is an
// error naming the field, never a silent clamp or snap (issue 30, defect 6).
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { BOUNDS, limitsError, parseBounded } from '../../web/src/panel/field_bounds.js';

const refused = (key, text) => {
  const out = parseBounded(text, BOUNDS[key]);
  assert.ok(out.error, `${key} "${text}" must be refused, got ${JSON.stringify(out)}`);
  assert.ok(out.error.startsWith(BOUNDS[key].field), `the error names the field: ${out.error}`);
  return out.error;
};
const taken = (key, text, value) => assert.deepEqual(parseBounded(text, BOUNDS[key]), { value }, `${key} "${text}"`);

test('the defects of issue 30: each is refused with its field, not changed', () => {
  assert.match(refused('magnitude', '-1'), /disturbance\.magnitude: -1 is outside .*\[0, 1000000\]/);
  assert.match(refused('period', '0'), /^disturbance\.period_steps: 0 is outside what the server takes \(a whole number ≥ 1\)$/);
  assert.match(refused('mpc_horizon', '1e9'), /controller\.mpc\.horizon: 1e9 is outside .*\[0, 100000\]/);
  assert.match(refused('targetX', 'NaN'), /target x: "NaN" is not a number/);
  assert.match(refused('seed', '1.5'), /disturbance\.seed: 1\.5 is not a whole number/);
  assert.match(limitsError(8, 6), /^controller\.u_min: 8 N is above u max \(6 N\)/);
});

test('what the server takes is taken exactly: no snapping to a slider step, no clamping to its ends', () => {
  taken('period', '1', 1);
  taken('period', '7', 7);
  taken('magnitude', '0', 0);
  taken('magnitude', '12.5', 12.5);
  taken('magnitude', '1e6', 1e6);
  taken('mpc_horizon', '100000', 100000);
  taken('mpc_horizon', '0', 0);
  taken('mpc_horizon', '35', 35);
  taken('seed', '20000', 20000);
  taken('seed', '0', 0);
  taken('targetTheta', '-3.14159', -3.14159);
  taken('uMin', '-2.5', -2.5);
  assert.equal(limitsError(6, 6), null);
  assert.match(limitsError(6, 5, 'u_max'), /^controller\.u_max: 5 N is below u min \(6 N\)/);
  assert.equal(limitsError(0, 6), null);
});

test('the edges: just outside each bound, non-numbers, infinities', () => {
  refused('mpc_horizon', '100001');
  refused('mpc_replan_every', '0');
  refused('mpc_max_iterations', '1001');
  refused('mpc_delay_steps', '-1');
  refused('magnitude', '1000000.1');
  refused('targetY', '-1000001');
  refused('seed', '-1');
  refused('seed', '9007199254740992');
  for (const text of ['', ' ', '0x10', 'abc', '1,5', 'Infinity']) refused('magnitude', text);
  refused('uMax', '1e400');
});
