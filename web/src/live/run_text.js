// The run pill's words, and when its measured real-time factor can be believed. The server measures
// real_time_factor over ~1 s windows and sends it about once a second, so for up to ~3 s after a
// speed change or a resume it still describes the run before: "1× · real-time ×0.25" (the window
// holding the change ends up to 1 s after it, the first clean one 1 s later, and its status can
// come up to 1 s after that). The pill leaves the factor out until a clean window has been sent. (A reset changes
// neither; the step is no sign of one: a status event may carry a step older than the frames'.)
import { trackingText } from './tracking.js';

export const SETTLE_MS = 3500; // two measuring windows (2 s) + one status period (1 s) + slack

export const newSpeedWatch = () => ({ speed: null, status: null, since: -Infinity });

/** A status event or session view at wall time `now` (ms): restarts the wait when the speed or the status changed. */
export function watchSpeed(watch, { speed, status }, now) {
  const changed = speed !== watch.speed || status !== watch.status;
  return { speed, status, since: changed ? now : watch.since };
}

/** The measured factor, or null while it still describes the run before a change (or the run is not flying). */
export function measuredFactor(watch, run, now) {
  const rt = run.realtime_factor;
  if (!rt || run.status === 'paused' || now - watch.since < SETTLE_MS) return null;
  return rt;
}

/** "running · on plan 0.02 m · t = 1.20 s · step 120 · 0.25× · real-time ×0.25 · 3 steps dropped". */
export function runText(run, { dropped = 0, rt = null } = {}) {
  const tracking = trackingText(run);
  const parts = [run.status];
  if (tracking) parts.push(tracking);
  parts.push(`t = ${run.t.toFixed(2)} s`, `step ${run.step}`, `${run.speed}×`);
  if (rt) parts.push(`real-time ×${rt.toFixed(2)}`);
  if (dropped) parts.push(`${dropped} steps dropped`);
  return parts.join(' · ');
}
