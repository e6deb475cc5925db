// Which reference targets the scene lets the user drag, and the spec edit a drag makes.
// A setpoint has one target (reference.target). A schedule draws one pose marker per distinct
// target; dragging a marker moves the target of every segment that shares it (so on the flip
// the final marker at (3, 0) moves the last segment, on `vertical` the origin marker moves the
// start, the return and the final segments together). A circle has no target to drag.

const key = (t) => `${t[0]},${t[2]},${t[4]}`;
const ZEROS = [0, 0, 0, 0, 0, 0];
// Centimetres: enough for a target, and short in a shared URL.
const cm = (v) => Math.round(v * 100) / 100;

/** [{x, y, theta, segments}] where segments lists the schedule segments (null for a setpoint). */
export function draggableTargets(spec) {
  const ref = spec?.reference ?? {};
  if (ref.type === 'setpoint' && ref.target) {
    return [{ x: ref.target[0], y: ref.target[2], theta: ref.target[4], segments: null }];
  }
  if (ref.type !== 'schedule') return [];
  const byPose = new Map();
  (spec.controller?.schedule ?? []).forEach((segment, i) => {
    const target = segment.target ?? ZEROS;
    const k = key(target);
    if (!byPose.has(k)) byPose.set(k, { x: target[0], y: target[2], theta: target[4], segments: [] });
    byPose.get(k).segments.push(i);
  });
  return [...byPose.values()];
}

const moved = (target, x, y) => target.map((v, k) => (k === 0 ? cm(x) : k === 2 ? cm(y) : v));

/** The partial spec that puts `handle`'s target at (x, y) m, keeping its θ and velocities. */
export function targetPatch(spec, handle, x, y) {
  if (!handle.segments) return { reference: { target: moved(spec.reference.target, x, y) } };
  // Arrays replace (docs/API.md), so the whole schedule goes in the patch.
  const schedule = spec.controller.schedule.map((s, i) => (
    handle.segments.includes(i) ? { ...s, target: moved(s.target ?? ZEROS, x, y) } : s));
  return { controller: { schedule } };
}
