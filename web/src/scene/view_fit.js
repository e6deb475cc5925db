// What "fit view" frames, and when a new plan needs it: the boxes are [xMin, yMin, xMax, yMax] (m).

/** The box around a plan's positions, or null for a plan without a path (LQR holding). */
export function planBounds(plan) {
  const points = (plan?.z ?? []).filter((z) => Number.isFinite(z[0]) && Number.isFinite(z[2]));
  if (!points.length) return null;
  const xs = points.map((z) => z[0]);
  const ys = points.map((z) => z[2]);
  return [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)];
}

/** The smallest box holding every given box (nulls skipped). */
export function union(...boxes) {
  const some = boxes.filter(Boolean);
  if (!some.length) return null;
  return [
    Math.min(...some.map((b) => b[0])), Math.min(...some.map((b) => b[1])),
    Math.max(...some.map((b) => b[2])), Math.max(...some.map((b) => b[3])),
  ];
}

/** Is `box` inside `view`, `margin` m clear of its edges? */
export function inside(box, view, margin = 0) {
  return box[0] >= view[0] + margin && box[1] >= view[1] + margin && box[2] <= view[2] - margin && box[3] <= view[3] - margin;
}
