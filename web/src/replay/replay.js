// Where the timeline stands: following the live run, or replaying a recorded one (the live log,
// which keeps recording, or a saved run) at a step, paused or playing at a speed. Every
// transition is pure; `log` is anything with t[] and length (a RunLog).

export const SPEEDS = [0.25, 0.5, 1, 2, 4];

export const following = (speed = 1) => ({ mode: 'live', source: 'live', index: 0, time: 0, playing: false, speed });

const clampIndex = (index, log) => Math.max(0, Math.min(index, log.length - 1));

/**
 * The step the timeline shows of `log` (anything with t[], n[] and length): following live, the
 * newest; replaying, the state's index clamped to the log. Returns {index, t, n} — n is the
 * server's step number recorded at that index (a log need not start at step 0) — or {index: 0}
 * for an empty log.
 */
export function shownStep(state, log) {
  if (!log.length) return { index: 0 };
  const last = log.length - 1;
  const index = state.mode === 'live' ? last : Math.max(0, Math.min(state.index, last));
  return { index, t: log.t[index], n: log.n[index] };
}

/** Replaying `source` ('live' | 'file') of `log`, paused at step index `index` (clamped to the log). */
export function scrubbed(state, source, log, index) {
  const i = clampIndex(Math.round(index), log);
  return { ...state, mode: 'replay', source, index: i, time: log.t[i] ?? 0 };
}

/** The step index shown at time t: the last step at or before t (the first when t is before it). */
export function indexAtOrBefore(log, t) {
  let lo = 0;
  let hi = log.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (log.t[mid] <= t) lo = mid + 1;
    else hi = mid;
  }
  return Math.max(0, lo - 1);
}

/** Replaying `source` at the step shown at time t (a chart hovered at t). */
export const scrubbedToTime = (state, source, log, t) => ({ ...scrubbed(state, source, log, indexAtOrBefore(log, t)), time: t });

/** Play or pause; playing from the last step starts over from the first. */
export function toggled(state, log) {
  if (state.playing) return { ...state, playing: false };
  const atEnd = state.index >= log.length - 1;
  return { ...(atEnd ? scrubbed(state, state.source, log, 0) : state), playing: true };
}

/**
 * Playback after `ms` of wall time: recorded time runs at `speed`. At the last step it pauses
 * (a live log that grows later can be played on).
 */
export function advanced(state, log, ms) {
  if (!state.playing || !log.length) return state;
  const time = state.time + (ms / 1000) * state.speed;
  const last = log.t[log.length - 1];
  if (time >= last) return { ...state, index: log.length - 1, time: last, playing: false };
  return { ...state, index: indexAtOrBefore(log, time), time };
}
