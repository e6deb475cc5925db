// The status bar (run and tracking, solver, connection) and the toasts that show every error to the user.
import { trackingText } from './tracking.js';
import { measuredFactor, newSpeedWatch, runText, watchSpeed } from './run_text.js';

const TOAST_MS = { info: 4000, warn: 10000, error: 15000 };
let el = {};
let speedWatch = newSpeedWatch();

/** root: the document. Uncaught errors and rejections become toasts too. */
export function init(root) {
  const win = root.defaultView;
  win.addEventListener('error', (e) => toast('error', `Unexpected error: ${e.message}`));
  win.addEventListener('unhandledrejection', (e) => toast('error', `Unexpected error: ${e.reason?.message ?? e.reason}`));
  el = {
    run: root.querySelector('#status-run'),
    solver: root.querySelector('#status-solver'),
    connection: root.querySelector('#status-connection'),
    toasts: root.querySelector('#toasts'),
    thrust: root.querySelector('#thrust-warning'),
    bar: root.querySelector('#statusbar'),
    scope: root.querySelector('#status-scope'),
  };
}

/**
 * kind: 'info' | 'warn' | 'error'. Errors stay for 15 s or until dismissed. A toast saying what
 * one on screen already says is not stacked: that one stays, its time starting over. Returns the
 * toast's element.
 */
export function toast(kind, message) {
  const same = [...el.toasts.children].find((t) => t.dataset.kind === kind && t.dataset.message === message);
  const item = same ?? newToast(kind, message);
  clearTimeout(timers.get(item));
  timers.set(item, setTimeout(() => item.remove(), TOAST_MS[kind]));
  el.toasts.append(item); // the newest last, also when it was there already
  // Keep the stack short: the oldest goes first.
  while (el.toasts.children.length > 5) el.toasts.firstChild.remove();
  return item;
}

const timers = new WeakMap(); // toast → its removal timer

function newToast(kind, message) {
  const item = document.createElement('div');
  item.className = `toast toast-${kind}`;
  item.dataset.kind = kind;
  item.dataset.message = message;
  item.setAttribute('role', kind === 'error' ? 'alert' : 'status');
  const text = document.createElement('span');
  text.textContent = message;
  const close = document.createElement('button');
  close.textContent = '×';
  close.title = 'dismiss';
  close.addEventListener('click', () => item.remove());
  item.append(text, close);
  return item;
}

/** A server error as the user should read it: what failed, the server's message, the field. */
export function describe(err, what) {
  const field = err.field ? ` [${err.field}]` : '';
  return `${what}: ${err.message}${field} (${err.code ?? 'error'})`;
}

/** The run pill: status (holding after the horizon), tracking and its error, clock, speed, and the
 *  measured real-time factor once it describes the current speed (run_text.js). Its colour is the tracking's. */
export function showRun(run, dropped) {
  const now = performance.now();
  speedWatch = watchSpeed(speedWatch, run, now);
  el.run.textContent = runText(run, { dropped, rt: measuredFactor(speedWatch, run, now) });
  el.run.dataset.status = run.status;
  if (trackingText(run)) el.run.dataset.tracking = run.tracking;
  else delete el.run.dataset.tracking;
}

/**
 * The solver pill for a plan. hold: the plan only re-tunes the hold LQR (a PATCH past the
 * horizon: no `u`), so no solve's status is shown as if the controller had re-planned.
 */
export function showSolver(plan, { hold = false } = {}) {
  const s = plan.solver;
  if (hold) {
    el.solver.textContent = `${plan.controller}: past the horizon, the hold LQR flies · reset (r) to re-plan · rev ${plan.revision}`;
    el.solver.dataset.status = 'holding';
    return;
  }
  const ms = s.solve_ms?.toFixed(1) ?? '–';
  const cost = Number.isFinite(s.cost) ? ` · cost ${s.cost.toPrecision(4)}` : '';
  el.solver.textContent = `${plan.controller}: ${s.status} · ${s.iterations} it · ${ms} ms${cost} · rev ${plan.revision}`;
  el.solver.dataset.status = s.status;
}

export function showPending(revision) {
  el.solver.textContent = `re-solving for rev ${revision}…`;
  el.solver.dataset.status = 'solving';
}

export function showSolving({ revision, iteration, cost }) {
  el.solver.textContent = `solving rev ${revision} · iteration ${iteration} · cost ${cost.toPrecision(4)}`;
  el.solver.dataset.status = 'solving';
}

/**
 * While a saved run is replayed, the scene and the charts show the file, but the pills still
 * describe the live session: they say so, and fade (`file`: the file's name, or null when the
 * page shows the live run again).
 */
export function scopeToLive(file) {
  if (el.scope.hidden === !file && (!file || el.scope.dataset.file === file)) return; // called on every frame
  el.scope.dataset.file = file ?? '';
  el.scope.hidden = !file;
  el.scope.title = file ? `the scene and the charts show ${file}; these describe the live session` : '';
  if (file) el.bar.dataset.replaying = 'file';
  else delete el.bar.dataset.replaying;
}

export function setConnection(state) {
  el.connection.textContent = { open: 'live', reconnecting: 'reconnecting…', closed: 'offline' }[state];
  el.connection.dataset.state = state;
}

/** The negative-thrust warning: shown with `text` (and its button calling `fix`), or hidden when text is null. */
export function showThrustWarning(text, fix) {
  el.thrust.hidden = !text;
  if (!text) return;
  el.thrust.querySelector('span').textContent = text;
  el.thrust.querySelector('button').onclick = fix;
}
