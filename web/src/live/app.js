// What the page holds besides the step log (state.js): the scenario and the accepted edits, the
// session's spec, plan and status, the solver charts' series, and the figures the tests read.
// Every transition is pure: it returns a new state and leaves its input as it was.
import { mergeSpec } from '../core/spec.js';
import { addIteration, addSolve, costOfPlan, emptyCost, emptySolves } from './history.js';
import { editAnswered, emptyLatency, planDrawn } from './latency.js';
import { newEpisode, watchTracking } from './tracking.js';

export function createApp() {
  return {
    scenario: 'hover',
    speed: 1,
    overrides: {}, // accepted edits on top of the scenario defaults: what the URL stores
    spec: null, // the session's resolved spec
    plan: null, // the latest plan event
    run: null, // the latest status event
    tracking: newEpisode(), // whether this episode's "lost" was announced
    cost: emptyCost(0),
    solves: emptySolves(0),
    latency: emptyLatency(),
    warned: new Set(), // revisions whose non-converged status was already announced
    metrics: { planLatency: [], firstFrameMs: null, fps: 0, solverEvents: 0, frameEvents: 0 },
  };
}

export const withMetrics = (app, changes) => ({ ...app, metrics: { ...app.metrics, ...changes } });

/** A new session is being started: nothing of the old one's plan, run or charts stays. */
export function starting(app, { scenario, overrides, speed }) {
  return {
    ...app, scenario, overrides, speed, plan: null, run: null, tracking: newEpisode(),
    cost: emptyCost(app.cost.version + 1), solves: emptySolves(app.solves.version + 1), latency: emptyLatency(),
  };
}

/** A status event (or a session view). Returns {app, lost}: the notice when the vehicle was just lost, else null. */
export function runArrived(app, run) {
  const { watch, lost } = watchTracking(app.tracking, run, app.spec?.controller?.type ?? app.plan?.controller);
  return { app: { ...app, run, tracking: watch }, lost };
}

// MPC stops each warm-started re-solve at its iteration budget by design: that is no warning.
const expected = (plan) => plan.solver.status === 'converged' || (plan.controller === 'mpc' && plan.solver.status === 'max_iterations');

/** A plan event. Returns {app, warning}: a message the first time a revision did not converge, else null. */
export function planArrived(app, plan) {
  const { status, iterations } = plan.solver;
  const warn = !expected(plan) && !app.warned.has(plan.revision);
  const next = {
    ...app, plan, cost: costOfPlan(app.cost, plan), solves: addSolve(app.solves, plan, app.plan),
    warned: warn ? new Set(app.warned).add(plan.revision) : app.warned,
  };
  const warning = `${plan.controller} did not converge (revision ${plan.revision}): ${status} after ${iterations} iterations`;
  return { app: next, warning: warn ? warning : null };
}

/** A live iLQR iteration (a solver event). */
export function solverProgress(app, ev) {
  return withMetrics({ ...app, cost: addIteration(app.cost, ev) }, { solverEvents: app.metrics.solverEvents + 1 });
}

// Latency samples are kept with the scenario they were measured on.
const withSamples = (app, latency, samples) => withMetrics({ ...app, latency }, {
  planLatency: [...app.metrics.planLatency, ...samples.map((s) => ({ scenario: app.scenario, ...s }))],
});

/** The scene rendered a plan of `revision` at `time` (ms). */
export function planRendered(app, revision, time) {
  const { latency, samples } = planDrawn(app.latency, revision, time);
  return withSamples(app, latency, samples);
}

/**
 * The server accepted a {spec, speed} patch as `revision`; the edit was made at `editTime` (ms).
 * Returns {app, pending}: pending when the patch changed the spec and its plan has not arrived yet.
 */
export function patchAccepted(app, patch, revision, editTime) {
  let next = { ...app };
  if (patch.spec) next.overrides = mergeSpec(app.overrides, patch.spec);
  if (patch.speed) next.speed = patch.speed;
  if (!patch.spec) return { app: next, pending: false };
  const { latency, samples } = editAnswered(app.latency, revision, editTime);
  next = withSamples(next, latency, samples);
  return { app: next, pending: Boolean(app.plan) && app.plan.revision < revision };
}

/** An edit sent from the panel: the spec shows it at once (a rejected edit reloads the server's). */
export const specEdited = (app, patch) => ({ ...app, spec: mergeSpec(app.spec, patch) });
