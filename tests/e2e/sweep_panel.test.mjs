// The Sweep tab (web/src/sweep_panel.js) against the real server's /api/sweeps: a 3×2 grid of
// 4 seeds on hover runs to done, its heat map is drawn cell by cell, a cell + seed flies live;
// a 1-D sweep draws its band, a long one cancels, a value the server rejects is a toast.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { PNG, debug, inTab, screenshotPath, sessionView, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();
const sweepState = (page) => debug(page, () => window.__quadlab.sweep.sweep);

/** Whether the server has the sweep routes: a bad document is a 422 there, a 404/405 elsewhere. */
async function hasSweeps(url) {
  const res = await fetch(`${url}/api/sweeps`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{"seeds": 0}' });
  return res.status === 400 || res.status === 422;
}

async function openTab(page) {
  await page.click('#tab-sweep');
  await page.locator('#sweep .sweep-run').waitFor();
}

/** Sets axis row k (0 = A, 1 = B): path ('' for none), from, to, values, spacing. */
async function setAxis(page, k, path, from, to, count, spacing) {
  const row = page.locator('#sweep .sweep-axis').nth(k);
  await row.locator('select').first().selectOption(path);
  if (!path) return;
  const inputs = row.locator('input');
  await inputs.nth(0).fill(String(from));
  await inputs.nth(1).fill(String(to));
  await inputs.nth(2).fill(String(count));
  await row.locator('select').nth(1).selectOption(spacing);
}

const setSeeds = (page, n) => page.locator('#sweep .sweep-axis').nth(2).locator('input[type=number]').fill(String(n));

async function waitForEnd(page, timeout = 60_000) {
  await page.waitForFunction(() => ['done', 'cancelled', 'failed'].includes(window.__quadlab.sweep.sweep?.state), null, { timeout, polling: 100 });
  return sweepState(page);
}

describe('sweep panel', () => {
  test('a 3×2 grid of 4 seeds: progress to done, a heat map per cell, a cell + seed flown live', async (t) => {
    if (!(await hasSweeps(env.server.url))) {
      t.skip('the server has no /api/sweeps yet (branch sweep-http)');
      return;
    }
    await inTab(env.browser, `${env.server.url}/#scenario=hover`, async (page) => {
      await openTab(page);
      await setAxis(page, 0, 'controller.R[0]', 0.01, 100, 3, 'log');
      await setAxis(page, 1, 'disturbance.magnitude', 0.5, 3, 2, 'linear');
      await setSeeds(page, 4);
      assert.match(await page.locator('#sweep .sweep-size').textContent(), /6 cells × 4 seeds = 24 runs/);

      const posted = page.waitForRequest((r) => r.method() === 'POST' && r.url().endsWith('/api/sweeps'));
      await page.click('#sweep .sweep-run');
      const doc = (await posted).postDataJSON();
      assert.deepEqual(doc.grid, { 'controller.R[0]': [0.01, 1, 100], 'disturbance.magnitude': [0.5, 3] });
      assert.equal(doc.seeds, 4);
      assert.equal(doc.base.scenario, 'hover');
      assert.equal(doc.base.disturbance.enabled, true, 'pushes on');

      const end = await waitForEnd(page);
      assert.equal(end.state, 'done');
      assert.equal(end.done, 24);
      assert.equal(end.total, 24);
      assert.match(await page.locator('#sweep .sweep-progress-text').textContent(), /^24\/24 runs \(100 %\).*done/);
      const bar = await page.locator('#sweep .sweep-bar i').evaluate((e) => e.style.width);
      assert.match(bar, /^100(\.0)?%$/);
      await page.waitForFunction(() => window.__quadlab.sweep.sweep.rows === 24);

      // Every cell is painted (none left the unfinished grey), and the cells do not all look alike.
      const canvas = page.locator('#sweep .sweep-heat');
      const box = await canvas.boundingBox();
      const png = PNG.sync.read(await canvas.screenshot({ path: screenshotPath('sweep-heat') }));
      const colours = [];
      for (let cell = 0; cell < 6; cell++) {
        const c = await debug(page, (k) => window.__quadlab.sweep.cellClient(k), cell);
        // Off the centre, where the value is written.
        const [x, y] = [Math.round(c.x - box.x) - 12, Math.round(c.y - box.y) - 12];
        const i = (y * png.width + x) * 4;
        colours.push([png.data[i], png.data[i + 1], png.data[i + 2]].join(','));
      }
      assert.ok(!colours.includes('30,39,49'), `an unfinished cell: ${colours}`);
      assert.ok(!colours.includes('16,21,27'), `a blank cell: ${colours}`);
      assert.ok(new Set(colours).size >= 2, `the cells' colours: ${colours}`);

      // Cell 5 is R[0] = 100 with magnitude 3 (R[0] the slow axis, sorted first).
      const c5 = await debug(page, () => window.__quadlab.sweep.cellClient(5));
      await page.mouse.click(c5.x, c5.y);
      const seeds = page.locator('#sweep .sweep-seeds button');
      await seeds.first().waitFor();
      assert.equal(await seeds.count(), 4);
      assert.match(await page.locator('#sweep .sweep-cell-title').textContent(), /^cell 5: R u1 = 100, push magnitude \(m\/s\) = 3/);
      await page.screenshot({ path: screenshotPath('sweep-panel') });
      const seed = Number(await seeds.nth(1).getAttribute('data-seed'));

      const started = page.waitForRequest((r) => r.method() === 'POST' && r.url().endsWith('/api/sessions'));
      await seeds.nth(1).click();
      const spec = (await started).postDataJSON().spec;
      assert.equal(spec.scenario, 'hover');
      assert.equal(spec.controller.R[0], 100);
      assert.equal(spec.controller.R.length, 2, 'R is sent whole');
      assert.deepEqual({ ...spec.disturbance }, { enabled: true, magnitude: 3, seed });
      await page.waitForFunction(() => window.__quadlab.log.length > 5 && window.__quadlab.app.overrides.disturbance?.seed !== undefined);
      const view = await sessionView(env.server.url, page);
      assert.equal(view.spec.controller.R[0], 100);
      assert.equal(view.spec.disturbance.magnitude, 3);
      assert.equal(view.spec.disturbance.seed, seed);
      assert.equal(await debug(page, () => window.__quadlab.params.seed), seed, 'the panel shows the seed');
    });
  });

  test('a 1-D sweep draws a band; a long sweep cancels; a value the server rejects is a toast', async (t) => {
    if (!(await hasSweeps(env.server.url))) {
      t.skip('the server has no /api/sweeps yet (branch sweep-http)');
      return;
    }
    await inTab(env.browser, `${env.server.url}/#scenario=hover`, async (page) => {
      await openTab(page);
      await setAxis(page, 0, 'model.mass', 0.4, 1, 4, 'linear');
      await setAxis(page, 1, '');
      await setSeeds(page, 3);
      await page.click('#sweep .sweep-run');
      assert.equal((await waitForEnd(page)).state, 'done');
      assert.ok(await page.locator('#sweep .sweep-heat').isHidden(), 'no heat map for one axis');
      const plot = page.locator('#sweep .sweep-band canvas');
      await plot.waitFor();
      const png = PNG.sync.read(await plot.screenshot({ path: screenshotPath('sweep-band') }));
      let lit = 0; // the p50 line's blue
      for (let i = 0; i < png.data.length; i += 4) {
        if (Math.abs(png.data[i] - 0x4f) < 30 && Math.abs(png.data[i + 1] - 0xc3) < 30 && Math.abs(png.data[i + 2] - 0xf7) < 30) lit++;
      }
      assert.ok(lit > 50, `p50 line pixels: ${lit}`);
      // Issue 30: the band's legend stays above "click a cell for its seeds", and the seeds box
      // shows every digit of the server's most seeds (it showed "2000" for 20000).
      const legend = await page.locator('#sweep .sweep-band .u-legend').boundingBox();
      const title = await page.locator('#sweep .sweep-cell-title').boundingBox();
      assert.ok(legend.y + legend.height <= title.y + 0.5, `the legend (bottom ${legend.y + legend.height}) above the cell title (top ${title.y})`);
      const seedsBox = page.locator('#sweep .sweep-axis').nth(2).locator('input[type=number]');
      const fit = await seedsBox.evaluate((input) => {
        const style = getComputedStyle(input);
        const ctx = document.createElement('canvas').getContext('2d');
        ctx.font = style.font;
        const spin = 15; // Chromium's spin buttons take their place in the box
        return { text: ctx.measureText('100000').width, room: input.clientWidth - parseFloat(style.paddingLeft) - parseFloat(style.paddingRight) - spin };
      });
      assert.ok(fit.text <= fit.room, `"100000" (${fit.text} px) fits the seeds box (${fit.room} px)`);
      await page.locator('#sweep').screenshot({ path: screenshotPath('sweep-band-tab') });

      // 100 cells × 2000 seeds: long enough to cancel part-way.
      await setAxis(page, 0, 'controller.Q[0]', 0.1, 100, 10, 'log');
      await setAxis(page, 1, 'controller.R[0]', 0.1, 10, 10, 'log');
      await setSeeds(page, 2000);
      await page.click('#sweep .sweep-run');
      await page.waitForFunction(() => window.__quadlab.sweep.sweep?.done > 0, null, { timeout: 30_000, polling: 50 });
      const cancelled = page.waitForRequest((r) => r.method() === 'DELETE' && r.url().includes('/api/sweeps/'));
      await page.click('#sweep .sweep-cancel');
      await cancelled;
      const end = await waitForEnd(page);
      assert.equal(end.state, 'cancelled');
      assert.ok(end.done < end.total, `cancelled after ${end.done} of ${end.total}`);
      assert.match(await page.locator('#sweep .sweep-progress-text').textContent(), /cancelled/);
      const gone = await fetch(`${env.server.url}/api/sweeps/${end.id}`);
      assert.equal(gone.status, 404, 'DELETE cancelled the sweep and the server forgot it');

      // Mass 0 is no vehicle: the server names the value.
      await setAxis(page, 0, 'model.mass', 0, 1, 2, 'linear');
      await setAxis(page, 1, '');
      await setSeeds(page, 1);
      await page.click('#sweep .sweep-run');
      const toast = page.locator('.toast-error', { hasText: 'Sweep rejected' });
      await toast.waitFor();
      assert.match(await toast.textContent(), /model\.mass/);
    }, { expectedErrors: [/status of 422/] });
  });
});
