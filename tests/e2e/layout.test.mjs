// Issue 30, defects 4 and 5: small windows and cut text. From 800×600 up the scene keeps 300 px
// and nothing scrolls sideways (under 1100 px the panel is a drawer); the timeline's label, the
// thrust warning, the status bar's pills and hint and the table's figures are whole, not cut
// with an ellipsis, at 800×600, 1024×768 and 1280×720.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { debug, inTab, screenshotPath, sleep, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();
const SIZES = [{ width: 800, height: 600 }, { width: 1024, height: 768 }, { width: 1280, height: 720 }];
// TV-LQR on the flip without limits: a long solver pill, the thrust warning, a cost in the thousands.
const HASH = `#scenario=flip&spec=${encodeURIComponent(JSON.stringify({ controller: { type: 'tvlqr' } }))}`;

// What the page shows cut: each element (by selector) whose text is wider than its box.
const cutText = (page, selectors) => debug(page, (sels) => sels.flatMap((sel) => [...document.querySelectorAll(sel)]
  .filter((e) => e.getClientRects().length && e.scrollWidth > e.clientWidth + 1)
  .map((e) => `${sel} "${e.textContent.trim().slice(0, 50)}" (${e.scrollWidth} > ${e.clientWidth} px)`)), selectors);

const WHOLE = ['#status-run', '#status-solver', '#status-connection', '#tab-sweep', '.hint', '#replay-time',
  '#pin-table td:not(.pin-name)', '#pin-table th', '#thrust-warning span', '#thrust-warning button'];

async function checkSize(page, size) {
  await page.setViewportSize(size);
  await sleep(400);
  const at = `${size.width}×${size.height}`;
  await page.screenshot({ path: screenshotPath(`layout-${size.width}`) });
  const m = await debug(page, () => ({
    scene: document.querySelector('#scene').getBoundingClientRect().width,
    scrollWidth: document.documentElement.scrollWidth,
    // The warning's text: one word a line was 70 px wide at 800 px.
    warning: document.querySelector('#thrust-warning span').getBoundingClientRect().width,
  }));
  assert.ok(m.scene >= 300, `${at}: the scene is ${m.scene} px wide`);
  assert.ok(m.scrollWidth <= size.width, `${at}: the page is ${m.scrollWidth} px wide`);
  assert.ok(m.warning >= 200, `${at}: the thrust warning's text is ${m.warning} px wide`);
  assert.deepEqual(await cutText(page, WHOLE), [], `${at}: text cut`);
}

describe('small windows (issue 30, defects 4 and 5)', () => {
  // Defect 4 at 800×600 and 1024×768, defect 5 at 1280×720: one run, the window resized.
  for (const sizes of [SIZES.slice(0, 2), SIZES.slice(2)]) {
    const names = sizes.map((s) => `${s.width}×${s.height}`).join(' and ');
    test(`at ${names}: a 300 px scene, no sideways scroll, no cut label`, async () => {
      await inTab(env.browser, `${env.server.url}/${HASH}`, async (page) => {
        await page.locator('#thrust-warning').waitFor({ state: 'visible', timeout: 10_000 });
        await page.getByRole('button', { name: 'pin run' }).click();
        await page.waitForFunction(() => window.__quadlab.pins().pins.length >= 1); // a pin of the last test survives in local storage
        for (const size of sizes) await checkSize(page, size);
      });
    });
  }

  test('under 1100 px the panel is a drawer: shut, it leaves the scene and the charts whole; opened, it is inside the window', async () => {
    await inTab(env.browser, `${env.server.url}/#scenario=hover`, async (page) => {
      await page.setViewportSize({ width: 1024, height: 768 });
      await sleep(300);
      const toggle = page.locator('#panel-toggle');
      assert.equal(await page.locator('#controls').isVisible(), false, 'the drawer starts shut');
      await toggle.click();
      assert.equal(await toggle.getAttribute('aria-expanded'), 'true');
      const panel = await page.locator('#controls').boundingBox();
      assert.ok(panel && panel.x >= 0 && panel.x + panel.width <= 1024 + 0.5, `the open drawer is inside the window: ${JSON.stringify(panel)}`);
      await page.screenshot({ path: screenshotPath('layout-1024-drawer') });
      await page.locator('#controls select').first().focus();
      await page.keyboard.press('Escape');
      assert.equal(await page.locator('#controls').isVisible(), false, 'Escape shuts it');
      await page.setViewportSize({ width: 1280, height: 720 });
      await sleep(300);
      assert.equal(await page.locator('#controls').isVisible(), true, 'a wide window shows the panel');
      assert.equal(await toggle.isVisible(), false, 'and no drawer button');
    });
  });
});
