// The live page's state and every reaction to it: the session's events into the run log and the
// page state (app.js), then the scene, the charts and the status bar; panel edits, dragged targets
// and keys into the session. main.js hands these functions to the modules that call them.
// All that changes lives in `page` (and the two logs); only this module changes it.
import * as api from '../core/api.js';
import { RunLog } from '../core/state.js';
import { mergeSpec } from '../core/spec.js';
import { afterStartFailure } from '../core/retry.js';
import {
  createApp, patchAccepted, planArrived, planRendered, runArrived, solverProgress, specEdited, starting, withMetrics,
} from './app.js';
import { Session } from './session.js';
import { referenceError } from './tracking.js';
import { holdingChangeText, homeBox, lostEnded } from './framing.js';
import * as status from './status.js';
import { keyCommand, replayKey } from './keys.js';
import { copyLink as copyPageLink, writeUrlState } from './url.js';
import { targetPatch } from '../scene/target_drag.js';
import { negativeThrust, negativeThrustText, thrustLines } from '../scene/thrust.js';
import { specBounds } from '../scene/bounds.js';
import { inside, planBounds, union } from '../scene/view_fit.js';
import * as scene from '../scene/scene.js';
import * as plots from '../charts/plots.js';
import * as gui from '../panel/gui.js';
import * as lqrInfo from '../panel/lqr_info.js';
import { exportRun as exportLog } from '../replay/export.js';
import * as replayView from '../replay/replay_view.js';
import { PlanHistory } from '../replay/plan_history.js';
import * as pinView from '../pins/pin_view.js';

/** The live run's steps, and its plans by start step (for its replay). */
export const log = new RunLog();
export const plans = new PlanHistory();

const page = {
  app: createApp(),
  plansEpoch: log.epoch, // the log's epoch the plans belong to
  livePath: null, // the newest plan's path (rows of the state): the live view draws it
  lap: 1, // the circle's lap (on_end: loop)
  pointerHeld: false, // a button is down on the scene
  spaceTaken: false, // a handled space's keyup is swallowed too
  lostToast: null, // this lost episode's notice, while on screen
};

/** The page state (app.js), read-only for everyone else. */
export const app = () => page.app;

// The run started over (the log's epoch moved on): the newest plan flies from step 0.
function followEpoch() {
  if (log.epoch === page.plansEpoch) return;
  page.plansEpoch = log.epoch;
  plans.restart();
}

const session = new Session({
  view: (view) => {
    // A PATCH's or command's answer is the newest run state: frames show it until the next status event.
    const { spec: _spec, ...run } = withReference(view); // the run state without the spec
    const changed = run.status !== page.app.run?.status;
    page.app = { ...page.app, run };
    status.showRun(run, log.dropped);
    if (changed) refreshPlots();
  },
  frame: onFrame,
  plan: onPlan,
  solver: (ev) => {
    page.app = solverProgress(page.app, ev);
    status.showSolving(ev);
    refreshPlots();
  },
  status: (event) => {
    const run = withReference(event);
    const before = page.app.run;
    const changed = run.status !== before?.status;
    const { app: next, lost } = runArrived(page.app, run);
    page.app = next;
    status.showRun(run, log.dropped);
    if (lostEnded(before, run)) endLostEpisode(true);
    if (lost) showLostNotice(lost);
    if (changed) refreshPlots(); // rolling window while flying, whole run otherwise
  },
  serverError: (e) => status.toast('error', `Re-solve of revision ${e.revision} failed: ${e.message}`),
  connection: (state) => {
    if (state === 'open') log.expectReplay();
    status.setConnection(state);
  },
  failure: onFailure,
  patched: (patch, revision, editTime, view) => {
    const accepted = patchAccepted(page.app, patch, revision, editTime);
    page.app = accepted.app;
    saveUrl();
    if (accepted.pending) status.showPending(revision); // the plan may be on screen already
    // A new controller type brings settings the panel has not seen (controller.mpc's defaults).
    if (patch.spec?.controller?.type && !session.pending) showSpec(view.spec);
    if (patch.spec?.controller?.type) controllerChanged(patch.spec.controller.type, view);
  },
});

// The run as the pill shows it: the server's status with the page's distance from the reference
// at the newest step (the server's tracking_error is from the flying plan).
function withReference(run) {
  const last = log.last;
  return { ...run, referenceError: last ? referenceError(last.z, last.zDes) : null };
}

// The view frames the reference (and the vehicle where it is), unless the user follows the
// vehicle or replays a run.
function frameHome(withVehicle) {
  if (scene.following() || replayView.replaying()) return;
  scene.frame(homeBox(page.app.spec, withVehicle ? log.last?.z : null));
}

function showLostNotice(text) {
  page.lostToast = status.toast('error', text);
  page.lostToast.classList.add('toast-lost');
}

// A lost episode is over (a reset, the vehicle back, another controller): its notice goes, and
// the view that grew around the lost vehicle frames the run again.
function endLostEpisode(withVehicle) {
  page.lostToast?.remove();
  page.lostToast = null;
  frameHome(withVehicle);
}

// Another controller flies from here: a new episode. Past the horizon nothing re-plans (the
// server flies its hold law): the page says so rather than show a plan that changes nothing.
function controllerChanged(type, view) {
  page.app = { ...page.app, tracking: { step: view.step ?? -1, announced: false } };
  endLostEpisode(true);
  if (view.status === 'holding') status.toast('warn', holdingChangeText(type));
}

/** The live session's id (null before the first start). */
export const sessionId = () => session.id;

/** The page is going away: its session (and its stream) go too. */
export const stop = () => session.stop();

/** Draws the charts again. While replaying they show the replayed run whole (its cursor at the shown t). */
export function refreshPlots() {
  const { app: state } = page;
  const shown = replayView.shownRun();
  const live = !shown && (state.run?.status === 'running' || state.run?.status === 'holding'); // the hold law flies too
  const controller = state.spec?.controller?.type ?? state.plan?.controller;
  const limits = thrustLines(shown ? shown.spec : state.spec);
  const holding = !shown && state.run?.status === 'holding';
  const planAt = shown && shown.log !== log ? null : (n) => plans.at(n); // a saved run has no plans
  plots.update({ log: shown?.log ?? log, live, limits, cost: state.cost, solves: state.solves, controller, holding, overlay: pinView.overlay(), planAt });
}

/** The link: the settings and the pins (once a session runs, so it names the scenario shown). */
export function saveUrl() {
  if (page.app.spec) writeUrlState({ ...page.app, pins: pinView.links() });
}

// After the log was cleared: an empty trail and charts.
function redrawRun() {
  if (!replayView.replaying()) scene.showTrail(log);
  refreshPlots();
}

/** Back from a replay: the live vehicle and trail (and, after a saved run, the session's model and reference). */
export function showLive(afterFile) {
  const { spec } = page.app;
  if (afterFile && spec) {
    scene.setVehicleModel(spec.model.arm);
    scene.showReference(spec);
    scene.frame(specBounds(spec));
  }
  const last = log.last;
  if (last) scene.showVehicle(last.z, last.u, last.zDes);
  scene.showTrail(log);
  if (page.livePath) scene.showPlanPath(page.livePath);
}

function onFrame(frame) {
  page.app = withMetrics(page.app, { frameEvents: page.app.metrics.frameEvents + 1 });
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
  if (page.app.run) status.showRun(withReference({ ...page.app.run, t: last.t, step: last.n }), log.dropped);
}

/** "fit view": the reference, the plan and the vehicle, whatever the user panned to. */
export function fitView() {
  const { spec, plan } = page.app;
  const last = log.last;
  const vehicle = last && [last.z[0], last.z[2], last.z[0], last.z[2]];
  scene.frame(union(spec && specBounds(spec), planBounds(plan), vehicle) ?? [-1, -1, 1, 1]);
}

/** Whether a button is held down on the scene (a target drag would slide under a refit). */
export function holdPointer(held) {
  page.pointerHeld = held;
}

// An edit's new plan (or a moved target) that leaves the view is framed again; not while the user
// holds a button on the scene, follows the vehicle, or replays; an MPC window of the same revision
// moves nothing.
function fitIfOutside(plan, previous) {
  if (page.pointerHeld || scene.following() || replayView.replaying() || plan.revision === previous?.revision) return;
  const wanted = union(page.app.spec && specBounds(page.app.spec), planBounds(plan));
  if (wanted && !inside(wanted, scene.viewBox(), 0.2)) fitView();
}

// The circle loops (on_end: loop): t starts again at 0 and the trail and charts restart, so say so.
function announceRestart() {
  const loops = page.app.spec?.on_end === 'loop';
  page.lap = loops ? page.lap + 1 : 1;
  status.toast('info', loops
    ? `Lap ${page.lap}: the run reached its horizon and loops (on_end: loop), so t starts again at 0 and the trail and charts restart.`
    : 'The run started over (reset from elsewhere): t is back at 0.');
}

function onPlan(plan) {
  const previous = page.app.plan;
  const { app: next, warning } = planArrived(page.app, plan);
  page.app = next;
  followEpoch();
  plans.add(plan);
  // While replaying, the scene shows the plan in force at the replayed step (replay_view.js).
  if (plan.z?.length) page.livePath = plan.z;
  if (plan.z?.length && !replayView.replaying()) scene.showPlan(plan);
  fitIfOutside(plan, previous);
  status.showSolver(plan, { hold: page.app.run?.status === 'holding' && !plan.u?.length });
  if (warning) status.toast('warn', warning);
  const negative = negativeThrust(plan);
  status.showThrustWarning(negative && negativeThrustText(negative), () => gui.limitThrust(0));
  lqrInfo.show(page.app.spec, plan);
  refreshPlots();
}

// The panel, the reference and the thrust lines show this spec.
function showSpec(spec, panel = {}) {
  page.app = { ...page.app, spec };
  gui.load(spec, panel);
  if (!replayView.showingFile()) scene.showReference(spec); // a saved run shows its own
  refreshPlots();
}

async function onFailure(err, what) {
  const { scenario, overrides, speed } = page.app;
  status.toast('error', status.describe(err, what));
  if (err.code === 'not_found') return start(scenario, overrides, speed); // session lost
  // A rejected edit changed nothing on the server: show the server's truth again.
  try {
    showSpec((await api.getSession(session.id)).spec);
  } catch (e) {
    status.toast('error', status.describe(e, 'could not reload the session'));
  }
}

/** A shift+click aims from the vehicle drawn; while replaying that is not the live one. */
export function push(impulse) {
  if (replayView.replaying()) status.toast('info', 'Pushes act on the live run: "Back to live" first.');
  else session.command('push', impulse);
}

/** The panel's push button: the live run, whatever is shown. */
export const pushLive = (impulse) => session.command('push', impulse);

/** A new session for the scenario with these edits, at this speed; it replaces the old one. */
export async function start(scenario, overrides, speed) {
  page.app = starting(page.app, { scenario, overrides, speed });
  page.lap = 1;
  page.lostToast?.remove();
  page.lostToast = null;
  status.showThrustWarning(null);
  log.clear();
  plans.clear();
  page.livePath = null;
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
  scene.frame(union(specBounds(view.spec), planBounds(page.app.plan)));
  showSpec(view.spec, { scenario, speed, fresh: true });
  saveUrl();
}

/** Another scenario from the panel (or a sweep's run): its defaults (or these edits) at the speed shown. */
export const startScenario = (scenario, overrides) => start(scenario, overrides, page.app.speed);

/** pause, resume, step or reset. */
export async function runCommand(action) {
  if (action === 'reset') {
    log.markRestart();
    page.lap = 1;
  }
  const view = await session.command(action);
  // Paused, the new run may send no step yet: drop the old one now.
  if (view && action === 'reset' && log.afterResetAnswered(view.step)) redrawRun();
  if (view && action === 'reset') endLostEpisode(false); // the vehicle is back at the start
}

/** A panel edit: PATCHed (coalesced), and the reference and the charts follow at once. */
export function edit(spec) {
  session.patch({ spec });
  page.app = specEdited(page.app, spec);
  if (!replayView.showingFile()) scene.showReference(page.app.spec);
  refreshPlots();
}

export const setSpeed = (speed) => session.patch({ speed });

/** A target dragged in the scene to (x, y): the panel makes it an edit. */
export const dragTarget = (handle, x, y) => gui.editFromScene(targetPatch(page.app.spec, handle, x, y));

/** The scene drew the plan of `revision` (edit-to-screen latency, latency.js). */
export function planDrawn(revision, time) {
  page.app = planRendered(page.app, revision, time);
}

/** The first streamed frame is on screen once the render after its pose has run. */
export function vehicleDrawn(time) {
  if (page.app.metrics.firstFrameMs === null) performance.mark('quadlab:first-frame');
  page.app = withMetrics(page.app, { firstFrameMs: page.app.metrics.firstFrameMs ?? time });
}

export function fpsMeasured(fps) {
  page.app = withMetrics(page.app, { fps });
}

export async function exportRun(kind) {
  const warning = await exportLog(kind, log, page.app, session.id);
  if (warning) status.toast('warn', warning);
}

export const copyLink = async () => status.toast('info', await copyPageLink());

/** What a sweep starts from: the live scenario, its edits and spec, and the speed. */
export const sweepBase = () => {
  const { scenario, overrides, spec, speed } = page.app;
  return { scenario, overrides, spec, speed };
};

// Space, → and r (keys.js); a handled key does nothing else: a focused button (the panel's pause,
// just clicked) would press itself on the space's keyup, so that keyup is swallowed too.
export function onKey(event) {
  if (replayView.replaying() && onReplayKey(event)) return;
  const action = keyCommand(event, page.app.run?.status);
  if (!action || !session.id) return;
  event.preventDefault();
  if (event.key === ' ') page.spaceTaken = true;
  runCommand(action);
}

function onReplayKey(event) {
  const key = replayKey(event);
  if (!key) return false;
  event.preventDefault();
  if (key === 'toggle') {
    page.spaceTaken = true;
    replayView.toggle();
  } else {
    replayView.stepBy(key === 'forward' ? 1 : -1);
  }
  return true;
}

export function onKeyUp(event) {
  if (event.key !== ' ' || !page.spaceTaken) return;
  page.spaceTaken = false;
  event.preventDefault();
}
