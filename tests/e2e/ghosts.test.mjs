// One time for every run: while replaying, each pinned run's vehicle is drawn as a faint ghost at
// the replayed t, at the pose that run recorded at that t (scene/ghosts.js); live, none.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { debug, inTab, screenshotPath, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();
const hashOf = (scenario, speed, spec) => `#scenario=${scenario}&speed=${speed}&spec=${encodeURIComponent(JSON.stringify(spec))}`;
const disturbance = { enabled: true, magnitude: 3, period_steps: 100 };
const waitForStep = (page, n) => page.waitForFunction((k) => {
  const { log } = window.__quadlab;
  return log.length && log.n[log.length - 1] >= k;
}, n, { timeout: 30_000, polling: 100 });

test('with a pin and the scrubber at t, the pin\'s ghost has the pose the pin recorded at t', async () => {
  await inTab(env.browser, `${env.server.url}/${hashOf('hover', 2, { horizon: 300, disturbance: { ...disturbance, seed: 3 } })}`, async (page) => {
    await waitForStep(page, 300);
    // The run as recorded, steps 0..300: what the pin keeps.
    const recorded = await debug(page, () => {
      const { log } = window.__quadlab;
      const end = log.n.findIndex((n) => n > 300);
      const upTo = end < 0 ? log.length : end;
      return { t: log.t.slice(0, upTo), z: log.t.slice(0, upTo).map((_, i) => log.z.map((c) => c[i])) };
    });
    await page.getByRole('button', { name: 'pin run' }).click();
    await page.waitForFunction(() => window.__quadlab.pins().pins.length === 1);
    // Another seed flies live: its pushes differ, so the ghost is not the live vehicle.
    await page.evaluate((hash) => { window.location.hash = hash; }, hashOf('hover', 2, { horizon: 300, disturbance: { ...disturbance, seed: 4 } }));
    await page.reload();
    await page.waitForFunction(() => window.__quadlab.sessionId && window.__quadlab.log.length > 5 && window.__quadlab.pins().pins.length === 1);
    await waitForStep(page, 250);
    assert.deepEqual(await debug(page, () => window.__quadlab.ghosts()), [], 'live: no ghost');

    await page.getByRole('slider', { name: 'timeline' }).fill('230');
    await page.waitForFunction(() => window.__quadlab.ghosts().length === 1, null, { timeout: 5000 });
    const [ghost] = await debug(page, () => window.__quadlab.ghosts());
    const shownT = await debug(page, () => window.__quadlab.log.t[230]);
    const k = recorded.t.findIndex((t) => Math.abs(t - shownT) < 1e-9);
    assert.ok(k >= 0, `the pin recorded t = ${shownT}`);
    assert.equal(ghost.t, recorded.t[k], 'the ghost is at the replayed t');
    assert.deepEqual(ghost.z, recorded.z[k], 'the ghost has the pose the pin recorded there');
    const live = await debug(page, () => window.__quadlab.vehiclePose());
    assert.ok(Math.hypot(live.x - ghost.z[0], live.y - ghost.z[2]) > 1e-3, `the ghost is not the replayed vehicle: ${JSON.stringify(live)}`);
    await page.locator('#scene').screenshot({ path: screenshotPath('ghosts') });

    await page.getByRole('button', { name: 'Back to live' }).click();
    await page.waitForFunction(() => window.__quadlab.ghosts().length === 0, null, { timeout: 5000 });
  });
});
