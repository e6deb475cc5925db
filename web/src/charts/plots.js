// uPlot charts of the run (time on x, cursors synced) and of the solver (cost per iteration,
// solve time and iterations per re-plan). Data is columnar; setData runs once per animation frame at most.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { costNote, fixedTicks, replanRange } from './chart_axes.js';
import { referenceColumn, trackingColumns } from './tracking_columns.js';

const WINDOW_S = 10; // rolling window while flying; the whole run is shown when paused
const SYNC_KEY = 'quadlab-time';
const DASH = [6, 4];
const AXIS = { stroke: '#8a9aa9', grid: { stroke: '#1e2731', width: 1 }, ticks: { stroke: '#2a3643', width: 1 } };

const line = (label, stroke, extra = {}) => ({ label, stroke, width: 1.5, points: { show: false }, ...extra });
const ref = (label, stroke) => line(label, stroke, { dash: DASH, width: 1 });
const constant = (n, value) => new Array(n).fill(value ?? null);
// A flat signal (hover at rest) gets a ±0.5 band instead of uPlot's 0…100 default.
const yRange = (u, min, max) => (max - min < 1e-6 ? [min - 0.5, max + 0.5] : uPlot.rangeNum(min, max, 0.1, true));
const WHOLE = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000]; // re-plans are counted
const fromZero = (u, min, max) => [0, max > 0 ? max * 1.1 : 1];
const sci = (u, values) => values.map((v) => (v == null ? '' : v.toExponential(0)));
const ticks = (u, values) => fixedTicks(values);
const TITLE = { labelSize: 14, labelFont: '11px system-ui, sans-serif', font: '11px system-ui, sans-serif' };

// The y range holds the overlay's lines too (their values within the x range shown).
function withOverlay(u, chart, min, max) {
  const extent = overlay?.extent(chart, u.scales.x);
  if (!extent) return [min, max];
  return [Math.min(min ?? extent[0], extent[0]), Math.max(max ?? extent[1], extent[1])];
}

// Each time chart: its series, how to cut its columns out of the RunLog from index i0, and the
// columns of another run that an overlay draws over it (`overlaid`).
const TIME_CHARTS = [
  {
    id: 'position',
    unit: 'position (m)',
    series: [line('x (m)', '#4fc3f7'), ref('x ref', '#4fc3f7'), line('y (m)', '#ffb74d'), ref('y ref', '#ffb74d')],
    columns: (log, i0) => [log.z[0], log.zDes[0], log.z[2], log.zDes[2]].map((c) => c.slice(i0)),
    overlaid: (log) => [log.z[0], log.z[2]],
  },
  {
    id: 'attitude',
    unit: 'θ (rad)',
    series: [line('θ (rad)', '#c77dff'), ref('θ ref', '#c77dff')],
    columns: (log, i0) => [log.z[4], log.zDes[4]].map((c) => c.slice(i0)),
    overlaid: (log) => [log.z[4]],
  },
  {
    id: 'velocity',
    unit: 'm/s, rad/s',
    series: [line('vx (m/s)', '#4fc3f7'), line('vy (m/s)', '#ffb74d'), line('ω (rad/s)', '#c77dff')],
    columns: (log, i0) => [log.z[1], log.z[3], log.z[5]].map((c) => c.slice(i0)),
    overlaid: (log) => [log.z[1], log.z[3], log.z[5]],
  },
  {
    id: 'thrust',
    unit: 'thrust (N)',
    series: [
      line('u1 (N)', '#ff8a3d'),
      line('u2 (N)', '#3db8ff'),
      ref('hover mg/2', '#8fd16a'),
      ref('u min', '#ef5350'),
      ref('u max', '#ef5350'),
    ],
    columns: (log, i0, { hover, uMin, uMax }) => {
      const n = log.length - i0;
      return [log.u[0].slice(i0), log.u[1].slice(i0), constant(n, hover), constant(n, uMin), constant(n, uMax)];
    },
    overlaid: (log) => [log.u[0], log.u[1]],
  },
  {
    // How far off the vehicle flies: from the plan in force (none for a saved run, which holds no
    // plans) and from the reference; a pin's line is its distance from the reference.
    id: 'tracking',
    unit: 'error (m)',
    series: [line('from plan (m)', '#8fd16a'), line('from ref (m)', '#c77dff')],
    columns: (log, i0, limits, planAt) => trackingColumns(log, i0, planAt),
    overlaid: (log) => [referenceColumn(log)],
  },
];

const charts = new Map(); // id → {plot, box}
let model = null;
let frameRequested = false;
let drawn = { version: -1, live: null, cost: -1, solves: -1, overlay: null };
// Other runs' lines over the time charts, from whoever holds those runs (the pins):
// {extent(chart, xScale) → [lo, hi] | null, draw(chart, u)}, or null for none.
let overlay = null;
let cursorT = null; // the replayed t: a line on every time chart (null: none)
let cursorMoved = false;
const cursorsDrawn = {}; // id → {t, x (CSS px from the canvas's left)} as last drawn, for tests
let hover = () => {};
let pick = () => {};
const PICK_SLOP_PX = 3; // a press that moves further is a drag-zoom, not a click
const PICK_DELAY_MS = 250; // a second click within this is a double-click (undo the zoom), not a pick
const CURSOR = '#ffffff'; // no series is white
// A drag over a time chart zooms every time chart to its t range, and the zoom holds while live
// (the rolling window stops) until a double-click or the "follow" button.
let zoom = null; // {min, max} (s) or null
let zoomButton = null;

// The replay cursor: a vertical line at cursorT across the plotting area, after uPlot drew.
function drawCursor(id, u) {
  const { left, top, width, height } = u.bbox;
  // On a whole canvas pixel: a 2 px line then covers two pixel columns fully, not three in part.
  const x = cursorT === null ? NaN : Math.round(u.valToPos(cursorT, 'x', true));
  if (!(x >= left && x <= left + width)) {
    delete cursorsDrawn[id];
    return;
  }
  const ctx = u.ctx;
  ctx.save();
  ctx.strokeStyle = CURSOR;
  ctx.setLineDash([]); // the reference series leave their dash and alpha set
  ctx.globalAlpha = 1;
  ctx.lineWidth = 2 * uPlot.pxRatio; // uPlot 1.6 keeps the ratio on the class, not the chart
  ctx.beginPath();
  ctx.moveTo(x, top);
  ctx.lineTo(x, top + height);
  ctx.stroke();
  ctx.restore();
  cursorsDrawn[id] = { t: cursorT, x: x / uPlot.pxRatio };
}

function makeChart(box, options, data) {
  const plot = new uPlot({ ...options, width: box.clientWidth, height: 100 }, data, box);
  // The legend wraps to the chart's width, which uPlot applies only after setSize returns: once
  // the new width is in place, measure the legend again (a window narrowed from 1280 to 1024 px
  // cut the wrapped legend off).
  let legendUsed = null;
  const fit = () => {
    legendUsed = plot.root.querySelector('.u-legend')?.offsetHeight ?? 0;
    plot.setSize({ width: box.clientWidth, height: Math.max(60, box.clientHeight - legendUsed - 4) });
  };
  plot.hooks.setSize = [...(plot.hooks.setSize ?? []), () => {
    const legend = plot.root.querySelector('.u-legend')?.offsetHeight ?? 0;
    if (legendUsed !== null && legend !== legendUsed) requestAnimationFrame(fit);
  }];
  new ResizeObserver(fit).observe(box);
  fit();
  return plot;
}

/** Builds the charts inside elements found by id: chart-position, chart-attitude, ... */
export function init(root) {
  for (const chart of TIME_CHARTS) {
    const box = root.querySelector(`#chart-${chart.id}`);
    const options = {
      scales: { x: { time: false }, y: { range: (u, min, max) => yRange(u, ...withOverlay(u, chart, min, max)) } },
      cursor: { sync: { key: SYNC_KEY }, drag: { x: true, y: false, setScale: false } },
      hooks: { draw: [(u) => overlay?.draw(chart, u), (u) => drawCursor(chart.id, u)], setSelect: [zoomToSelection] },
      axes: [AXIS, { ...AXIS, ...TITLE, label: chart.unit, size: 44, values: ticks }],
      series: [{ label: 't (s)', value: (u, v) => (v == null ? '–' : v.toFixed(2)) }, ...chart.series],
    };
    const empty = [[], ...chart.series.map(() => [])];
    const plot = makeChart(box, options, empty);
    // Hovering a chart reports its t (the replay moves there); offsetX is within the plotting area.
    plot.over.addEventListener('mousemove', (e) => hover(plot.posToVal(e.offsetX, 'x')));
    plot.over.addEventListener('dblclick', () => setZoom(null));
    listenForPicks(plot);
    charts.set(chart.id, { plot, chart });
  }
  zoomButton = document.createElement('button');
  zoomButton.type = 'button';
  zoomButton.id = 'charts-follow';
  zoomButton.textContent = 'zoomed · follow the run';
  zoomButton.title = 'drag over a chart to zoom in time; this (or a double-click on a chart) undoes it';
  zoomButton.hidden = true;
  zoomButton.addEventListener('click', () => setZoom(null));
  root.querySelector('#charts').append(zoomButton);
  charts.set('cost', {
    plot: makeChart(root.querySelector('#chart-cost'), {
      scales: { x: { time: false }, y: { distr: 3 } }, // log scale: cost falls over decades
      axes: [AXIS, { ...AXIS, ...TITLE, label: 'cost', size: 48, values: sci }],
      series: [{ label: 'iteration' }, line('iLQR cost', '#8fd16a', { points: { show: true, size: 4 } })],
    }, [[], []]),
  });
  const note = document.createElement('p');
  note.className = 'chart-note';
  note.hidden = true;
  root.querySelector('#chart-cost').append(note);
  charts.get('cost').note = note;
  // One point per re-plan (each PATCH's re-solve; for MPC every re-plan of its moving window).
  charts.set('solves', {
    plot: makeChart(root.querySelector('#chart-solves'), {
      scales: { x: { time: false, range: (u, min, max) => replanRange(min, max) }, ms: { range: fromZero }, it: { range: fromZero } },
      axes: [
        { ...AXIS, label: 're-plan', labelSize: 14, size: 28, incrs: WHOLE },
        { ...AXIS, scale: 'ms', label: 'solve (ms)', labelSize: 14, size: 48, values: ticks },
        { ...AXIS, scale: 'it', side: 1, label: 'iterations', labelSize: 14, size: 40, grid: { show: false } },
      ],
      series: [
        { label: 're-plan' },
        line('solve (ms)', '#ffd54a', { scale: 'ms', points: { show: true, size: 4 } }),
        line('iterations', '#4fc3f7', { scale: 'it', width: 1, points: { show: true, size: 3 } }),
      ],
    }, [[], [], []]),
  });
}

/**
 * model: {log (RunLog), live (rolling window?), limits: {hover, uMin, uMax}, controller (its type),
 *         holding (the live run is past its horizon: an empty cost chart says why),
 *         overlay: {extent, draw} or null (other runs over the time charts; a new object redraws),
 *         planAt: n → the plan in force at step n ({from, z}) or null, for the tracking chart (null: none),
 *         cost: {version, iterations[], costs[]}, solves: {version, n[], ms[], iterations[]}}.
 * Redraws on the next animation frame, only what changed.
 */
export function update(next) {
  model = next;
  requestDraw();
}

function requestDraw() {
  if (frameRequested) return;
  frameRequested = true;
  requestAnimationFrame(draw);
}

/** The replay cursor at t (s) on every time chart, or none (null). */
export function setCursorTime(t) {
  if (t === cursorT) return;
  cursorT = t;
  cursorMoved = true;
  requestDraw();
}

// The selection a drag left on a chart becomes the zoom of every time chart.
function zoomToSelection(u) {
  const { left, width } = u.select;
  if (width < 3) return; // a click, not a drag
  u.setSelect({ left: 0, top: 0, width: 0, height: 0 }, false);
  setZoom({ min: u.posToVal(left, 'x'), max: u.posToVal(left + width, 'x') });
}

function setZoom(next) {
  if (next === null && zoom === null) return;
  zoom = next;
  zoomButton.hidden = zoom === null;
  drawn.version = -1; // re-cut the data: the whole run while zoomed, the rolling window after
  requestDraw();
}

/** The time charts' zoom {min, max} (s), or null while they follow the run. */
export const zoomed = () => zoom && { ...zoom };

/** onT(t) is called with the t under the mouse while it moves over a time chart. */
export function onHover(onT) {
  hover = onT;
}

/** onT(t) is called with the t clicked on a time chart (a click, not a drag or a double-click). */
export function onPick(onT) {
  pick = onT;
}

// A single click, told apart from a drag-zoom (it moved) and from a double-click (a second one came).
function listenForPicks(plot) {
  let downX = NaN;
  let timer = null;
  plot.over.addEventListener('mousedown', (e) => { downX = e.offsetX; });
  plot.over.addEventListener('click', (e) => {
    clearTimeout(timer);
    if (e.detail !== 1 || Math.abs(e.offsetX - downX) > PICK_SLOP_PX) return;
    const t = plot.posToVal(e.offsetX, 'x');
    timer = setTimeout(() => pick(t), PICK_DELAY_MS);
  });
}

function draw() {
  frameRequested = false;
  if (!model) return;
  const { log, live, limits, cost, solves, controller, holding } = model;
  overlay = model.overlay ?? null;
  // LQR and TV-LQR do not iterate: a note says so in place of an empty cost chart.
  const { note, plot: costPlot } = charts.get('cost');
  const text = costNote(controller, { holding, points: cost.costs.filter((c) => c > 0).length });
  note.hidden = !text;
  note.textContent = text ?? '';
  costPlot.root.hidden = Boolean(text);
  // A saved run's log has its own version count: a change of log redraws too.
  if (log !== drawn.log || log.version !== drawn.version || live !== drawn.live || overlay !== drawn.overlay) {
    const tLast = log.length ? log.t[log.length - 1] : 0;
    const i0 = live && !zoom ? log.indexAtTime(tLast - WINDOW_S) : 0;
    const t = log.t.slice(i0);
    for (const chart of TIME_CHARTS) {
      const { plot } = charts.get(chart.id);
      plot.setData([t, ...chart.columns(log, i0, limits, model.planAt)]);
      if (zoom) plot.setScale('x', zoom); // setData re-fitted x to the data
    }
    drawn = { ...drawn, version: log.version, live, log, overlay };
    cursorMoved = false; // setData redrew the cursor too
  }
  if (cursorMoved) {
    for (const chart of TIME_CHARTS) charts.get(chart.id).plot.redraw(false, false);
    cursorMoved = false;
  }
  if (cost.version !== drawn.cost) {
    // A log scale cannot show cost ≤ 0 (an exact fit); drop such points.
    const keep = cost.costs.map((c, i) => (c > 0 ? i : -1)).filter((i) => i >= 0);
    charts.get('cost').plot.setData([keep.map((i) => cost.iterations[i]), keep.map((i) => cost.costs[i])]);
    drawn.cost = cost.version;
  }
  if (solves.version !== drawn.solves) {
    charts.get('solves').plot.setData([solves.n, solves.ms, solves.iterations]);
    drawn.solves = solves.version;
  }
}

/** Each chart's axis titles (null where none), drawn on its canvas, for tests. */
export function axisTitles() {
  return Object.fromEntries([...charts].map(([id, { plot }]) => [id, plot.axes.map((a) => a.label ?? null)]));
}

/** Each chart's x range [min, max], for tests. */
export function xRanges() {
  return Object.fromEntries([...charts].map(([id, { plot }]) => [id, [plot.scales.x.min, plot.scales.x.max]]));
}

/** Points per time chart, for tests. */
export function lengths() {
  return Object.fromEntries([...charts].map(([id, { plot }]) => [id, plot.data[0].length]));
}

/** Each time chart's replay cursor as drawn ({t, x}), for tests. */
export const cursors = () => structuredClone(cursorsDrawn);
