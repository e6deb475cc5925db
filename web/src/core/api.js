// The only module that knows the server's URLs (see docs/API.md). Every call resolves to parsed
// JSON or rejects with an ApiError carrying the contract's {code, message, field}.
import { reconnectDelay } from './retry.js';

export class ApiError extends Error {
  constructor(status, { code, message, field = null }, retryAfter = null) {
    super(message);
    this.status = status; // HTTP status, 0 when the server could not be reached
    this.code = code;
    this.field = field;
    this.retryAfter = retryAfter; // seconds, from a 503's Retry-After header
  }
}

async function request(method, path, body, { keepalive = false } = {}) {
  const init = { method, keepalive, headers: { Accept: 'application/json' } };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  let res;
  try {
    res = await fetch(path, init);
  } catch (err) {
    throw new ApiError(0, { code: 'network', message: `cannot reach the server (${err.message})` });
  }
  if (res.status === 204) return null;
  const text = await res.text();
  let json = null;
  try {
    json = text ? JSON.parse(text) : null;
  } catch {
    // not JSON: keep the raw text for the error below
  }
  if (!res.ok) {
    const error = json?.error ?? { code: `http_${res.status}`, message: text.slice(0, 200) || res.statusText };
    const retryAfter = Number(res.headers.get('Retry-After')) || null;
    throw new ApiError(res.status, error, retryAfter);
  }
  if (json === null) throw new ApiError(res.status, { code: 'bad_response', message: `${method} ${path}: not JSON` });
  return json;
}

const session = (id) => `/api/sessions/${encodeURIComponent(id)}`;

export const health = () => request('GET', '/api/health');
/** Infinite-horizon LQR about hover: {K, P, eigenvalues: [[re, im] x6], spectral_radius, status, ...}. */
export const lqr = (body) => request('POST', '/api/lqr', body);
export const scenarios = () => request('GET', '/api/scenarios');
export const createSession = (spec, speed) => request('POST', '/api/sessions', { spec, speed });
export const getSession = (id) => request('GET', session(id));
export const patchSession = (id, patch) => request('PATCH', session(id), patch);
export const command = (id, action, impulse) =>
  request('POST', `${session(id)}/commands`, impulse ? { action, impulse } : { action });
/** Every step of the session's current run from step 0 (docs/API.md, GET .../recording). */
export const recording = (id) => request('GET', `${session(id)}/recording?format=json`);
export const sessionMetrics = (id, steps) => request('GET', `${session(id)}/metrics?steps=${steps}`);
// keepalive lets the DELETE outlive the page when it is sent from `pagehide`.
export const deleteSession = (id) => request('DELETE', session(id), undefined, { keepalive: true });

/** One whole run of a spec (docs/API.md, "The result"). */
export const run = (spec) => request('POST', '/api/runs', spec);
/** Variants of a base spec flown on the same pushes (docs/API.md, "Comparisons"). */
export const compare = (doc) => request('POST', '/api/compare', doc);

// Sweeps (docs/API.md "Sweeps"): created, polled for progress, their rows fetched, cancelled.
const sweep = (id) => `/api/sweeps/${encodeURIComponent(id)}`;
export const createSweep = (doc) => request('POST', '/api/sweeps', doc);
export const getSweep = (id) => request('GET', sweep(id));
export const sweepRows = (id) => request('GET', `${sweep(id)}/rows?format=json`);
export const cancelSweep = (id) => request('DELETE', sweep(id), undefined, { keepalive: true });

const EVENTS = ['frame', 'plan', 'solver', 'status'];

/**
 * Subscribes to a session's event stream with ONE EventSource at a time.
 * handlers: {frame, plan, solver, status, error(serverError), connection(state)} where state is
 * 'open' | 'reconnecting' | 'closed'. The browser reconnects by itself (sending Last-Event-ID);
 * when it gives up (readyState CLOSED) we open a fresh EventSource with backoff.
 * Returns {close()}.
 */
export function subscribe(id, handlers) {
  let source = null;
  let attempt = 0;
  let timer = null;
  let closed = false;

  const open = () => {
    source = new EventSource(`${session(id)}/events`);
    source.addEventListener('open', () => {
      attempt = 0;
      handlers.connection?.('open');
    });
    for (const name of EVENTS) {
      source.addEventListener(name, (e) => handlers[name]?.(JSON.parse(e.data), e.lastEventId));
    }
    // The server's `event: error` and the browser's connection error share the name 'error':
    // only the former is a MessageEvent with data.
    source.addEventListener('error', (e) => {
      if (e instanceof MessageEvent && e.data) {
        handlers.error?.(JSON.parse(e.data));
        return;
      }
      if (closed) return;
      handlers.connection?.('reconnecting');
      if (source.readyState === EventSource.CLOSED) {
        timer = setTimeout(open, reconnectDelay(attempt++));
      }
    });
  };
  open();

  return {
    close() {
      closed = true;
      clearTimeout(timer);
      source?.close();
      handlers.connection?.('closed');
    },
  };
}
