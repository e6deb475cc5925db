// The comparison figures computed in the page (web/src/run_metrics.js) against the server's own:
// the fixture is a POST /api/compare answer (tests/web/fixtures/compare_short.json, 300-step
// hover with pushes and thrust limits, and a 300-step scheduled flip), whose `table` the server
// computed in C++ from the same steps.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { runMetrics } from '../../web/src/pins/run_metrics.js';
import { logOfRun } from '../../web/src/replay/saved_run.js';

const fixture = JSON.parse(fs.readFileSync(new URL('./fixtures/compare_short.json', import.meta.url)));

const close = (got, want, what) => {
  const tol = 1e-9 * Math.max(1, Math.abs(want));
  assert.ok(Math.abs(got - want) <= tol, `${what}: ${got} vs the server's ${want}`);
};

for (const [scenario, { runs, table }] of Object.entries(fixture)) {
  test(`${scenario}: every variant's figures are the server's table row`, () => {
    for (const [i, run] of runs.entries()) {
      const row = table[i];
      const m = runMetrics(logOfRun(run), run.spec);
      const what = `${scenario} ${row.name}`;
      close(m.cost, row.cost, `${what} cost`);
      close(m.maxPositionError, row.max_position_error, `${what} max error`);
      close(m.rmsPositionError, row.rms_position_error, `${what} RMS error`);
      close(m.maxAbsU, row.max_abs_u, `${what} max |u|`);
      assert.equal(m.saturatedSteps, row.saturated_steps, `${what} saturated steps`);
      assert.equal(m.settleTime, row.settle_time, `${what} settle time`);
      assert.equal(m.steps, run.t.length);
    }
  });
}

test('the fixture covers saturation, a settle time and a run that never settles', () => {
  const rows = Object.values(fixture).flatMap((f) => f.table);
  assert.ok(rows.some((r) => r.saturated_steps > 0));
  assert.ok(rows.some((r) => r.settle_time !== null));
  assert.ok(rows.some((r) => r.settle_time === null));
});

test('a live run so far: its steps only, no terminal cost before the horizon', () => {
  const run = fixture.hover.runs[0];
  const log = logOfRun({ ...run, t: run.t.slice(0, 101), z: run.z.slice(0, 101), u: run.u.slice(0, 100), z_des: run.z_des.slice(0, 101) });
  const whole = runMetrics(logOfRun(run), run.spec);
  const part = runMetrics(log, run.spec);
  assert.equal(part.steps, 101);
  assert.ok(part.cost < whole.cost);
  assert.ok(part.maxPositionError <= whole.maxPositionError);
  // Steps past the horizon (a live run holding) do not count.
  const longer = { ...run.spec, horizon: 100 };
  assert.equal(runMetrics(logOfRun(run), longer).steps, 101);
  assert.equal(runMetrics({ length: 0, n: [] }, run.spec), null);
});

test('a thrust limit written as one number (the panel\'s edit) holds for both rotors', () => {
  const run = fixture.hover.runs[0];
  const { u_min: [lo], u_max: [hi] } = run.spec.controller;
  const scalar = { ...run.spec, controller: { ...run.spec.controller, u_min: lo, u_max: hi } };
  assert.deepEqual(runMetrics(logOfRun(run), scalar), runMetrics(logOfRun(run), run.spec));
});
