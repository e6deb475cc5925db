// Wires the page together: the URL's settings → a live session → its events into the run log,
// the page state (app.js), the scene, the plots and the status bar; panel edits and dragged
// targets → coalesced PATCHes; the timeline replays the run so far or a saved run (replay_view.js).
// The CSS comes in this order, so the cascade is the one the page was drawn with.
import './live/page.css';
import './scene/scene.css';
import './charts/charts.css';
import './panel/panel.css';
import './sweep/sweep.css';
import './replay/timeline.css';
import './pins/pins.css';
import * as api from './core/api.js';
import {
  createApp, patchAccepted, planArrived, planRendered, runArrived, solverProgress, specEdited, starting, withMetrics,
} from './live/app.js';
import { targetPatch } from './scene/target_drag.js';
import { Session } from './live/session.js';
import { RunLog } from './core/state.js';
import { mergeSpec } from './core/spec.js';
import { negativeThrust, negativeThrustText, thrustLines } from './scene/thrust.js';
import { specBounds } from './scene/bounds.js';
import { inside, planBounds, union } from './scene/view_fit.js';
import { afterStartFailure } from './core/retry.js';
import * as scene from './scene/scene.js';
import * as plots from './charts/plots.js';
import * as gui from './panel/gui.js';
import * as status from './live/status.js';
import { copyLink, linkedStart, readUrlState, writeUrlState } from './live/url.js';
import { exportRun } from './replay/export.js';
import * as sweepPanel from './sweep/sweep_panel.js';
import { keyCommand, replayKey } from './live/keys.js';
import * as replayView from './replay/replay_view.js';
import * as lqrInfo from './panel/lqr_info.js';
import * as pinView from './pins/pin_view.js';
import { PlanHistory } from './replay/plan_history.js';

const log = new RunLog();
const plans = new PlanHistory(); // the live run's plans, for its replay
let plansEpoch = log.epoch;
let livePath = null; // the newest plan's path (rows of the state): the live view draws it
let app = createApp();

// The run started over (the log's epoch moved on): the newest plan flies from step 0.
function followEpoch() {
  if (log.epoch === plansEpoch) return;
  plansEpoch = log.epoch;
  plans.restart();
}

const session = new Session({
  view: (view) => {
    // A PATCH's or command's answer is the newest run state: frames show it until the next status event.
    const { spec: _spec, ...run } = view; // the run state without the spec
    const changed = run.status !== app.run?.status;
    app = { ...app, run };
    status.showRun(run, log.dropped);
    if (changed) refreshPlots();
  },
  frame: onFrame,
  plan: onPlan,
  solver: (ev) => {
    app = solverProgress(app, ev);
    status.showSolving(ev);
    refreshPlots();
  },
  status: (run) => {
    const changed = run.status !== app.run?.status;
    const { app: next, lost } = runArrived(app, run);
    app = next;
    status.showRun(run, log.dropped);
    if (lost) status.toast('error', lost).classList.add('toast-lost');
    if (changed) refreshPlots(); // rolling window while flying, whole run otherwise
  },
  serverError: (e) => status.toast('error', `Re-solve of revision ${e.revision} failed: ${e.message}`),
  connection: (state) => {
    if (state === 'open') log.expectReplay();
    status.setConnection(state);
  },
  failure: onFailure,
  patched: (patch, revision, editTime, view) => {
    const accepted = patchAccepted(app, patch, revision, editTime);
    app = accepted.app;
    saveUrl();
    if (accepted.pending) status.showPending(revision); // the plan may be on screen already
    // A new controller type brings settings the panel has not seen (controller.mpc's defaults).
    if (patch.spec?.controller?.type && !session.pending) showSpec(view.spec);
  },
});

// While replaying, the charts show the replayed run whole (its cursor at the shown t).
function refreshPlots() {
  const shown = replayView.shownRun();
  const live = !shown && (app.run?.status === 'running' || app.run?.status === 'holding'); // the hold law flies too
  const controller = app.spec?.controller?.type ?? app.plan?.controller;
  const limits = thrustLines(shown ? shown.spec : app.spec);
  plots.update({ log: shown?.log ?? log, live, limits, cost: app.cost, solves: app.solves, controller, overlay: pinView.overlay() });
}

// The link: the settings and the pins (once a session runs, so it names the scenario shown).
function saveUrl() {
  if (app.spec) writeUrlState({ ...app, pins: pinView.links() });
}

// After the log was cleared: an empty trail and charts.
function redrawRun() {
  if (!replayView.replaying()) scene.showTrail(log);
  refreshPlots();
}

// Back from a replay: the live vehicle and trail (and, after a saved run, the session's model and reference).
function showLive(afterFile) {
  if (afterFile && app.spec) {
    scene.setVehicleModel(app.spec.model.arm);
    scene.showReference(app.spec);
    scene.frame(specBounds(app.spec));
  }
  const last = log.last;
  if (last) scene.showVehicle(last.z, last.u, last.zDes);
  scene.showTrail(log);
  if (livePath) scene.showPlanPath(livePath);
}

// The circle loops (on_end: loop): t starts again at 0 and the trail and charts restart, so say so.
let lap = 1;
function onFrame(frame) {
  app = withMetrics(app, { frameEvents: app.metrics.frameEvents + 1 });
  const restarts = log.unaskedRestarts;
  log.add(frame);
  followEpoch();
  if (log.unaskedRestarts > restarts) announceRestart();
  const last = log.last;
  if (!last) return;
  // Recording goes on while replaying; only the scene keeps the replayed pose.
  if (!replayView.replaying()) {
    scene.showVehicle(last.z, last.u, last.zDes);
    scene.showTrail(log);
  }
  refreshPlots();
  replayView.liveFrame();
  // Status events come about once a second; the clock in the bar follows the frames.
  if (app.run) status.showRun({ ...app.run, t: last.t, step: last.n }, log.dropped);
}

// "fit view": the reference, the plan and the vehicle, whatever the user panned to.
function fitView() {
  const last = log.last;
  const vehicle = last && [last.z[0], last.z[2], last.z[0], last.z[2]];
  scene.frame(union(app.spec && specBounds(app.spec), planBounds(app.plan), vehicle) ?? [-1, -1, 1, 1]);
}

// An edit's new plan (or a moved target) that leaves the view is framed again; not while the user
// holds a button on the scene (a target drag would slide under the pointer), follows the
// vehicle, or replays; an MPC window of the same revision moves nothing.
let pointerHeld = false;
function fitIfOutside(plan, previous) {
  if (pointerHeld || scene.following() || replayView.replaying() || plan.revision === previous?.revision) return;
  const wanted = union(app.spec && specBounds(app.spec), planBounds(plan));
  if (wanted && !inside(wanted, scene.viewBox(), 0.2)) fitView();
}

function announceRestart() {
  const loops = app.spec?.on_end === 'loop';
  lap = loops ? lap + 1 : 1;
  status.toast('info', loops
    ? `Lap ${lap}: the run reached its horizon and loops (on_end: loop), so t starts again at 0 and the trail and charts restart.`
    : 'The run started over (reset from elsewhere): t is back at 0.');
}

function onPlan(plan) {
  const previous = app.plan;
  const { app: next, warning } = planArrived(app, plan);
  app = next;
  followEpoch();
  plans.add(plan);
  // While replaying, the scene shows the plan in force at the replayed step (replay_view.js).
  if (plan.z?.length) livePath = plan.z;
  if (plan.z?.length && !replayView.replaying()) scene.showPlan(plan);
  fitIfOutside(plan, previous);
  status.showSolver(plan);
  if (warning) status.toast('warn', warning);
  const negative = negativeThrust(plan);
  status.showThrustWarning(negative && negativeThrustText(negative), () => gui.limitThrust(0));
  lqrInfo.show(app.spec, plan);
  refreshPlots();
}

// The panel, the reference and the thrust lines show this spec.
function showSpec(spec, panel = {}) {
  app = { ...app, spec };
  gui.load(spec, panel);
  if (!replayView.showingFile()) scene.showReference(spec); // a saved run shows its own
  refreshPlots();
}

async function onFailure(err, what) {
  status.toast('error', status.describe(err, what));
  if (err.code === 'not_found') return start(app.scenario, app.overrides, app.speed); // session lost
  // A rejected edit changed nothing on the server: show the server's truth again.
  try {
    showSpec((await api.getSession(session.id)).spec);
  } catch (e) {
    status.toast('error', status.describe(e, 'could not reload the session'));
  }
}

// A shift+click aims from the vehicle drawn; while replaying that is not the live one.
function onPush(impulse) {
  if (replayView.replaying()) status.toast('info', 'Pushes act on the live run: "Back to live" first.');
  else session.command('push', impulse);
}

async function start(scenario, overrides, speed) {
  app = starting(app, { scenario, overrides, speed });
  lap = 1;
  status.showThrustWarning(null);
  log.clear();
  plans.clear();
  livePath = null;
  redrawRun();
  let view;
  try {
    view = await session.start(mergeSpec({ scenario }, overrides), speed);
  } catch (err) {
    status.toast('error', status.describe(err, `could not start ${scenario}`));
    const next = afterStartFailure(err, overrides);
    if (next.retry === 'same') setTimeout(() => start(scenario, overrides, speed), next.delayMs);
    if (next.retry === 'defaults') start(scenario, {}, speed); // a bad link: fall back to defaults
    return;
  }
  if (!view) return; // overtaken by a newer start
  if (!replayView.showingFile()) scene.setVehicleModel(view.spec.model.arm);
  // The first plan may have come (and been framed) while the session started: keep it in view.
  scene.frame(union(specBounds(view.spec), planBounds(app.plan)));
  showSpec(view.spec, { scenario, speed, fresh: true });
  saveUrl();
}

async function runCommand(action) {
  if (action === 'reset') {
    log.markRestart();
    lap = 1;
  }
  const view = await session.command(action);
  // Paused, the new run may send no step yet: drop the old one now.
  if (view && action === 'reset' && log.afterResetAnswered(view.step)) redrawRun();
}

// Space, → and r (keys.js); a handled key does nothing else: a focused button (the panel's pause,
// just clicked) would press itself on the space's keyup, so that keyup is swallowed too.
let spaceTaken = false;
function onKey(event) {
  if (replayView.replaying() && onReplayKey(event)) return;
  const action = keyCommand(event, app.run?.status);
  if (!action || !session.id) return;
  event.preventDefault();
  if (event.key === ' ') spaceTaken = true;
  runCommand(action);
}

function onReplayKey(event) {
  const key = replayKey(event);
  if (!key) return false;
  event.preventDefault();
  if (key === 'toggle') {
    spaceTaken = true;
    replayView.toggle();
  } else {
    replayView.stepBy(key === 'forward' ? 1 : -1);
  }
  return true;
}

function onKeyUp(event) {
  if (event.key !== ' ' || !spaceTaken) return;
  spaceTaken = false;
  event.preventDefault();
}

// The Sweep tab takes the charts' place; a cell + seed opens as a new live session.
function initSweep() {
  const tab = document.querySelector('#tab-sweep');
  const [charts, panel] = ['#charts', '#sweep'].map((s) => document.querySelector(s));
  sweepPanel.init(panel, {
    base: () => ({ scenario: app.scenario, overrides: app.overrides, spec: app.spec, speed: app.speed }),
    open: (scenario, overrides) => start(scenario, overrides, app.speed),
    toast: status.toast,
  });
  tab.addEventListener('click', () => {
    const on = tab.getAttribute('aria-pressed') !== 'true';
    tab.setAttribute('aria-pressed', String(on));
    [charts.hidden, panel.hidden] = [on, !on];
    if (on) sweepPanel.shown();
  });
}

// Page-load stages as performance marks (the browser suite reports them: tests/e2e/figures.test.mjs).
const mark = (name) => performance.mark(`quadlab:${name}`);

async function main() {
  mark('main');
  status.init(document);
  scene.init(document.querySelector('#scene'), {
    onPush,
    onTargetDrag: (handle, x, y) => gui.editFromScene(targetPatch(app.spec, handle, x, y)),
    onPlanDrawn: (revision, time) => { app = planRendered(app, revision, time); },
    // The first streamed frame is on screen once the render after its pose has run.
    onVehicleDrawn: (time) => {
      if (app.metrics.firstFrameMs === null) mark('first-frame');
      app = withMetrics(app, { firstFrameMs: app.metrics.firstFrameMs ?? time });
    },
  });
  mark('scene');
  plots.init(document);
  mark('plots');
  document.querySelector('#fit-view').addEventListener('click', fitView);
  const sceneBox = document.querySelector('#scene');
  sceneBox.addEventListener('pointerdown', () => (pointerHeld = true));
  window.addEventListener('pointerup', () => (pointerHeld = false));
  replayView.init(document, {
    liveLog: log, liveSpec: () => app.spec, refresh: refreshPlots, showLive, toast: status.toast,
    fileShown: status.scopeToLive, planAt: (n) => plans.at(n),
  });
  gui.init(document.querySelector('#controls'), {
    scenario: (name) => start(name, {}, app.speed),
    patch: (spec) => {
      session.patch({ spec });
      app = specEdited(app, spec);
      if (!replayView.showingFile()) scene.showReference(app.spec);
      refreshPlots();
    },
    speed: (speed) => session.patch({ speed }),
    command: runCommand,
    push: (impulse) => session.command('push', impulse),
    follow: scene.setFollow,
    exportRun: async (kind) => {
      const warning = await exportRun(kind, log, app, session.id);
      if (warning) status.toast('warn', warning);
    },
    copyLink: async () => status.toast('info', await copyLink()),
    error: (message) => status.toast('error', message),
  });
  lqrInfo.init(gui.panel());
  pinView.init(document.querySelector('#pins'), {
    liveLog: log, app: () => app, refresh: refreshPlots, saveUrl, toast: status.toast,
  });
  initSweep();
  // Capture: lil-gui's buttons keep their keys from bubbling.
  window.addEventListener('keydown', onKey, true);
  window.addEventListener('keyup', onKeyUp, true);
  window.addEventListener('pagehide', () => {
    session.stop();
    sweepPanel.stop();
  });
  scene.sampleFps((fps) => { app = withMetrics(app, { fps }); });

  let wanted = { scenario: null, speed: 1, overrides: {} };
  try {
    wanted = readUrlState();
  } catch (err) {
    status.toast('error', err.message);
  }
  try {
    mark('wired');
    const { scenarios } = await api.scenarios();
    mark('scenarios');
    const names = scenarios.map((s) => s.name);
    gui.setScenarios(scenarios);
    const first = linkedStart(wanted, names);
    if (first.warning) status.toast('error', first.warning);
    await start(first.scenario, first.overrides, first.speed);
  } catch (err) {
    status.toast('error', status.describe(err, 'could not load the scenarios'));
  }
  // After the session's first solve: a link's pins flown again then do not queue behind it.
  pinView.restore(wanted.pins ?? null);
}

// Debug and test hooks: read-only views of what the page holds.
window.__quadlab = {
  get app() { return app; },
  get sessionId() { return session.id; },
  log, params: gui.params, pins: pinView.debug, sweep: sweepPanel.debug, worldToClient: scene.worldToClient, sceneStats: scene.stats,
  vehiclePose: scene.vehiclePose, planShown: scene.planShown, viewBox: scene.viewBox, chartZoom: plots.zoomed, replay: replayView.debug, lqrInfo: lqrInfo.debug,
  chartCursors: plots.cursors, plotLengths: plots.lengths, plotRanges: plots.xRanges, axisTitles: plots.axisTitles,
};

main();
