// The sweep panel's canvases: the heat map over a 2-D grid (axis labels, a colour legend, the
// selected cell outlined) and the histogram of one cell's seeds. Colours and bins come from
// sweep_grid.js; this file only paints and says where it painted (for clicks and tests).
import { colourOf, domain, palette, short } from './sweep_grid.js';

const TEXT = '#d8e1e8';
const MUTED = '#8a9aa9';
const PANEL = '#10151b';
const UNFINISHED = '#1e2731';
const FONT = '11px system-ui, sans-serif';

/** Sizes the canvas's backing store to its CSS box (× devicePixelRatio); returns a 2-D context in CSS pixels. */
function context(canvas) {
  const ratio = window.devicePixelRatio || 1;
  const { width, height } = canvas.getBoundingClientRect();
  canvas.width = Math.max(1, Math.round(width * ratio));
  canvas.height = Math.max(1, Math.round(height * ratio));
  const ctx = canvas.getContext('2d');
  ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
  ctx.fillStyle = PANEL;
  ctx.fillRect(0, 0, width, height);
  ctx.font = FONT;
  return { ctx, width, height };
}

const rgb = (c) => `rgb(${c[0]} ${c[1]} ${c[2]})`;
// Black text on the palette's light end, white on its dark end.
const ink = (c) => (0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2] > 140 ? '#0b0f14' : '#ffffff');

/**
 * m: {z (rows × cols), rowAxis {label, values} (null for 1-D), colAxis {label, values}, log,
 * selected (cell indices [i, j] or null), title}. Row 0 is drawn at the bottom (values grow up).
 * Returns the layout: {x0, y0, cw, ch, rows, cols, domain} in CSS pixels of the canvas.
 */
export function drawHeatmap(canvas, m) {
  const { ctx, width, height } = context(canvas);
  const rows = m.z.length;
  const cols = m.z[0].length;
  const dom = domain(m.z, m.log);
  const pad = { left: m.rowAxis ? 64 : 16, right: 70, top: 20, bottom: 38 };
  const cw = (width - pad.left - pad.right) / cols;
  const ch = (height - pad.top - pad.bottom) / rows;
  const x0 = pad.left;
  const y0 = pad.top;

  ctx.fillStyle = TEXT;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'top';
  ctx.fillText(m.title, x0, 4);
  for (let i = 0; i < rows; i++) {
    for (let j = 0; j < cols; j++) {
      const v = m.z[i][j];
      const c = colourOf(v, dom, m.log);
      const x = x0 + j * cw;
      const y = y0 + (rows - 1 - i) * ch;
      ctx.fillStyle = c ? rgb(c) : UNFINISHED;
      ctx.fillRect(x + 0.5, y + 0.5, cw - 1, ch - 1);
      if (c && cw > 34 && ch > 16) {
        ctx.fillStyle = ink(c);
        ctx.textAlign = 'center';
        ctx.textBaseline = 'middle';
        ctx.fillText(short(v), x + cw / 2, y + ch / 2);
      }
    }
  }
  if (m.selected) {
    const [i, j] = m.selected;
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 2;
    ctx.strokeRect(x0 + j * cw + 1, y0 + (rows - 1 - i) * ch + 1, cw - 2, ch - 2);
  }

  // Axis values under the columns and left of the rows, then the axes' names.
  ctx.fillStyle = MUTED;
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  const every = (n, size) => Math.max(1, Math.ceil(n / Math.max(1, Math.floor(size / 40))));
  const stepX = every(cols, cols * cw);
  m.colAxis.values.forEach((v, j) => j % stepX === 0 && ctx.fillText(short(v), x0 + (j + 0.5) * cw, y0 + rows * ch + 3));
  ctx.fillStyle = TEXT;
  ctx.fillText(m.colAxis.label, x0 + (cols * cw) / 2, y0 + rows * ch + 18);
  if (m.rowAxis) {
    ctx.fillStyle = MUTED;
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    const stepY = every(rows, rows * ch * 2); // a label every 20 px at most
    m.rowAxis.values.forEach((v, i) => i % stepY === 0 && ctx.fillText(short(v), x0 - 6, y0 + (rows - 0.5 - i) * ch));
    ctx.save();
    ctx.translate(12, y0 + (rows * ch) / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.fillStyle = TEXT;
    ctx.textAlign = 'center';
    ctx.fillText(m.rowAxis.label, 0, 0);
    ctx.restore();
  }
  legend(ctx, { x: width - pad.right + 14, y: y0, h: rows * ch, dom, log: m.log });
  return { x0, y0, cw, ch, rows, cols, domain: dom };
}

// The colour bar: the palette bottom (low) to top (high), its ends labelled, +∞ in red below.
function legend(ctx, { x, y, h, dom, log }) {
  const w = 12;
  const barH = Math.max(20, h - 22);
  for (let k = 0; k < barH; k++) {
    ctx.fillStyle = rgb(palette(1 - k / (barH - 1)));
    ctx.fillRect(x, y + k, w, 1.5);
  }
  ctx.fillStyle = MUTED;
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  if (dom) {
    ctx.fillText(short(dom[1]), x + w + 4, y + 5);
    ctx.fillText(short(dom[0]), x + w + 4, y + barH - 5);
    if (log) ctx.fillText('log', x + w + 4, y + barH / 2);
  }
  ctx.fillStyle = rgb(colourOf(Infinity));
  ctx.fillRect(x, y + barH + 8, w, 10);
  ctx.fillStyle = MUTED;
  ctx.fillText('∞', x + w + 4, y + barH + 13);
}

/** The cell under a point (CSS pixels of the canvas) as indices [i, j], or null. */
export function cellUnder(layout, x, y) {
  if (!layout) return null;
  const j = Math.floor((x - layout.x0) / layout.cw);
  const r = Math.floor((y - layout.y0) / layout.ch);
  if (j < 0 || j >= layout.cols || r < 0 || r >= layout.rows) return null;
  return [layout.rows - 1 - r, j];
}

/** The centre of cell [i, j] in CSS pixels of the canvas. */
export const cellCentre = (layout, [i, j]) => ({
  x: layout.x0 + (j + 0.5) * layout.cw,
  y: layout.y0 + (layout.rows - 0.5 - i) * layout.ch,
});

/** h: histogram() of one cell's seeds; label: the metric's name. +∞ (lost) runs get a red bar at the right. */
export function drawHistogram(canvas, h, label) {
  const { ctx, width, height } = context(canvas);
  const pad = { left: 30, right: 10, top: 8, bottom: 30 };
  const bars = h.counts.length + (h.infinite ? 1 : 0);
  if (!bars) return;
  const top = Math.max(...h.counts, h.infinite);
  const bw = (width - pad.left - pad.right) / bars;
  const plotH = height - pad.top - pad.bottom;
  const bar = (k, n, colour) => {
    const bh = (n / top) * plotH;
    ctx.fillStyle = colour;
    ctx.fillRect(pad.left + k * bw + 1, pad.top + plotH - bh, bw - 2, bh);
  };
  h.counts.forEach((n, k) => bar(k, n, '#4fc3f7'));
  if (h.infinite) bar(h.counts.length, h.infinite, rgb(colourOf(Infinity)));
  ctx.fillStyle = MUTED;
  ctx.textBaseline = 'top';
  ctx.textAlign = 'right';
  ctx.fillText(String(top), pad.left - 4, pad.top);
  ctx.fillText('0', pad.left - 4, pad.top + plotH - 10);
  ctx.textAlign = 'left';
  if (h.edges.length) ctx.fillText(short(h.edges[0]), pad.left, pad.top + plotH + 3);
  ctx.textAlign = 'right';
  if (h.edges.length) ctx.fillText(short(h.edges[h.edges.length - 1]), pad.left + h.counts.length * bw, pad.top + plotH + 3);
  if (h.infinite) {
    ctx.textAlign = 'center';
    ctx.fillText('∞', pad.left + (bars - 0.5) * bw, pad.top + plotH + 3);
  }
  ctx.fillStyle = TEXT;
  ctx.textAlign = 'center';
  ctx.fillText(`${label} (seeds per bin)`, pad.left + (width - pad.left - pad.right) / 2, pad.top + plotH + 16);
}
