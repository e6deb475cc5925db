// Page work: how much of the main thread the dashboard takes while it flies the circle at 1×.
// A benchmark, not a test: it prints the figures and asserts nothing. From the repository root,
// with the server built and web/dist built:  node tests/load/page_work.mjs [seconds]
// Chromium's DevTools Performance metrics (CDP Performance.getMetrics) are read before and after
// the flight; script + layout + style recalculation is reported against the wall-clock time and
// against TaskDuration (all the main thread's tasks). Target: script + layout + style ≤ 35 % of
// the wall clock. Figures move with the machine's load: give `uptime` with them.
import { launchBrowser, openDashboard, sleep, startServer } from '../e2e/harness.mjs';

const SECONDS = Number(process.argv[2] ?? 10);
const KEYS = ['ScriptDuration', 'LayoutDuration', 'RecalcStyleDuration', 'TaskDuration'];

async function metrics(cdp) {
  const { metrics: list } = await cdp.send('Performance.getMetrics');
  const by = Object.fromEntries(list.map((m) => [m.name, m.value]));
  return { ...Object.fromEntries(KEYS.map((k) => [k, by[k]])), time: by.Timestamp };
}

const server = await startServer();
const browser = await launchBrowser();
try {
  const page = await openDashboard(browser.context, `${server.url}/#scenario=circle&speed=1`);
  const cdp = await browser.context.newCDPSession(page);
  await cdp.send('Performance.enable', { timeDomain: 'threadTicks' });
  await sleep(1000); // past the first plan's drawing
  const frames = () => page.evaluate(() => window.__quadlab.app.metrics.frameEvents);
  const [a, framesA] = [await metrics(cdp), await frames()];
  await sleep(SECONDS * 1000);
  const [b, framesB] = [await metrics(cdp), await frames()];
  const d = Object.fromEntries(KEYS.map((k) => [k, b[k] - a[k]]));
  const wall = b.time - a.time;
  const work = d.ScriptDuration + d.LayoutDuration + d.RecalcStyleDuration;
  const pct = (v, of) => `${((100 * v) / of).toFixed(1)} %`;
  console.log(`circle at 1× for ${wall.toFixed(1)} s (${framesB - framesA} frame events)`);
  for (const k of KEYS) console.log(`  ${k.padEnd(20)} ${(d[k] * 1000).toFixed(0).padStart(6)} ms  ${pct(d[k], wall)} of the wall clock`);
  console.log(`script + layout + style: ${pct(work, wall)} of the wall clock, ${pct(work, d.TaskDuration)} of the main thread's tasks (target ≤ 35 %)`);
  await page.close();
} finally {
  await browser.close();
  await server.stop();
}
