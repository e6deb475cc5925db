// Reading what a canvas really shows: pixels of a colour, the vehicle's drawn pose, grid lines.
// The colours are those of web/src/scene.js and plots.js.
export const COLOURS = {
  background: [0x10, 0x15, 0x1b],
  body: [0xe6, 0xed, 0xf3],
  rotor1: [0xff, 0x8a, 0x3d],
  rotor2: [0x3d, 0xb8, 0xff],
  grid: [0x1e, 0x27, 0x31],
  axes: [0x3a, 0x4a, 0x5a],
  chartX: [0x4f, 0xc3, 0xf7], // the position chart's x (m) line
  chartY: [0xff, 0xb7, 0x4d], // and its y (m) line, drawn over x where they coincide
};

const near = (png, i, rgb, tol) => rgb.every((c, k) => Math.abs(png.data[i + k] - c) <= tol);

/** Pixels within `tol` of `rgb` in the square of half-size `half` around (cx, cy): [[x, y], ...]. */
export function matches(png, rgb, cx, cy, half, tol = 40) {
  const found = [];
  for (let y = Math.max(0, Math.round(cy - half)); y < Math.min(png.height, cy + half); y++) {
    for (let x = Math.max(0, Math.round(cx - half)); x < Math.min(png.width, cx + half); x++) {
      if (near(png, (y * png.width + x) * 4, rgb, tol)) found.push([x, y]);
    }
  }
  return found;
}

const mean = (pts, k) => pts.reduce((s, p) => s + p[k], 0) / pts.length;

/**
 * The vehicle's orientation as drawn around (cx, cy), in radians counter-clockwise from the
 * screen's +x (world x right, y up): the long axis of the body's pixels (its second moments),
 * turned to point from rotor 2 to rotor 1. null when no body is drawn there.
 */
export function drawnAngle(png, cx, cy, half) {
  const body = matches(png, COLOURS.body, cx, cy, half, 30);
  if (body.length < 10) return null;
  const [mx, my] = [mean(body, 0), mean(body, 1)];
  let sxx = 0;
  let syy = 0;
  let sxy = 0;
  for (const [x, y] of body) {
    sxx += (x - mx) ** 2;
    syy += (y - my) ** 2;
    sxy += (x - mx) * -(y - my); // world y is up, screen y down
  }
  let angle = 0.5 * Math.atan2(2 * sxy, sxx - syy);
  const r1 = matches(png, COLOURS.rotor1, cx, cy, half, 30);
  const r2 = matches(png, COLOURS.rotor2, cx, cy, half, 30);
  if (r1.length && r2.length) {
    const dx = mean(r1, 0) - mean(r2, 0);
    const dy = -(mean(r1, 1) - mean(r2, 1));
    if (dx * Math.cos(angle) + dy * Math.sin(angle) < 0) angle += Math.PI;
  }
  return { angle, bodyPixels: body.length, centre: [mx, my] };
}

/** The difference a − b of two angles, in (−π, π]. */
export function angleDiff(a, b) {
  const d = (a - b) % (2 * Math.PI);
  return d > Math.PI ? d - 2 * Math.PI : d <= -Math.PI ? d + 2 * Math.PI : d;
}

/**
 * How many pixels of column x (±1) belong to a line of colour `rgb` drawn over the background:
 * a line at a fractional pixel position is blended into two columns, so any mix of the two
 * colours counts, the background itself does not.
 */
export function columnCount(png, x, rgb) {
  const bg = COLOURS.background;
  const onLine = (i) => {
    let fromBg = 0;
    for (let k = 0; k < 3; k++) {
      const v = png.data[i + k];
      if (v < Math.min(bg[k], rgb[k]) - 2 || v > Math.max(bg[k], rgb[k]) + 2) return false;
      fromBg += Math.abs(v - bg[k]);
    }
    return fromBg >= 6;
  };
  let n = 0;
  for (let y = 0; y < png.height; y++) {
    for (let dx = -1; dx <= 1; dx++) {
      const xx = Math.round(x) + dx;
      if (xx >= 0 && xx < png.width && onLine((y * png.width + xx) * 4)) {
        n++;
        break;
      }
    }
  }
  return n;
}

/**
 * Pixels of colour `rgb` in the image (or in the rectangle `box` {x, y, width, height} of it), and
 * the span of columns they cover.
 */
export function colourExtent(png, rgb, tol = 30, box = { x: 0, y: 0, width: png.width, height: png.height }) {
  const colours = Array.isArray(rgb[0]) ? rgb : [rgb]; // one colour, or any of several
  let count = 0;
  let minX = Infinity;
  let maxX = -Infinity;
  for (let y = Math.max(0, Math.round(box.y)); y < Math.min(png.height, box.y + box.height); y++) {
    for (let x = Math.max(0, Math.round(box.x)); x < Math.min(png.width, box.x + box.width); x++) {
      if (!colours.some((c) => near(png, (y * png.width + x) * 4, c, tol))) continue;
      count++;
      minX = Math.min(minX, x);
      maxX = Math.max(maxX, x);
    }
  }
  return { count, span: count ? maxX - minX + 1 : 0 };
}
