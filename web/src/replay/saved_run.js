// A run saved to a file, opened for replay: the dashboard's JSON export (export.js) or a
// POST /api/runs result (docs/API.md, "The result"). Both hold t, z, u and z_des per step; the
// export adds the step numbers n. A file that is neither is rejected with what is wrong in it.
import { RunLog } from '../core/state.js';

const WHAT = 'a quadlab run (the dashboard\'s JSON export or a POST /api/runs result)';

const isNumberOrNull = (v) => v === null || (typeof v === 'number' && Number.isFinite(v));
const isRow = (row, k) => Array.isArray(row) && row.length === k && row.every(isNumberOrNull);

function fail(message) {
  throw new Error(message);
}

// Every row of `rows` (under `field`) is k numbers (null for non-finite ones, as the server writes them).
function checkRows(rows, field, k, counts) {
  if (!Array.isArray(rows) || !counts.includes(rows.length)) {
    fail(`${field} should be ${counts.join(' or ')} rows (one per step), found ${Array.isArray(rows) ? rows.length : typeof rows}`);
  }
  const bad = rows.findIndex((row) => !isRow(row, k));
  if (bad >= 0) fail(`${field}[${bad}] is not a row of ${k} numbers`);
}

// t (and n when given) rise strictly from step to step.
function checkRising(values, field) {
  if (!Array.isArray(values)) fail(`${field} is not an array`);
  const number = (v) => typeof v === 'number' && Number.isFinite(v);
  const bad = values.findIndex((v, i) => !number(v) || (i > 0 && v <= values[i - 1]));
  if (bad < 0) return;
  if (!number(values[bad])) fail(`${field}[${bad}] is not a number`);
  fail(`${field}[${bad}] (${values[bad]}) does not rise after ${field}[${bad - 1}] (${values[bad - 1]})`);
}

/** The parsed body `run` checked; throws an Error naming the first field that is wrong. */
export function checkRun(run) {
  if (!run || typeof run !== 'object' || Array.isArray(run)) fail(`it is not ${WHAT}`);
  if (!('t' in run) || !('z' in run)) fail(`it has no t and z: not ${WHAT}`);
  checkRising(run.t, 't');
  const steps = run.t.length;
  if (steps === 0) fail('it holds no steps (t is empty)');
  checkRows(run.z, 'z', 6, [steps]);
  // The last step of a finite run has no control: a POST /api/runs result has one row fewer.
  if (run.u !== undefined) checkRows(run.u, 'u', 2, [steps, steps - 1]);
  if (run.z_des !== undefined) checkRows(run.z_des, 'z_des', 6, [steps]);
  if (run.n !== undefined) {
    checkRising(run.n, 'n');
    if (run.n.length !== steps) fail(`n should be ${steps} step numbers, found ${run.n.length}`);
  }
  if (run.spec !== undefined && run.spec !== null && typeof run.spec !== 'object') fail('spec is not an object');
}

/** The run's steps in a RunLog, as if they had been streamed. */
export function logOfRun(run) {
  const log = new RunLog();
  const steps = run.t.map((t, i) => ({ n: run.n?.[i] ?? i, t, z: run.z[i], u: run.u?.[i], z_des: run.z_des?.[i] }));
  log.add({ steps });
  return log;
}

/** A saved run's text → {log, spec, name}; throws an Error saying what is wrong with the file `name`. */
export function parseSavedRun(text, name) {
  let run;
  try {
    run = JSON.parse(text);
  } catch (err) {
    throw new Error(`${name} is not JSON (${err.message})`);
  }
  try {
    checkRun(run);
  } catch (err) {
    throw new Error(`${name}: ${err.message}`);
  }
  return { log: logOfRun(run), spec: run.spec ?? null, name };
}
