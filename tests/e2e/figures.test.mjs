// Figures of the dashboard, measured against the real server and printed (not asserted as
// timings): frame rate while streaming, slider-to-plan delay, load time, bundle size. Also makes
// the screenshot the README shows (docs/dashboard.png, with QUADLAB_UPDATE_DOCS=1).
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';
import {
  PNG, REPO, WEB_ROOT, clickSlider, debug, openDashboard, report, screenshotPath, selectOption,
  sleep, waitForRun, useServerAndBrowser,
} from './harness.mjs';
import { COLOURS, colourExtent, matches } from './pixels.mjs';

const env = useServerAndBrowser();

const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];

/** Moves a Q slider `count` times and returns the edit → plan-on-screen delays (ms). */
async function planDelays(page, count) {
  const delays = [];
  for (let i = 0; i < count; i++) {
    const { revision } = await debug(page, () => window.__quadlab.app.plan);
    const seen = await debug(page, () => window.__quadlab.app.metrics.planLatency.length);
    await clickSlider(page, i % 2 ? 'Q x' : 'Q y', 0.45 + 0.05 * i);
    await page.waitForFunction(([rev, n]) => window.__quadlab.app.plan.revision > rev
      && window.__quadlab.app.metrics.planLatency.length > n, [revision, seen], { timeout: 15_000 });
    delays.push(...(await debug(page, (n) => window.__quadlab.app.metrics.planLatency.slice(n).map((m) => m.ms), seen)));
    await sleep(200);
  }
  return delays;
}

describe('dashboard figures', () => {
  test('bundle size', () => {
    const assets = path.join(WEB_ROOT, 'assets');
    let raw = 0;
    let br = 0;
    for (const name of fs.readdirSync(assets).filter((n) => !/\.(br|gz)$/.test(n))) {
      const bytes = fs.readFileSync(path.join(assets, name));
      raw += bytes.length;
      // The build's own brotli file is what goes on the wire; it must decode to the asset.
      const compressed = fs.readFileSync(path.join(assets, `${name}.br`));
      assert.ok(zlib.brotliDecompressSync(compressed).equals(bytes), `${name}.br is not ${name}`);
      br += compressed.length;
    }
    report('bundle size (JS + CSS)', raw / 1024, 'KiB');
    report('bundle size brotli (as sent)', br / 1024, 'KiB');
    assert.ok(raw > 0);
  });

  test('page load and frame rate while streaming', async () => {
    const page = await openDashboard(env.browser.context, `${env.server.url}/#scenario=circle`);
    try {
      const load = await debug(page, () => {
        const nav = performance.getEntriesByType('navigation')[0];
        const assets = performance.getEntriesByType('resource').filter((r) => r.name.includes('/assets/'));
        const slowest = assets.reduce((a, b) => (b.duration > a.duration ? b : a));
        return {
          dom: nav.domContentLoadedEventEnd,
          // The page's own stages (main.js, session.js): where the time to the first frame goes.
          marks: Object.fromEntries(performance.getEntriesByType('mark')
            .filter((m) => m.name.startsWith('quadlab:')).map((m) => [m.name.slice(8), Math.round(m.startTime)])),
          responseEnd: nav.responseEnd,
          load: nav.loadEventEnd,
          frame: window.__quadlab.app.metrics.firstFrameMs,
          slowest: { name: slowest.name.split('/').pop(), ms: slowest.duration, bytes: slowest.encodedBodySize },
          // Every asset came compressed: fewer bytes on the wire than it decodes to.
          uncompressed: assets.filter((r) => !(r.encodedBodySize < r.decodedBodySize)).map((r) => r.name),
        };
      });
      report('page load: slowest asset fetch', load.slowest.ms, `ms (${load.slowest.name}, ${load.slowest.bytes} B on the wire)`);
      report('page load: DOMContentLoaded', load.dom, 'ms');
      report('page load: load event', load.load, 'ms');
      report('page load: first streamed frame on screen (after its render)', load.frame, 'ms');
      report('page load: stages (ms after navigation)', { html: Math.round(load.responseEnd), ...load.marks });
      assert.deepEqual(load.uncompressed, []);

      const sample = () => debug(page, () => ({
        ...window.__quadlab.sceneStats(),
        t: performance.now(),
        n: window.__quadlab.log.length,
        frames: window.__quadlab.app.metrics.frameEvents,
      }));
      const start = await sample();
      await sleep(5000);
      const end = await sample();
      const seconds = (end.t - start.t) / 1000;
      report('scene renders per second while streaming', (end.renders - start.renders) / seconds, 'fps');
      report('animation loop ticks per second', (end.ticks - start.ticks) / seconds, 'Hz');
      report('WebGL render call (SwiftShader), mean', (end.renderMs - start.renderMs) / (end.renders - start.renders), 'ms');
      report('frame events received per second', (end.frames - start.frames) / seconds, 'Hz');
      report('sim steps received per second', (end.n - start.n) / seconds, 'steps/s');
      report('machine load average (1 min) during the run', os.loadavg()[0], '');
      assert.ok(end.renders > start.renders);
      assert.deepEqual(page.problems, []);
    } finally {
      await page.close();
    }
  });

  for (const scenario of ['hover', 'circle', 'flip']) {
    test(`slider change → updated plan on screen: ${scenario}`, async () => {
      const page = await openDashboard(env.browser.context, `${env.server.url}/#scenario=${scenario}`);
      try {
        const delays = await planDelays(page, 5);
        report(`plan delay ${scenario} (median of ${delays.length})`, median(delays), 'ms');
        report(`plan delay ${scenario} (max)`, Math.max(...delays), 'ms');
        assert.ok(delays.length >= 5);
        assert.deepEqual(page.problems, []);
      } finally {
        await page.close();
      }
    });
  }

  test('the dashboard screenshot: the flip in flight', async () => {
    const page = await openDashboard(env.browser.context, `${env.server.url}/#scenario=hover`);
    try {
      await selectOption(page, 'scenario', 'flip');
      await waitForRun(page, 'flip');
      // Mid-flip: the vehicle is near the top of its loop around t = 4.6 s.
      await page.waitForFunction(() => window.__quadlab.log.last.t > 4.6, null, { timeout: 20_000 });
      // Written to tests/e2e/output/ always, and over the committed docs/dashboard.png only when
      // asked (QUADLAB_UPDATE_DOCS=1), so a test run leaves the work tree clean.
      const file = screenshotPath('dashboard');
      const before = await debug(page, () => window.__quadlab.log.last);
      await page.screenshot({ path: file });
      const after = await debug(page, () => window.__quadlab.log.last);
      // A size figure of a blank page would mean nothing: the picture shows the vehicle where the
      // state puts it (somewhere between the steps read just before and after the shot) and the
      // position chart's line.
      const png = PNG.sync.read(fs.readFileSync(file));
      const points = [];
      for (const z of [before.z, after.z]) points.push(await debug(page, ([x, y]) => window.__quadlab.worldToClient(x, y), [z[0], z[2]]));
      const scale = await debug(page, () => window.__quadlab.worldToClient(1, 0).x - window.__quadlab.worldToClient(0, 0).x);
      const [mx, my] = [(points[0].x + points[1].x) / 2, (points[0].y + points[1].y) / 2];
      const half = Math.hypot(points[1].x - points[0].x, points[1].y - points[0].y) / 2 + 0.3 * scale;
      const body = matches(png, COLOURS.body, mx, my, half, 30);
      assert.ok(body.length >= 10, `vehicle body pixels near (${mx.toFixed(0)}, ${my.toFixed(0)}): ${body.length}`);
      const chart = await page.locator('.chart canvas').first().boundingBox();
      const line = colourExtent(png, [COLOURS.chartX, COLOURS.chartY], 20, chart);
      assert.ok(line.span > 0.6 * chart.width && line.count > 0.6 * chart.width, `position chart x/y lines: ${line.count} px over ${line.span} columns`);
      if (process.env.QUADLAB_UPDATE_DOCS === '1') fs.copyFileSync(file, path.join(REPO, 'docs/dashboard.png'));
      const kib = fs.statSync(file).size / 1024;
      report('dashboard screenshot size', kib, 'KiB');
      assert.ok(kib < 200, `the screenshot is ${kib.toFixed(0)} KiB`);
      assert.deepEqual(page.problems, []);
    } finally {
      await page.close();
    }
  });
});
