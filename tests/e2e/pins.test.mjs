// Issue 10, item 1 (pin and compare) and the dashboard half of item 2 (compare controllers), in
// real Chromium against the real server. A pinned run is drawn faded in its colour in the scene
// and the charts (read from the pixels), survives a reload (local storage) and goes into the link
// (flown again where local storage does not hold it); the table's figures are checked against
// the server's own (a POST /api/compare of the same spec, computed in C++), never against the
// page's code.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { PNG, REPO, debug, inTab, screenshotPath, useServerAndBrowser } from './harness.mjs';
import { COLOURS, matches } from './pixels.mjs';

const env = useServerAndBrowser();
const PIN_COLOURS = ['#ff4fd8', '#2fe6a8', '#c6ff3d', '#6f7bff']; // web/src/pins.js
const PIN_ALPHA = 0.6; // pin_overlay.js and scene.js: faded
const COLUMNS = { cost: 'cost', maxPositionError: 'max_position_error', rmsPositionError: 'rms_position_error', maxAbsU: 'max_abs_u', saturatedSteps: 'saturated_steps', settleTime: 'settle_time' };

const hashOf = (scenario, speed, spec) => `#scenario=${scenario}&speed=${speed}&spec=${encodeURIComponent(JSON.stringify(spec))}`;
const pinsOf = (page) => debug(page, () => window.__quadlab.pins());

// A pin's colour as drawn at PIN_ALPHA over the dark background.
function faded(hex) {
  const rgb = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
  return rgb.map((c, k) => Math.round(PIN_ALPHA * c + (1 - PIN_ALPHA) * COLOURS.background[k]));
}

async function shot(locator, name) {
  return PNG.sync.read(await locator.screenshot(name ? { path: screenshotPath(name) } : {}));
}

const count = (png, hex) => matches(png, faded(hex), png.width / 2, png.height / 2, Math.max(png.width, png.height), 24).length;

/** The server's table row for `spec` flown alone: POST /api/compare, one variant with no patch. */
async function serverRow(spec) {
  const res = await fetch(`${env.server.url}/api/compare`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ base: spec, variants: [{ name: 'run', patch: {} }] }),
  });
  assert.equal(res.status, 200, await res.clone().text());
  return (await res.json()).table[0];
}

/** The table's rows as shown: name, and each figure's exact value (data-value) and text. */
function tableRows(page) {
  return page.$$eval('#pin-table tbody tr', (rows) => rows.map((tr) => ({
    run: tr.dataset.run,
    name: tr.dataset.name,
    cells: Object.fromEntries([...tr.querySelectorAll('td[data-key]')].map((td) => [td.dataset.key, { value: td.dataset.value === '' ? undefined : JSON.parse(td.dataset.value), text: td.textContent }])),
  })));
}

function assertRow(row, server, what) {
  for (const [key, field] of Object.entries(COLUMNS)) {
    const got = row.cells[key].value;
    const want = server[field];
    if (want === null || Number.isInteger(want)) assert.equal(got, want, `${what}: ${key}`);
    else assert.ok(Math.abs(got - want) <= 1e-9 * Math.max(1, Math.abs(want)), `${what}: ${key} ${got} vs the server's ${want}`);
    assert.ok(row.cells[key].text.length > 0, `${what}: ${key} is written`);
  }
}

const waitForStep = (page, n) => page.waitForFunction((k) => {
  const { log } = window.__quadlab;
  return log.length && log.n[log.length - 1] >= k;
}, n, { timeout: 30_000, polling: 100 });

// The circle loops (on_end: loop) every 2.5 s at 4×: a shot taken just after a loop shows a
// chart of 0.2 s where the pins lie under the live line (seen in CI). Pause the run between
// step n and the loop, the charts then show the whole run so far; a loop that came first is
// flown again.
async function pauseAfterStep(page, n) {
  const id = await debug(page, () => window.__quadlab.sessionId);
  const command = (action) => fetch(`${env.server.url}/api/sessions/${id}/commands`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ action }),
  });
  for (let attempt = 0; attempt < 3; attempt++) {
    await waitForStep(page, n);
    await command('pause');
    await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused', null, { timeout: 5000 });
    if (await debug(page, (k) => window.__quadlab.log.n.at(-1) >= k, n)) return;
    await command('resume');
  }
  assert.fail(`the run kept looping before step ${n}`);
}

test('a pinned run: faded in the scene and the position chart, kept across a reload, its row the server\'s figures for that run', async () => {
  const disturbance = { enabled: true, magnitude: 3, period_steps: 100 };
  const specA = { horizon: 300, disturbance: { ...disturbance, seed: 3 } };
  const specB = { horizon: 300, disturbance: { ...disturbance, seed: 4 } };
  await inTab(env.browser, `${env.server.url}/${hashOf('hover', 2, specA)}`, async (page) => {
    await waitForStep(page, 300); // the whole horizon flown (then the hold law flies on)
    assert.equal(await debug(page, () => window.__quadlab.log.dropped), 0, 'every step reached the page');
    const before = { scene: await shot(page.locator('#scene canvas')), chart: await shot(page.locator('#chart-position canvas')) };
    await page.getByRole('button', { name: 'pin run' }).click();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 1);
    const [pinned] = (await pinsOf(page)).pins;
    assert.equal(pinned.steps, 301, 'the steps 0..N of the run');
    // Named by what changed from hover's defaults, in words: not the period, which is hover's own.
    for (const part of ['horizon=300', 'pushes on', 'push 3', 'seed 3']) assert.ok(pinned.name.split(' · ').includes(part), `"${part}" in ${pinned.name}`);
    assert.doesNotMatch(pinned.name, /every|period|enabled|[{}]/, pinned.name);
    assert.equal(pinned.colour, PIN_COLOURS[0]);

    // A reload on another seed: the pin comes back from local storage, the live run is new.
    await page.evaluate((hash) => { window.location.hash = hash; }, hashOf('hover', 2, specB));
    await page.reload();
    await page.waitForFunction(() => window.__quadlab.sessionId && window.__quadlab.log.length > 5);
    assert.deepEqual((await pinsOf(page)).pins.map((p) => p.name), [pinned.name], 'the pin survived the reload');
    await waitForStep(page, 300);
    assert.match(page.url(), /pins=/, 'the link names the pin');

    // The overlay, in its colour, faded: in the scene and in the position chart.
    await page.waitForFunction(() => window.__quadlab.sceneStats().pinPaths === 1);
    const after = { scene: await shot(page.locator('#scene canvas'), 'pins-scene'), chart: await shot(page.locator('#chart-position canvas'), 'pins-chart') };
    for (const where of ['scene', 'chart']) {
      const [was, is] = [count(before[where], PIN_COLOURS[0]), count(after[where], PIN_COLOURS[0])];
      assert.ok(was <= 5 && is >= 20, `${where}: the pin's faded colour in ${is} pixels (${was} before the pin)`);
    }

    // The table: the live run (seed 4) and the pin (seed 3), each against the server's figures.
    await page.waitForFunction(() => document.querySelectorAll('#pin-table tbody tr').length === 2);
    await page.waitForFunction(() => document.querySelector('#pin-table tr[data-run=live]').dataset.steps === '301');
    const [live, pin] = await tableRows(page);
    assert.equal(live.run, 'live');
    assert.equal(pin.name, pinned.name);
    assertRow(pin, await serverRow({ scenario: 'hover', ...specA }), 'the pinned run');
    assertRow(live, await serverRow({ scenario: 'hover', ...specB }), 'the live run');
    await page.getByRole('button', { name: 'clear pins' }).click();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 0);
  });
});

test('compare controllers: LQR, TV-LQR, iLQR and MPC on the same pushes as four pins, their rows the server\'s table, flown again from the link', async () => {
  const spec = { disturbance: { enabled: true, magnitude: 1.5 } };
  await inTab(env.browser, `${env.server.url}/${hashOf('circle', 4, spec)}`, async (page) => {
    const answer = page.waitForResponse((r) => r.url().endsWith('/api/compare') && r.request().method() === 'POST');
    await page.getByRole('button', { name: 'compare controllers' }).click();
    const response = await answer;
    const sent = JSON.parse(response.request().postData());
    assert.deepEqual(sent.base, { scenario: 'circle', ...spec }, 'the live scenario and edits');
    assert.deepEqual(sent.variants.map((v) => v.patch.controller.type), ['lqr', 'tvlqr', 'ilqr', 'mpc']);
    const { table } = await response.json();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 4);
    const { pins } = await pinsOf(page);
    assert.deepEqual(pins.map((p) => p.name), ['circle · LQR', 'circle · TV-LQR', 'circle · iLQR', 'circle · MPC']);
    assert.deepEqual(pins.map((p) => p.colour), PIN_COLOURS);
    assert.ok(await page.getByRole('button', { name: 'pin run' }).isDisabled(), 'at most 4 pins');

    const rows = (await tableRows(page)).filter((r) => r.run === 'pin');
    rows.forEach((row, i) => assertRow(row, table[i], row.name));

    // Every pin's faded colour in the scene and in the position chart (on the live run's time
    // axis: 3 s of it flown first, so the chart spans some of the pins).
    await page.waitForFunction(() => window.__quadlab.sceneStats().pinPaths === 4);
    await pauseAfterStep(page, 300);
    const scene = await shot(page.locator('#scene canvas'), 'compare-scene');
    const chart = await shot(page.locator('#chart-position canvas'));
    for (const [i, colour] of PIN_COLOURS.entries()) {
      assert.ok(count(scene, colour) >= 10, `${pins[i].name} in the scene (${count(scene, colour)} pixels)`);
    }
    // In a chart the lines cross: the live run flies TV-LQR (the circle's controller) under that
    // pin's line, and iLQR flies the circle almost as TV-LQR does. LQR and MPC stand apart.
    const inChart = PIN_COLOURS.map((colour) => count(chart, colour));
    assert.ok(inChart[0] >= 10 && inChart[3] >= 10, `LQR and MPC in the position chart: ${inChart} pixels`);

    // The link holds the four; without local storage they are flown again, to the same figures.
    const linked = JSON.parse(new URLSearchParams(new URL(page.url()).hash.slice(1)).get('pins'));
    assert.deepEqual(linked.map((p) => [p.name, p.overrides.controller.type]), [['circle · LQR', 'lqr'], ['circle · TV-LQR', 'tvlqr'], ['circle · iLQR', 'ilqr'], ['circle · MPC', 'mpc']]);
    await page.evaluate(() => localStorage.clear());
    const flown = [];
    page.on('response', (r) => { if (r.url().endsWith('/api/compare')) flown.push(r.status()); }); // a busy solve gate answers 429 first
    await page.reload();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 4, null, { timeout: 30_000 });
    assert.equal(flown.filter((status) => status === 200).length, 4, `each pin flown again, and scored, by POST /api/compare (${flown})`);
    const again = (await tableRows(page)).filter((r) => r.run === 'pin');
    again.forEach((row, i) => assertRow(row, table[i], `${row.name} from the link`));

    await page.getByRole('button', { name: 'unpin circle · TV-LQR' }).click();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 3);
    assert.doesNotMatch(decodeURIComponent(page.url()), /TV-LQR/, 'the link lost the unpinned run');
    await page.getByRole('button', { name: 'clear pins' }).click();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 0 && !/pins=/.test(window.location.hash));
  }, { expectedErrors: [/status of 429/] }); // a busy solve gate: the page waits its Retry-After and asks again
});

// The compare view at both sizes: the table under the charts, every row visible, nothing overlapping.
for (const viewport of [{ width: 1280, height: 720 }, { width: 1024, height: 768 }]) {
  test(`the compare view at ${viewport.width}×${viewport.height}: the table's rows all shown, clear of the charts and the panel`, async () => {
    const spec = { disturbance: { enabled: true, magnitude: 1.5 } };
    await inTab(env.browser, `${env.server.url}/${hashOf('circle', 1, spec)}`, async (page) => {
      await page.getByRole('button', { name: 'compare controllers' }).click();
      await page.waitForFunction(() => window.__quadlab.pins().pins.length === 4);
      await waitForStep(page, 500);
      const box = (sel) => page.locator(sel).boundingBox();
      const table = await box('#pins');
      assert.ok(table.y + table.height <= viewport.height + 0.5, `the table ends inside the window (${table.y + table.height})`);
      for (const id of ['#chart-cost', '#chart-solves']) {
        const chart = await box(id);
        assert.ok(chart.y + chart.height <= table.y + 0.5, `${id} ends above the table`);
      }
      // Under 1100 px the panel is a drawer, shut (layout.test.mjs): the table then ends inside the window.
      const panel = await box('#controls');
      assert.ok(table.x + table.width <= (panel?.x ?? viewport.width) + 0.5, 'the table stays left of the panel');
      const rows = await page.$$eval('#pin-table tr', (trs) => trs.map((tr) => tr.getBoundingClientRect().bottom));
      assert.equal(rows.length, 6, 'the header, the live run and four pins');
      assert.ok(Math.max(...rows) <= table.y + table.height + 0.5, 'every row inside the table box');
      const cut = await page.$$eval('#pin-table th', (ths) => ths.filter((th) => th.scrollWidth > th.clientWidth + 1).map((th) => th.textContent));
      assert.deepEqual(cut, [], 'no column title cut');
      const file = screenshotPath(`compare-${viewport.width}`);
      await page.screenshot({ path: file });
      if (viewport.width === 1280 && process.env.QUADLAB_UPDATE_DOCS) fs.copyFileSync(file, path.join(REPO, 'docs/compare.png'));
      await page.getByRole('button', { name: 'clear pins' }).click();
      await page.waitForFunction(() => window.__quadlab.pins().pins.length === 0);
    }, { beforeGoto: (p) => p.setViewportSize(viewport) });
  });
}
