// Pin and compare (issue 10): the pinned runs (pins.js) kept in local storage and the link,
// drawn in the scene and the charts, and their table (pin_table.js) against the live run.
// "compare controllers" flies the live scenario with each controller (POST /api/compare) as pins.
import * as api from '../core/api.js';
import * as scene from '../scene/scene.js';
import * as table from './pin_table.js';
import { mergeSpec } from '../core/spec.js';
import { logOfRun } from '../replay/saved_run.js';
import { figuresOf, stepsToScore } from './figures.js';
import { pinOverlay } from './pin_overlay.js';
import {
  MAX_PINS, STORAGE_KEY, addPin, fromStorage, matchLink, removePin, stepsOfRun, toLink, toStorage,
} from './pins.js';

export const CONTROLLERS = [['LQR', 'lqr'], ['TV-LQR', 'tvlqr'], ['iLQR', 'ilqr'], ['MPC', 'mpc']];
const TABLE_MS = 500; // the live row follows the run twice a second

let pins = [];
let chartOverlay = pinOverlay(pins); // the pins' lines on the charts, made again when the pins change
let comparing = false;
let deps = {};
let shownSteps = -1; // the steps and the spec the live row was asked for
let shownSpec = null;
let liveFigures = null; // the server's figures for the live run, as last answered
let asking = false; // one metrics request at a time
let defaults = {}; // scenario name → its default spec (setDefaults)

/**
 * root: the #pins section. d: {liveLog (RunLog), app() (the page state: scenario, overrides,
 * spec), sessionId() (the live session's, null between sessions), refresh() (redraw the charts),
 * saveUrl() (the link changed), toast(kind, text)}.
 */
export function init(root, d) {
  deps = d;
  table.init(root, { pin, compare, clear: () => setPins([]), unpin: (name) => setPins(removePin(pins, name)) });
  setInterval(() => {
    const { spec } = deps.app();
    // Holding past N, the steps scored stop growing: nothing new to ask for.
    if (spec !== shownSpec || (spec && stepsToScore(deps.liveLog, spec.horizon) !== shownSteps)) askLiveFigures();
  }, TABLE_MS);
  showTable();
}

// The server's figures for the run's first `steps` steps; null when there is no run to score.
async function serverFigures(steps) {
  const id = deps.sessionId();
  if (!id || !steps) return null;
  const answer = await api.sessionMetrics(id, steps);
  return figuresOf(answer.metrics, answer.steps);
}

// The live row follows the run: the figures of every step drawn so far, from the server.
async function askLiveFigures() {
  if (asking) return;
  asking = true;
  const { spec } = deps.app();
  const steps = spec ? stepsToScore(deps.liveLog, spec.horizon) : 0;
  try {
    liveFigures = spec ? await serverFigures(steps) : null;
    shownSteps = steps;
    shownSpec = spec;
  } catch {
    // a session replaced or gone meanwhile: the next tick asks the new one
  } finally {
    asking = false;
  }
  showTable();
}

/** The charts' overlay of the pins (pin_overlay.js): a new one after every change. */
export const overlay = () => chartOverlay;
/** scenarios: GET /api/scenarios's list ({name, spec}): a pin is named by what differs from its scenario's. */
export function setDefaults(scenarios) {
  defaults = Object.fromEntries(scenarios.map((s) => [s.name, s.spec]));
}

/** The pins as the link keeps them. */
export const links = () => toLink(pins);

function setPins(next) {
  pins = next;
  chartOverlay = pinOverlay(pins);
  try {
    localStorage.setItem(STORAGE_KEY, toStorage(pins));
  } catch (err) {
    deps.toast('warn', `The pins could not be kept for a reload (${err.message}).`);
  }
  scene.showPins(pins);
  deps.refresh();
  deps.saveUrl();
  showTable();
}

function showTable() {
  const live = { name: 'live run', colour: null, metrics: liveFigures };
  const rows = pins.map((p) => ({ name: p.name, colour: p.colour, metrics: p.metrics ?? null }));
  table.show([live, ...rows], { full: pins.length >= MAX_PINS, comparing });
}

// The live run so far, with the server's figures for exactly the steps kept.
async function pin() {
  const { scenario, overrides, spec } = deps.app();
  if (!spec || !deps.liveLog.length) {
    deps.toast('info', 'Nothing to pin yet: the run has no steps.');
    return;
  }
  if (pins.length >= MAX_PINS) {
    deps.toast('info', `At most ${MAX_PINS} pins: unpin one first.`);
    return;
  }
  const log = stepsOfRun(deps.liveLog, spec.horizon);
  let metrics = null;
  try {
    metrics = await serverFigures(stepsToScore(log, spec.horizon));
  } catch (err) {
    deps.toast('warn', `The pin's figures could not be scored (${err.message}).`);
  }
  setPins(addPin(pins, { scenario, overrides, spec, log, metrics, defaults: defaults[scenario] }));
}

// The solve gate may be busy (429 with Retry-After): try again a few times.
async function withRetry(call) {
  for (let attempt = 0; ; attempt++) {
    try {
      return await call();
    } catch (err) {
      if (err.code !== 'too_many_requests' || attempt >= 4) throw err;
      await new Promise((r) => setTimeout(r, (err.retryAfter ?? 1) * 1000));
    }
  }
}

/** The live scenario and edits flown by each controller on the same pushes; they replace the pins. */
async function compare() {
  const { scenario, overrides } = deps.app();
  const variants = CONTROLLERS.map(([name, type]) => ({ name, patch: { controller: { type } } }));
  comparing = true;
  showTable();
  try {
    const answer = await withRetry(() => api.compare({ base: mergeSpec({ scenario }, overrides), variants }));
    let next = [];
    for (const [i, run] of answer.runs.entries()) {
      const name = `${scenario} · ${variants[i].name}`;
      const log = logOfRun(run);
      const metrics = figuresOf(answer.table[i], log.length);
      next = addPin(next, { name, scenario, overrides: mergeSpec(overrides, variants[i].patch), spec: run.spec, log, metrics });
    }
    comparing = false;
    setPins(next);
  } catch (err) {
    comparing = false;
    showTable();
    deps.toast('error', `Compare failed: ${err.message}${err.field ? ` (${err.field})` : ''}`);
  }
}

// A link's pin that local storage does not hold: its settings flown again, as a comparison of
// one so that the server scores it.
async function flyAgain({ name, scenario, overrides }) {
  const doc = { base: mergeSpec({ scenario }, overrides), variants: [{ name: 'pin', patch: {} }] };
  const answer = await withRetry(() => api.compare(doc));
  const [run] = answer.runs;
  const log = logOfRun(run);
  return { name, scenario, overrides, spec: run.spec, log, metrics: figuresOf(answer.table[0], log.length) };
}

/**
 * The pins at load: local storage's, or when the link names pins (`linked`, null when it does
 * not) those, from local storage where it holds them and flown again otherwise.
 */
export async function restore(linked) {
  let stored = [];
  try {
    stored = fromStorage(localStorage.getItem(STORAGE_KEY));
  } catch {
    // no storage (a private window): only the link's pins
  }
  if (!linked) {
    if (stored.length) setPins(stored);
    return;
  }
  const { keep, fly } = matchLink(linked, stored);
  const flown = [];
  try {
    for (const entry of fly) flown.push(await flyAgain(entry)); // one at a time: the solve gate is per core
  } catch (err) {
    deps.toast('error', `Could not fly the link's pins again: ${err.message}`);
  }
  let next = [];
  for (const slot of keep) {
    const { colour: _colour, ...p } = slot ?? flown.shift() ?? {}; // colours anew, in the link's order
    if (p.log) next = addPin(next, p);
  }
  setPins(next);
}

/** The pins and the table as shown, for tests. */
export const debug = () => ({
  pins: pins.map((p) => ({ name: p.name, colour: p.colour, steps: p.log.length, scenario: p.scenario, overrides: p.overrides })),
  comparing,
});
