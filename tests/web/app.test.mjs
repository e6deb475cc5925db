// The page state's transitions: hand-made event sequences, and inputs that stay as they were.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  createApp, patchAccepted, planArrived, planRendered, runArrived, solverProgress, specEdited, starting,
} from '../../web/src/live/app.js';
import { deepFreeze } from './freeze.mjs';

const plan = (revision, status = 'converged') => ({
  revision, controller: 'ilqr', solver: { status, iterations: 40, cost: revision, solve_ms: 3, cost_history: [2, 1] },
});

test('the state holds the fields the browser tests read through window.__quadlab.app', () => {
  const app = createApp();
  for (const key of ['scenario', 'speed', 'overrides', 'plan', 'run']) assert.ok(key in app, key);
  assert.deepEqual(app.metrics, { planLatency: [], firstFrameMs: null, fps: 0, solverEvents: 0, frameEvents: 0 });
});

test('starting a session forgets the old plan, run and charts, and the charts redraw', () => {
  let app = planArrived(createApp(), plan(2)).app;
  app = deepFreeze({ ...app, run: { status: 'running' } });
  const next = starting(app, { scenario: 'flip', overrides: { horizon: 9 }, speed: 2 });
  assert.deepEqual([next.scenario, next.overrides, next.speed, next.plan, next.run], ['flip', { horizon: 9 }, 2, null, null]);
  assert.deepEqual([next.cost.iterations, next.solves.n], [[], []]);
  assert.ok(next.cost.version > app.cost.version && next.solves.version > app.solves.version);
});

test('a plan that did not converge is announced once per revision', () => {
  const initial = createApp();
  let app = initial;
  const warnings = [];
  for (const p of [plan(1, 'max_iterations'), plan(1, 'max_iterations'), plan(2), plan(3, 'diverged')]) {
    const out = planArrived(app, deepFreeze(p));
    app = out.app;
    warnings.push(out.warning);
  }
  assert.deepEqual(warnings, [
    'ilqr did not converge (revision 1): max_iterations after 40 iterations', null, null,
    'ilqr did not converge (revision 3): diverged after 40 iterations',
  ]);
  assert.deepEqual(app.solves.n, [1, 2, 3]);
  assert.equal(initial.warned.size, 0, 'the announced revisions are a new set, not the input\'s');
});

test('solver events are counted and grow the cost chart', () => {
  const app = deepFreeze(createApp());
  const next = solverProgress(solverProgress(app, { revision: 1, iteration: 0, cost: 9 }), { revision: 1, iteration: 1, cost: 4 });
  assert.equal(next.metrics.solverEvents, 2);
  assert.deepEqual(next.cost.costs, [9, 4]);
  assert.equal(app.metrics.solverEvents, 0);
});

test('an accepted edit: overrides merge, the URL\'s speed follows, latency is tagged with the scenario', () => {
  let app = deepFreeze({ ...createApp(), scenario: 'flip', overrides: { controller: { R: [1, 1] } }, plan: plan(4) });
  let out = patchAccepted(app, { spec: { controller: { Q: [1, 1, 1, 1, 1, 1] } } }, 5, 1000);
  assert.deepEqual(out.app.overrides, { controller: { R: [1, 1], Q: [1, 1, 1, 1, 1, 1] } });
  assert.equal(out.pending, true, 'revision 5 is newer than the plan held (4)');
  assert.equal(patchAccepted({ ...app, plan: plan(5) }, { spec: {} }, 5, 1000).pending, false, 'its plan came first');
  app = planRendered(out.app, 5, 1250);
  assert.deepEqual(app.metrics.planLatency, [{ scenario: 'flip', revision: 5, ms: 250 }]);
  out = patchAccepted(app, { speed: 2 }, 6, 1300);
  assert.deepEqual([out.app.speed, out.pending, out.app.overrides], [2, false, app.overrides], 'a speed change waits for no plan');
});

test('a panel edit shows in the spec at once and in the overrides only once accepted', () => {
  const app = deepFreeze({ ...createApp(), spec: { controller: { type: 'lqr', u_max: null } } });
  const next = specEdited(app, { controller: { u_max: 6 } });
  assert.deepEqual(next.spec, { controller: { type: 'lqr', u_max: 6 } });
  assert.deepEqual(next.overrides, {});
});

test('MPC re-plans stopped at their iteration budget are no warning; a diverged one is', () => {
  const mpc = (revision, status, startStep) => deepFreeze({ ...plan(revision, status), controller: 'mpc', start_step: startStep });
  let app = createApp();
  const warnings = [];
  for (const p of [mpc(1, 'max_iterations', 0), mpc(1, 'max_iterations', 5), mpc(1, 'diverged', 10)]) {
    const out = planArrived(app, p);
    app = out.app;
    warnings.push(out.warning);
  }
  assert.deepEqual(warnings, [null, null, 'mpc did not converge (revision 1): diverged after 40 iterations']);
  assert.deepEqual(app.solves.n, [1, 2, 3], 'each re-plan of the window is a point');
});

test('status events: the run is kept, and "lost" is announced once until a new session', () => {
  let app = deepFreeze({ ...createApp(), spec: { controller: { type: 'lqr' } } });
  const notices = [];
  for (const run of [{ step: 10, tracking: 'on_plan' }, { step: 90, tracking: 'lost', tracking_error: 12 }, { step: 150, tracking: 'lost' }]) {
    const out = runArrived(app, deepFreeze({ status: 'running', ...run }));
    app = out.app;
    notices.push(out.lost);
  }
  assert.deepEqual(notices, [null, 'The vehicle left its plan by 12 m: LQR cannot fly this reference; try iLQR or MPC, or reset', null]);
  assert.equal(app.run.step, 150);
  app = starting(app, { scenario: 'hover', overrides: {}, speed: 1 });
  assert.ok(runArrived(app, { status: 'running', step: 200, tracking: 'lost' }).lost, 'a new session is a new episode');
});
