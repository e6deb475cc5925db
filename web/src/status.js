// The status bar (run and tracking, solver, connection) and the toasts that show every error to the user.
import { trackingText } from './tracking.js';

const TOAST_MS = { info: 4000, warn: 10000, error: 15000 };
let el = {};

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
  };
}

/** kind: 'info' | 'warn' | 'error'. Errors stay for 15 s or until dismissed. Returns the toast's element. */
export function toast(kind, message) {
  const item = document.createElement('div');
  item.className = `toast toast-${kind}`;
  item.setAttribute('role', kind === 'error' ? 'alert' : 'status');
  const text = document.createElement('span');
  text.textContent = message;
  const close = document.createElement('button');
  close.textContent = '×';
  close.title = 'dismiss';
  close.addEventListener('click', () => item.remove());
  item.append(text, close);
  el.toasts.append(item);
  // Keep the stack short: the oldest goes first.
  while (el.toasts.children.length > 5) el.toasts.firstChild.remove();
  setTimeout(() => item.remove(), TOAST_MS[kind]);
  return item;
}

/** A server error as the user should read it: what failed, the server's message, the field. */
export function describe(err, what) {
  const field = err.field ? ` [${err.field}]` : '';
  return `${what}: ${err.message}${field} (${err.code ?? 'error'})`;
}

/** The run pill: status (holding after the horizon), tracking and its error, clock, speed. Its colour is the tracking's. */
export function showRun(run, dropped) {
  const { status, t, step, speed, realtime_factor: rt } = run;
  const tracking = trackingText(run);
  const trackingPart = tracking ? ` · ${tracking}` : '';
  const rtText = rt ? ` · real-time ×${rt.toFixed(2)}` : '';
  const droppedText = dropped ? ` · ${dropped} steps dropped` : '';
  el.run.textContent = `${status}${trackingPart} · t = ${t.toFixed(2)} s · step ${step} · ${speed}×${rtText}${droppedText}`;
  el.run.dataset.status = status;
  if (tracking) el.run.dataset.tracking = run.tracking;
  else delete el.run.dataset.tracking;
}

export function showSolver(plan) {
  const s = plan.solver;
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

export function setConnection(state) {
  el.connection.textContent = { open: 'live', reconnecting: 'reconnecting…', closed: 'offline' }[state];
  el.connection.dataset.state = state;
}
