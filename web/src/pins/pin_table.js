// The bar and table under the charts: "pin run", "compare controllers", "clear pins", and one
// row of figures (the server's, figures.js) for the live run and for each pinned one, with its colour and
// an unpin button. It shows what it is given and reports what the user did.

const COLUMNS = [
  ['cost', 'cost', (v) => (Math.abs(v) >= 1e5 ? v.toExponential(2) : v.toPrecision(4))],
  ['maxPositionError', 'max err (m)', (v) => v.toFixed(3)],
  ['rmsPositionError', 'RMS err (m)', (v) => v.toFixed(3)],
  ['maxAbsU', 'max |u| (N)', (v) => v.toFixed(2)],
  ['saturatedSteps', 'sat. steps', (v) => String(v)],
  ['settleTime', 'settle (s)', (v) => (v === null ? '–' : v.toFixed(2))],
];

let el = {};

function button(text, title, onClick, label = null) {
  const b = document.createElement('button');
  b.type = 'button';
  b.textContent = text;
  b.title = title;
  if (label) b.setAttribute('aria-label', label); // the × says nothing to a screen reader
  b.addEventListener('click', onClick);
  return b;
}

/** root: the #pins section. on: pin(), compare(), clear(), unpin(name). */
export function init(root, on) {
  const bar = document.createElement('div');
  bar.className = 'pins-bar';
  el.pin = button('pin run', 'keep the live run as a faded overlay (at most 4)', () => on.pin());
  el.compare = button('compare controllers', 'fly LQR, TV-LQR, iLQR and MPC on this scenario and its pushes, as pins', () => on.compare());
  el.clear = button('clear pins', 'remove every pinned run', () => on.clear());
  bar.append(el.pin, el.compare, el.clear);
  const table = document.createElement('table');
  table.id = 'pin-table';
  const head = table.createTHead().insertRow();
  const titles = { 'sat. steps': 'saturated steps: a rotor at a thrust limit', 'settle (s)': 'from then on within 0.1 m of the reference' };
  for (const text of ['run', ...COLUMNS.map((c) => c[1]), '']) {
    head.append(Object.assign(document.createElement('th'), { textContent: text, title: titles[text] ?? '' }));
  }
  el.body = table.createTBody();
  el.unpin = on.unpin;
  root.replaceChildren(bar, table);
}

function nameCell(row, name, colour) {
  const cell = row.insertCell();
  cell.className = 'pin-name';
  cell.title = name;
  const swatch = document.createElement('i');
  swatch.style.background = colour ?? 'transparent';
  cell.append(swatch, name);
}

/**
 * rows: [{name, colour (null: the live run), metrics (figures.js, null: no steps yet)}].
 * state: {full (4 pins), comparing}.
 */
export function show(rows, { full, comparing }) {
  el.pin.disabled = full;
  el.pin.title = full ? 'at most 4 pins: unpin one first' : 'keep the live run as a faded overlay (at most 4)';
  el.compare.disabled = comparing;
  el.compare.textContent = comparing ? 'comparing…' : 'compare controllers';
  el.clear.disabled = rows.length <= 1;
  // The rows are rebuilt only when the pins change: the live row's figures change in place, so a
  // click on an × is never lost to a rebuild under the pointer.
  const key = JSON.stringify(rows.map((r) => [r.name, r.colour]));
  if (key !== el.key) build(rows);
  el.key = key;
  rows.forEach((r, i) => fill(el.body.rows[i], r.metrics));
}

function build(rows) {
  el.body.replaceChildren();
  for (const { name, colour } of rows) {
    const row = el.body.insertRow();
    row.dataset.run = colour ? 'pin' : 'live';
    row.dataset.name = name;
    nameCell(row, name, colour);
    for (const [key] of COLUMNS) row.insertCell().dataset.key = key;
    const action = row.insertCell();
    if (colour) action.append(button('×', `unpin ${name}`, () => el.unpin(name), `unpin ${name}`));
  }
}

function fill(row, metrics) {
  row.dataset.steps = String(metrics?.steps ?? 0);
  COLUMNS.forEach(([key, , format], k) => {
    const cell = row.cells[k + 1];
    const v = metrics?.[key];
    cell.dataset.value = v === undefined ? '' : JSON.stringify(v);
    cell.textContent = metrics ? format(v) : '';
  });
}
