// Exports of the steps received so far, as JSON or as the CSV of docs/API.md.
import { STATE_NAMES } from './state.js';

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
    solver: plan?.solver ?? null,
  });
}

/** Saves the run as quadlab-<scenario>-<ISO time>.json or .csv. */
export function exportRun(kind, log, app, now = new Date()) {
  const name = `quadlab-${app.scenario}-${now.toISOString().replace(/[:.]/g, '-')}`;
  if (kind === 'csv') download(`${name}.csv`, toCsv(log), 'text/csv');
  else download(`${name}.json`, toJson(log, app), 'application/json');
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
