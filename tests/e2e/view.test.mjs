// What the scene and the charts show of a run that moves on: "fit view" and the re-fit when an
// edit's plan leaves the view, the circle's loop announced, and a chart drag-zoom that holds
// while live frames keep arriving.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { clickButton, controller, debug, inTab, useServerAndBrowser } from './harness.mjs';
import { inside } from '../../web/src/scene/view_fit.js';

const env = useServerAndBrowser();
const withPage = (hash, body, options = {}) => inTab(env.browser, `${env.server.url}/${hash}`, body, options);
const viewBox = (page) => debug(page, () => window.__quadlab.viewBox());
const point = (x, y) => [x, y, x, y];

describe('the view follows what the run does', () => {
  test('fit view frames the vehicle after a pan; a target moved out of view is framed with its plan', async () => {
    await withPage('#scenario=hover', async (page) => {
      const box = await page.locator('#scene canvas').boundingBox();
      const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
      await page.mouse.move(cx, cy);
      await page.mouse.down({ button: 'right' });
      await page.mouse.move(cx + box.width * 0.9, cy, { steps: 6 });
      await page.mouse.up({ button: 'right' });
      assert.ok(!inside(point(0, 0), await viewBox(page)), 'the pan took the vehicle out of view');
      await page.locator('#fit-view').click();
      assert.ok(inside(point(0, 0), await viewBox(page), 0.5), `fit view shows the vehicle at (0, 0): ${await viewBox(page)}`);

      const view = await viewBox(page);
      assert.ok(!inside(point(4, 3), view), `(4, 3) starts out of view: ${view}`);
      const rev = await debug(page, () => window.__quadlab.app.plan.revision);
      for (const [label, value] of [['x (m)', '4'], ['y (m)', '3']]) {
        const input = controller(page, label).locator('input');
        await input.scrollIntoViewIfNeeded();
        await input.fill(value);
        await input.press('Enter');
      }
      await page.waitForFunction((r) => window.__quadlab.app.plan.revision >= r + 2, rev, { timeout: 10_000 });
      await page.waitForFunction(() => {
        const [x0, y0, x1, y1] = window.__quadlab.viewBox();
        return x0 <= -0.2 && y0 <= -0.2 && x1 >= 4.2 && y1 >= 3.2;
      }, null, { timeout: 5000 });
    });
  });

  test('the circle\'s loop is announced: a toast names the lap, and a reset of our own is not a lap', async () => {
    const spec = encodeURIComponent(JSON.stringify({ horizon: 300 })); // a lap of 1.5 s at 2×
    await withPage(`#scenario=circle&speed=2&spec=${spec}`, async (page) => {
      const toast = page.locator('#toasts .toast-info', { hasText: 'Lap 2' });
      await toast.waitFor({ timeout: 10_000 });
      assert.match(await toast.textContent(), /on_end: loop/);
      const t = await debug(page, () => window.__quadlab.log.t[0]);
      assert.equal(t, 0, 'the log restarted at t = 0');
      // Slow the run to 0.5× (a lap is then 6 s) so that no real lap can come near the reset.
      const id = await debug(page, () => window.__quadlab.sessionId);
      await fetch(`${env.server.url}/api/sessions/${id}`, {
        method: 'PATCH', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ speed: 0.5 }),
      });
      await page.waitForFunction(() => window.__quadlab.app.run?.speed === 0.5, null, { timeout: 5000 });
      const laps = page.locator('#toasts .toast-info', { hasText: /Lap|started over/ });
      const before = await laps.count();
      const answered = page.waitForResponse((r) => r.url().endsWith('/commands') && r.request().method() === 'POST');
      await clickButton(page, '⟲ reset');
      await answered;
      // Once answered, the log holds the new run only (state.js): wait until it has flown a while.
      await page.waitForFunction(() => window.__quadlab.log.t.at(-1) > 0.3, null, { timeout: 5000 });
      assert.ok(await debug(page, () => window.__quadlab.log.t.at(-1)) < 1.5, 'still in the first lap after the reset');
      assert.equal(await laps.count(), before, 'a reset we asked for is no lap');
    });
  });

  test('a drag over a chart zooms every time chart, holds while live, and "follow" undoes it', async () => {
    await withPage('#scenario=hover', async (page) => {
      await page.waitForFunction(() => window.__quadlab.log.t.at(-1) > 2, null, { timeout: 10_000 });
      const over = await page.locator('#chart-position .u-over').boundingBox();
      const y = over.y + over.height / 2;
      await page.mouse.move(over.x + over.width * 0.3, y);
      await page.mouse.down();
      await page.mouse.move(over.x + over.width * 0.6, y, { steps: 5 });
      await page.mouse.up();
      const zoom = await debug(page, () => window.__quadlab.chartZoom());
      assert.ok(zoom && zoom.max > zoom.min, `a zoom was set: ${JSON.stringify(zoom)}`);
      await page.locator('#charts-follow').waitFor({ state: 'visible', timeout: 2000 });
      const tAt = await debug(page, () => window.__quadlab.log.t.at(-1));
      await page.waitForFunction((t) => window.__quadlab.log.t.at(-1) > t + 1, tAt, { timeout: 10_000 });
      const ranges = await debug(page, () => window.__quadlab.plotRanges());
      for (const id of ['position', 'attitude', 'velocity', 'thrust']) {
        assert.ok(Math.abs(ranges[id][0] - zoom.min) < 1e-9 && Math.abs(ranges[id][1] - zoom.max) < 1e-9,
          `${id} holds the zoom after 1 s of frames: ${ranges[id]} vs ${zoom.min}…${zoom.max}`);
      }
      await page.locator('#charts-follow').click();
      await page.waitForFunction(() => {
        const q = window.__quadlab;
        return !q.chartZoom() && Math.abs(q.plotRanges().position[1] - q.log.t.at(-1)) < 0.5;
      }, null, { timeout: 5000 });
      assert.ok(await page.locator('#charts-follow').isHidden());
    });
  });

  test('a window narrowed from 1280 to 1024 px keeps every chart\'s legend inside its box', async () => {
    await withPage('#scenario=flip', async (page) => {
      await page.setViewportSize({ width: 1024, height: 768 });
      await page.waitForFunction(() => {
        const boxes = [...document.querySelectorAll('#charts .chart')].filter((b) => b.offsetParent);
        return boxes.length >= 4 && boxes.every((b) => {
          const root = b.querySelector('.uplot');
          return !root || root.getBoundingClientRect().bottom <= b.getBoundingClientRect().bottom + 1;
        });
      }, null, { timeout: 5000 }).catch(() => {});
      const cut = await page.evaluate(() => [...document.querySelectorAll('#charts .chart')].filter((b) => b.offsetParent).map((b) => {
        const root = b.querySelector('.uplot');
        return root && { id: b.id, over: Math.round(root.getBoundingClientRect().bottom - b.getBoundingClientRect().bottom) };
      }).filter((c) => c && c.over > 1));
      assert.deepEqual(cut, [], 'charts whose legend runs past the bottom of their box (px)');
    });
  });
});
