// Pinned runs: up to four kept runs, each with its colour and a name saying what changed, their
// steps (a RunLog) and the spec they flew. Pure: every function returns new values. A pin is
//   {name, colour, scenario, overrides (the edits on the scenario's defaults), spec, log, metrics
//    (the server's figures for the log, figures.js)}.
// Local storage keeps the steps; a link keeps only what flies the run again (name, scenario, overrides).
import { RunLog } from '../core/state.js';
import { logOfRun } from '../replay/saved_run.js';
import { pinName } from './pin_name.js';

export { pinName };

export const MAX_PINS = 4;
// Clear of every chart series and scene colour (plots.js, scene.js), so a pin's pixels are its own.
export const PIN_COLOURS = ['#ff4fd8', '#2fe6a8', '#c6ff3d', '#6f7bff'];
export const STORAGE_KEY = 'quadlab-pins';

const freeColour = (pins) => PIN_COLOURS.find((c) => !pins.some((p) => p.colour === c));

/** The log's steps up to the spec's horizon (a live run holding past it flies on), copied. */
export function stepsOfRun(log, horizon) {
  let end = 0;
  while (end < log.length && log.n[end] <= horizon) end++;
  const copy = new RunLog();
  const column = (cols, i) => cols.map((c) => c[i]);
  const steps = log.n.slice(0, end).map((n, i) => ({ n, t: log.t[i], z: column(log.z, i), u: column(log.u, i), z_des: column(log.zDes, i) }));
  copy.add({ steps });
  return copy;
}

/** pins with `run` ({name?, scenario, overrides, spec, log, defaults?}) added; unchanged when full. */
export function addPin(pins, run) {
  if (pins.length >= MAX_PINS) return pins;
  const { defaults, ...kept } = run;
  const name = run.name ?? pinName(run.scenario, run.overrides, pins.map((p) => p.name), defaults);
  return [...pins, { ...kept, name, colour: run.colour ?? freeColour(pins) }];
}

export const removePin = (pins, name) => pins.filter((p) => p.name !== name);

// A pin as local storage keeps it: the steps in the shape saved_run.js reads back.
function stored(pin) {
  const { log } = pin;
  const rows = (cols) => log.n.map((_, i) => cols.map((c) => c[i]));
  return {
    name: pin.name, colour: pin.colour, scenario: pin.scenario, overrides: pin.overrides, spec: pin.spec, metrics: pin.metrics ?? null,
    run: { n: log.n, t: log.t, z: rows(log.z), u: rows(log.u), z_des: rows(log.zDes) },
  };
}

export const toStorage = (pins) => JSON.stringify(pins.map(stored));

/** Pins from local storage's text; [] when there are none or they cannot be read. */
export function fromStorage(text) {
  try {
    const list = JSON.parse(text ?? '[]');
    return list.slice(0, MAX_PINS).map(({ run, ...pin }) => ({ ...pin, log: logOfRun(run) }));
  } catch {
    return [];
  }
}

/** What a link holds of the pins: enough to fly each again. */
export const toLink = (pins) => pins.map(({ name, scenario, overrides }) => ({ name, scenario, overrides }));

/** A link's `pins` text read back: null when the link names none (local storage's then stand), [] for a bad list. */
export function fromLink(text) {
  if (text === null) return null;
  try {
    const list = JSON.parse(text);
    const ok = (p) => p && typeof p.name === 'string' && typeof p.scenario === 'string';
    return Array.isArray(list) ? list.filter(ok).map((p) => ({ ...p, overrides: p.overrides ?? {} })) : [];
  } catch {
    return [];
  }
}

const sameRun = (a, b) => a.name === b.name && a.scenario === b.scenario && JSON.stringify(a.overrides) === JSON.stringify(b.overrides);

/**
 * A link's pins against the stored ones: {keep (stored pins the link names, in its order, as
 * slots to fill), fly (the link's entries to fly again)}. keep has null where an entry is to be flown.
 */
export function matchLink(linked, storedPins) {
  const keep = linked.slice(0, MAX_PINS).map((entry) => storedPins.find((p) => sameRun(p, entry)) ?? null);
  const fly = linked.slice(0, MAX_PINS).filter((_, i) => !keep[i]);
  return { keep, fly };
}
