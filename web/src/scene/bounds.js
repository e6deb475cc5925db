// The box the camera frames when a session starts: every place the spec says the vehicle will be.

/** [xMin, yMin, xMax, yMax] (m) around the start, the circle, the setpoint and every segment's target. */
export function specBounds(spec) {
  const points = [[spec.initial_state[0], spec.initial_state[2]]];
  const ref = spec.reference;
  if (ref.type === 'circle') points.push([-ref.radius, -ref.radius], [ref.radius, ref.radius]);
  if (ref.target) points.push([ref.target[0], ref.target[2]]);
  for (const s of spec.controller.schedule ?? []) points.push([s.target[0], s.target[2]]);
  const xs = points.map((p) => p[0]);
  const ys = points.map((p) => p[1]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

/** [xMin, yMin, xMax, yMax] (m) around every position flown in a log (a saved run opened for replay). */
export function runBounds(log) {
  const finite = (column) => column.filter((v) => Number.isFinite(v));
  const [xs, ys] = [finite(log.z[0]), finite(log.z[2])];
  if (!xs.length || !ys.length) return [-1, -1, 1, 1];
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}
