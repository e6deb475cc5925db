// Wires the page together: the URL's settings → a live session → its events into the run log,
// the scene, the plots and the status bar; panel edits → coalesced PATCHes.
import './style.css';
import * as api from './api.js';
import { Session } from './session.js';
import { mergeSpec } from './spec.js';
import { afterStartFailure } from './retry.js';
import { thrustLines } from './thrust.js';
import { specBounds } from './bounds.js';
import { RunLog } from './state.js';
import * as scene from './scene.js';
import * as plots from './plots.js';
import * as gui from './gui.js';
import * as status from './status.js';
import { readUrlState, writeUrlState } from './url.js';
import { toCsv, toJson, download } from './export.js';

const log = new RunLog();
const app = {
  scenario: 'hover',
  speed: 1,
  overrides: {}, // accepted edits on top of the scenario defaults: what the URL stores
  spec: null, // the session's resolved spec
  plan: null,
  run: null, // the latest status event
  cost: { version: 0, revision: null, iterations: [], costs: [] },
  solves: { version: 0, revisions: [], ms: [] },
  edits: new Map(), // revision → time of the edit that produced it (for the latency figure)
  drawn: { revision: -1, time: 0 }, // the newest plan on screen
  warned: new Set(), // revisions whose non-converged status was already announced
  metrics: { planLatency: [], firstFrameMs: null, fps: 0, solverEvents: 0, frameEvents: 0 },
};

const session = new Session({
  view: (view) => status.showRun(view, log.dropped),
  frame: onFrame,
  plan: onPlan,
  solver: onSolver,
  status: onStatus,
  serverError: (e) => status.toast('error', `Re-solve of revision ${e.revision} failed: ${e.message}`),
  connection: (state) => {
    if (state === 'open') log.expectReplay();
    status.setConnection(state);
  },
  failure: onFailure,
  patched: onPatched,
});

function refreshPlots() {
  const live = app.run?.status === 'running';
  plots.update({ log, live, limits: thrustLines(app.spec), cost: app.cost, solves: app.solves });
}

// After the log was cleared: an empty trail and charts.
function redrawRun() {
  scene.showTrail(log);
  refreshPlots();
}

function onFrame(frame) {
  app.metrics.frameEvents++;
  log.add(frame);
  const last = log.last;
  if (!last) return;
  scene.showVehicle(last.z, last.u, last.zDes);
  scene.showTrail(log);
  refreshPlots();
  // Status events come about once a second; the clock in the bar follows the frames.
  if (app.run) status.showRun({ ...app.run, t: last.t, step: last.n }, log.dropped);
}

// A speed-only PATCH re-announces the flying plan under the new revision: not a new solve.
const sameSolve = (a, b) => a && a.cost === b.cost && a.solve_ms === b.solve_ms && a.iterations === b.iterations;

function onPlan(plan) {
  const resent = sameSolve(app.plan?.solver, plan.solver);
  app.plan = plan;
  if (plan.z?.length) scene.showPlan(plan);
  const history = plan.solver.cost_history ?? [];
  app.cost = { version: app.cost.version + 1, revision: plan.revision, iterations: history.map((_, i) => i), costs: history };
  // One point per revision: a reconnect resends the current plan.
  const { revisions, ms } = app.solves;
  if (revisions.at(-1) === plan.revision) ms[ms.length - 1] = plan.solver.solve_ms;
  else if (!resent && !(revisions.at(-1) > plan.revision)) {
    revisions.push(plan.revision);
    ms.push(plan.solver.solve_ms);
  }
  app.solves.version++;
  status.showSolver(plan);
  if (plan.solver.status !== 'converged' && !app.warned.has(plan.revision)) {
    app.warned.add(plan.revision);
    status.toast('warn', `${plan.controller} did not converge (revision ${plan.revision}): ${plan.solver.status} after ${plan.solver.iterations} iterations`);
  }
  refreshPlots();
}

// Live iLQR progress: the cost chart grows while the solver works.
function onSolver(ev) {
  app.metrics.solverEvents++;
  if (ev.revision !== app.cost.revision || ev.iteration <= (app.cost.iterations.at(-1) ?? -1)) {
    app.cost = { version: app.cost.version, revision: ev.revision, iterations: [], costs: [] };
  }
  app.cost.iterations.push(ev.iteration);
  app.cost.costs.push(ev.cost);
  app.cost.version++;
  status.showSolving(ev);
  refreshPlots();
}

function onStatus(run) {
  const changed = run.status !== app.run?.status;
  app.run = run;
  status.showRun(run, log.dropped);
  if (changed) refreshPlots(); // rolling window while running, whole run otherwise
}

function onPlanDrawn(revision, time) {
  app.drawn = { revision, time };
  for (const [rev, editTime] of app.edits) {
    if (rev > revision) continue;
    app.metrics.planLatency.push({ scenario: app.scenario, revision: rev, ms: time - editTime });
    app.edits.delete(rev);
  }
}

function onPatched(patch, revision, editTime) {
  if (patch.spec) app.overrides = mergeSpec(app.overrides, patch.spec);
  if (patch.speed) app.speed = patch.speed;
  writeUrlState(app);
  if (!patch.spec) return;
  // The plan may have been drawn before the PATCH's answer arrived.
  if (app.plan && app.plan.revision < revision) status.showPending(revision);
  if (app.drawn.revision >= revision) {
    app.metrics.planLatency.push({ scenario: app.scenario, revision, ms: app.drawn.time - editTime });
  } else {
    app.edits.set(revision, editTime);
  }
}

async function onFailure(err, what) {
  status.toast('error', status.describe(err, what));
  if (err.code === 'not_found') return start(app.scenario, app.overrides, app.speed); // session lost
  // A rejected edit changed nothing on the server: show the server's truth again.
  try {
    const view = await api.getSession(session.id);
    app.spec = view.spec;
    gui.load(view.spec);
    scene.showReference(view.spec);
    refreshPlots();
  } catch (e) {
    status.toast('error', status.describe(e, 'could not reload the session'));
  }
}

async function start(scenario, overrides, speed) {
  Object.assign(app, { scenario, overrides, speed, plan: null, run: null });
  app.cost = { version: app.cost.version + 1, revision: null, iterations: [], costs: [] };
  app.solves = { version: app.solves.version + 1, revisions: [], ms: [] };
  app.edits.clear();
  app.drawn = { revision: -1, time: 0 };
  log.clear();
  redrawRun();
  try {
    const view = await session.start(mergeSpec({ scenario }, overrides), speed);
    if (!view) return; // overtaken by a newer start
    app.spec = view.spec;
  } catch (err) {
    status.toast('error', status.describe(err, `could not start ${scenario}`));
    const next = afterStartFailure(err, overrides);
    if (next.retry === 'same') setTimeout(() => start(scenario, overrides, speed), next.delayMs);
    if (next.retry === 'defaults') start(scenario, {}, speed); // a bad link: fall back to defaults
    return;
  }
  gui.load(app.spec, { scenario, speed, fresh: true });
  scene.setVehicleModel(app.spec.model.arm);
  scene.showReference(app.spec);
  scene.frame(specBounds(app.spec));
  writeUrlState(app);
  refreshPlots();
}

function pushRandom() {
  // 1 m/s in a random direction: enough to see the controller recover.
  const a = Math.random() * 2 * Math.PI;
  session.command('push', [Math.cos(a), Math.sin(a), 0]);
}

function exportRun(kind) {
  const name = `quadlab-${app.scenario}-${new Date().toISOString().replace(/[:.]/g, '-')}`;
  if (kind === 'csv') download(`${name}.csv`, toCsv(log), 'text/csv');
  else download(`${name}.json`, toJson(log, app), 'application/json');
}

async function copyLink() {
  try {
    await navigator.clipboard.writeText(window.location.href);
    status.toast('info', 'Link copied: it reopens this run with these settings.');
  } catch {
    status.toast('info', `Copy this link: ${window.location.href}`);
  }
}

function sampleFps() {
  let last = scene.stats().renders;
  setInterval(() => {
    const now = scene.stats().renders;
    app.metrics.fps = now - last;
    last = now;
  }, 1000);
}

async function main() {
  status.init(document);
  window.addEventListener('error', (e) => status.toast('error', `Unexpected error: ${e.message}`));
  window.addEventListener('unhandledrejection', (e) => status.toast('error', `Unexpected error: ${e.reason?.message ?? e.reason}`));

  scene.init(document.querySelector('#scene'), { onPush: (impulse) => session.command('push', impulse),
    onPlanDrawn,
    // The first streamed frame is on screen once the render after its pose has run.
    onVehicleDrawn: (time) => { app.metrics.firstFrameMs ??= time; },
  });
  plots.init(document);
  gui.init(document.querySelector('#controls'), {
    scenario: (name) => start(name, {}, app.speed),
    patch: (spec) => {
      session.patch({ spec });
      app.spec = mergeSpec(app.spec, spec); // the edit shows at once; a rejected one reloads the server's
      scene.showReference(app.spec);
      refreshPlots();
    },
    speed: (speed) => session.patch({ speed }),
    command: async (action) => {
      if (action === 'reset') log.markRestart();
      const view = await session.command(action);
      // Paused, the new run may send no step yet: drop the old one now.
      if (view && action === 'reset' && log.afterResetAnswered(view.step)) redrawRun();
    },
    push: pushRandom,
    follow: scene.setFollow,
    exportRun,
    copyLink,
  });
  window.addEventListener('pagehide', () => session.stop());
  sampleFps();

  let wanted = { scenario: null, speed: 1, overrides: {} };
  try {
    wanted = readUrlState();
  } catch (err) {
    status.toast('error', err.message);
  }
  try {
    const { scenarios } = await api.scenarios();
    gui.setScenarios(scenarios.map((s) => s.name));
    const names = scenarios.map((s) => s.name);
    if (wanted.scenario && !names.includes(wanted.scenario)) {
      status.toast('error', `Unknown scenario "${wanted.scenario}" in the link; showing ${names[0]}.`);
      wanted = { ...wanted, scenario: null, overrides: {} };
    }
    await start(wanted.scenario ?? (names.includes('hover') ? 'hover' : names[0]), wanted.overrides, wanted.speed);
  } catch (err) {
    status.toast('error', status.describe(err, 'could not load the scenarios'));
  }
}

// Debug and test hooks: read-only views of what the page holds.
window.__quadlab = {
  app,
  log,
  get sessionId() {
    return session.id;
  },
  params: gui.params,
  worldToClient: scene.worldToClient,
  sceneStats: scene.stats,
  plotLengths: plots.lengths,
};

main();
