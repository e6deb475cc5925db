// Pinned runs drawn over a time chart (plots.js): each of the chart's overlaid columns as a faded
// line in the pin's colour, under the replay cursor, clipped to the plotting area. The charts know
// no pins: pinOverlay hands them the hook they call.
import uPlot from 'uplot';

export const PIN_ALPHA = 0.6; // faded: the live run's lines stay in front

// The index range of t within [min, max] (t rises).
function within(t, min, max) {
  let i0 = 0;
  while (i0 < t.length && t[i0] < min) i0++;
  let i1 = t.length;
  while (i1 > i0 && t[i1 - 1] > max) i1--;
  return [i0, i1];
}

/** [lo, hi] of the pins' columns for `chart` within the x scale's range, or null for none. */
export function pinExtent(chart, pins, x) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const { log } of pins) {
    const [i0, i1] = x.min == null ? [0, log.length] : within(log.t, x.min, x.max);
    for (const column of chart.overlaid(log)) {
      for (let i = i0; i < i1; i++) {
        const v = column[i];
        if (v === null || !Number.isFinite(v)) continue;
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
    }
  }
  return lo <= hi ? [lo, hi] : null;
}

function polyline(u, ctx, t, column, i0, i1) {
  let open = false;
  for (let i = i0; i < i1; i++) {
    const v = column[i];
    if (v === null || !Number.isFinite(v)) {
      open = false;
      continue;
    }
    const px = u.valToPos(t[i], 'x', true);
    const py = u.valToPos(v, 'y', true);
    if (open) ctx.lineTo(px, py);
    else ctx.moveTo(px, py);
    open = true;
  }
}

/** uPlot draw hook: the pins ([{colour, log}]) over chart `chart` of plot u. */
export function drawPins(chart, u, pins) {
  if (!pins.length || u.scales.x.min == null) return;
  const { left, top, width, height } = u.bbox;
  const ctx = u.ctx;
  ctx.save();
  ctx.beginPath();
  ctx.rect(left, top, width, height);
  ctx.clip();
  ctx.globalAlpha = PIN_ALPHA;
  ctx.lineWidth = 1.5 * uPlot.pxRatio;
  ctx.setLineDash([]);
  for (const { colour, log } of pins) {
    const [i0, i1] = within(log.t, u.scales.x.min, u.scales.x.max);
    ctx.strokeStyle = colour;
    ctx.beginPath();
    for (const column of chart.overlaid(log)) polyline(u, ctx, log.t, column, Math.max(0, i0 - 1), Math.min(log.length, i1 + 1));
    ctx.stroke();
  }
  ctx.restore();
}

/** The charts' overlay hook ({extent, draw}) for `pins` ([{colour, log}]); a new one redraws them. */
export function pinOverlay(pins) {
  return { extent: (chart, x) => pinExtent(chart, pins, x), draw: (chart, u) => drawPins(chart, u, pins) };
}
