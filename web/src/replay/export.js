// Exports of a run, as JSON or as the CSV of docs/API.md. A live session's export is the
// server's recording (every step since the reset, GET .../recording), so no step the stream could
// not deliver is missing; without one (or if it cannot be fetched) it is the steps received.
import * as api from '../core/api.js';
import { STATE_NAMES } from '../core/state.js';

export const CSV_HEADER = [
  't', ...STATE_NAMES, 'u1', 'u2', ...STATE_NAMES.map((name) => `${name}_des`),
].join(',');

const cell = (v) => (v === null || v === undefined ? '' : String(v));

/** One row per step received, in the server's CSV column order. */
export function toCsv(log) {
  const rows = [CSV_HEADER];
  for (let i = 0; i < log.length; i++) {
    const row = [log.t[i], ...log.z.map((c) => c[i]), ...log.u.map((c) => c[i]), ...log.zDes.map((c) => c[i])];
    rows.push(row.map(cell).join(','));
  }
  return `${rows.join('\n')}\n`;
}

/** The run in the shape of a POST /api/runs result (rows per step), plus the step numbers. */
export function toJson(log, { spec, plan }) {
  const rows = (cols, i) => cols.map((c) => c[i]);
  const idx = [...Array(log.length).keys()];
  return JSON.stringify({
    spec,
    n: log.n,
    t: log.t,
    z: idx.map((i) => rows(log.z, i)),
    u: idx.map((i) => rows(log.u, i)),
    z_des: idx.map((i) => rows(log.zDes, i)),
    dropped: log.dropped,
    ...(log.recorded ? { truncated: log.recorded.truncated, total_steps: log.recorded.total_steps } : {}),
    solver: plan?.solver ?? null,
  });
}

/** A recording body (columns of rows per step) in the RunLog's shape (one column per component). */
export function logOfRecording(rec) {
  const columns = (rows, k) => Array.from({ length: k }, (_, j) => rows.map((row) => row[j]));
  return {
    length: rec.count,
    n: rec.n,
    t: rec.t,
    z: columns(rec.z, 6),
    u: columns(rec.u, 2),
    zDes: columns(rec.z_des, 6),
    dropped: 0,
    recorded: { truncated: rec.truncated, total_steps: rec.total_steps },
  };
}

/**
 * Saves the run as quadlab-<scenario>-<ISO time>.json or .csv: the recording of live session
 * `sessionId` when there is one, else `log`. Resolves to a warning for the user, or null.
 */
export async function exportRun(kind, log, app, sessionId = null, now = new Date()) {
  let source = log;
  let warning = null;
  if (sessionId) {
    try {
      source = logOfRecording(await api.recording(sessionId));
      if (source.recorded.truncated) {
        warning = `The recording holds the first ${source.length} of ${source.recorded.total_steps} steps of this run.`;
      }
    } catch (err) {
      warning = `Exported the steps received: the server's recording failed (${err.message}).`;
    }
  }
  const name = `quadlab-${app.scenario}-${now.toISOString().replace(/[:.]/g, '-')}`;
  if (kind === 'csv') download(`${name}.csv`, toCsv(source), 'text/csv');
  else download(`${name}.json`, toJson(source, app), 'application/json');
  return warning;
}

export function download(filename, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = Object.assign(document.createElement('a'), { href: url, download: filename });
  document.body.append(a);
  a.click();
  a.remove();
  // Revoke later: revoking at once can cancel the download in some browsers.
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}
