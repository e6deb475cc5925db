// Shared fixtures for the browser tests: the real quadlab server on a free port, Debian's
// Chromium through playwright-core (installed by `npm ci` in web/), and helpers to drive the page.
import assert from 'node:assert/strict';
import { after, before } from 'node:test';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

// The tests' npm packages live in web/node_modules, so resolve them from there.
const require = createRequire(new URL('../../web/package.json', import.meta.url));
const { chromium } = require('playwright-core');
export const { PNG } = require('pngjs');

export const REPO = fileURLToPath(new URL('../../', import.meta.url));
export const OUTPUT = path.join(REPO, 'tests/e2e/output');
export const WEB_ROOT = path.join(REPO, 'web/dist');
const BIN = process.env.QUADLAB_BIN ?? path.join(REPO, 'build/server/quadlab');
const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';
const CHROMIUM_ARGS = [
  '--headless=new', '--no-sandbox', '--disable-gpu', '--enable-unsafe-swiftshader', '--disable-quic',
  '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync',
];
export const VIEWPORT = { width: 1280, height: 720 };

// Token mode (issue 25): QUADLAB_E2E_TOKEN=T serves with --token T. Each browser profile logs in
// once through the /?token= link, as a user does, and the tests' own requests to the server carry
// the token in a header, as a script does. Unset: no token, loopback's default.
export const TOKEN = process.env.QUADLAB_E2E_TOKEN ?? '';
if (TOKEN) {
  const plainFetch = globalThis.fetch;
  globalThis.fetch = (input, init = {}) => {
    const headers = new Headers(init.headers);
    if (String(input.url ?? input).startsWith('http://127.0.0.1:') && !headers.has('Authorization')) {
      headers.set('Authorization', `Bearer ${TOKEN}`);
    }
    return plainFetch(input, { ...init, headers });
  };
}
const loggedIn = new WeakSet();

/** In token mode, opens the server's /?token= link once in this profile (the cookie then goes
 *  with every request of its pages, on any port of 127.0.0.1). */
export async function logIn(context, url) {
  if (!TOKEN || loggedIn.has(context)) return;
  const page = await context.newPage();
  const res = await page.goto(`${new URL(url).origin}/?token=${TOKEN}`);
  assert.equal(res.status(), 200, 'the token link opens the dashboard');
  assert.equal(new URL(page.url()).search, '', 'the token is gone from the address');
  await page.close();
  loggedIn.add(context);
}

fs.mkdirSync(OUTPUT, { recursive: true });

function freePort() {
  return new Promise((resolve, reject) => {
    const probe = net.createServer();
    probe.once('error', reject);
    probe.listen(0, '127.0.0.1', () => {
      const { port } = probe.address();
      probe.close(() => resolve(port));
    });
  });
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Starts `quadlab serve` and waits for GET /api/health. Returns {url, stop(), output()}.
 *  allowHosts: further names for --allow-host (a relay on another port is one, as nginx is). */
export async function startServer({ allowHosts = [] } = {}) {
  for (const [what, file] of [['server binary (set QUADLAB_BIN)', BIN], ['web build (cd web && npm run build)', path.join(WEB_ROOT, 'index.html')]]) {
    if (!fs.existsSync(file)) throw new Error(`missing ${what}: ${file}`);
  }
  const port = await freePort();
  const url = `http://127.0.0.1:${port}`;
  const access = [...(TOKEN ? ['--token', TOKEN] : []), ...allowHosts.flatMap((h) => ['--allow-host', h])];
  const proc = spawn(BIN, ['serve', '--host', '127.0.0.1', '--port', String(port), '--web-root', WEB_ROOT, ...access], {
    stdio: ['ignore', 'pipe', 'pipe'],
  });
  let output = '';
  proc.stdout.on('data', (d) => (output += d));
  proc.stderr.on('data', (d) => (output += d));
  const exited = new Promise((resolve) => proc.once('exit', resolve));
  // Never leave a server behind, even when the test process dies early.
  process.once('exit', () => proc.exitCode === null && proc.kill('SIGKILL'));

  const deadline = Date.now() + 20_000;
  for (;;) {
    if (proc.exitCode !== null) throw new Error(`quadlab serve exited with ${proc.exitCode}:\n${output}`);
    try {
      const res = await fetch(`${url}/api/health`);
      if (res.ok) break;
    } catch {
      // not listening yet
    }
    if (Date.now() > deadline) {
      proc.kill('SIGKILL');
      throw new Error(`quadlab serve did not answer /api/health within 20 s:\n${output}`);
    }
    await sleep(100);
  }
  return {
    url,
    output: () => output,
    async stop() {
      if (proc.exitCode !== null) return;
      proc.kill('SIGTERM');
      const timer = setTimeout(() => proc.kill('SIGKILL'), 3000);
      await exited;
      clearTimeout(timer);
    },
  };
}

/**
 * A TCP relay in front of the server, so a test can cut every open connection (dropAll) and
 * watch the page reconnect. Returns {url, dropAll(), close()}.
 */
export async function startRelay(targetUrl) {
  const target = new URL(targetUrl);
  const sockets = new Set();
  const relay = net.createServer((client) => {
    const upstream = net.connect(Number(target.port), target.hostname);
    for (const [a, b] of [[client, upstream], [upstream, client]]) {
      sockets.add(a);
      a.on('close', () => sockets.delete(a));
      a.on('error', () => b.destroy());
      a.pipe(b);
    }
  });
  const port = await new Promise((resolve) => relay.listen(0, '127.0.0.1', () => resolve(relay.address().port)));
  return {
    url: `http://127.0.0.1:${port}`,
    dropAll: () => sockets.forEach((s) => s.destroy()),
    close: () => new Promise((resolve) => {
      sockets.forEach((s) => s.destroy());
      relay.close(resolve);
    }),
  };
}

/** Chromium with a fresh profile directory, removed again by close(). */
export async function launchBrowser() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'quadlab-e2e-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    args: CHROMIUM_ARGS,
    headless: true,
    viewport: VIEWPORT,
    acceptDownloads: true,
  });
  return {
    context,
    async close() {
      await context.close();
      fs.rmSync(profile, { recursive: true, force: true });
    },
  };
}

// SwiftShader's performance notes are warnings about the software GL, not errors of the page.
const IGNORED_CONSOLE = [/GPU stall due to ReadPixels/];

/**
 * Opens the dashboard in a new tab and waits until a session streams frames and has a plan.
 * page.problems collects console errors and uncaught exceptions. beforeGoto(page) runs before the
 * page loads (e.g. to watch its event streams from the first message).
 */
export async function openDashboard(context, url, { expectedErrors = [], beforeGoto } = {}) {
  await logIn(context, url);
  const page = await context.newPage();
  await beforeGoto?.(page);
  page.problems = [];
  const ignored = [...IGNORED_CONSOLE, ...expectedErrors];
  page.on('console', (msg) => {
    if (msg.type() === 'error' && !ignored.some((re) => re.test(msg.text()))) page.problems.push(`console: ${msg.text()}`);
  });
  page.on('pageerror', (err) => page.problems.push(`pageerror: ${err.message}`));
  await page.goto(url);
  await waitForRun(page);
  return page;
}

/** Waits for frames and a plan from the current session (optionally a given scenario). */
export async function waitForRun(page, scenario = null, timeout = 20_000) {
  await page.waitForFunction(
    (name) => {
      const q = window.__quadlab;
      return q?.sessionId && q.log.length > 5 && q.app.plan && (!name || q.app.scenario === name);
    },
    scenario,
    { timeout, polling: 50 },
  );
}

export const debug = (page, fn, arg) => page.evaluate(fn, arg);

/** The lil-gui controller row whose label starts with `label`. */
export function controller(page, label) {
  return page.locator('#controls .lil-controller').filter({
    has: page.locator('.lil-name', { hasText: new RegExp(`^${label.replace(/[()]/g, '\\$&')}`) }),
  }).first();
}

/** Clicks a lil-gui slider at a fraction of its width (0 = min, 1 = max). */
export async function clickSlider(page, label, fraction) {
  const slider = controller(page, label).locator('.lil-slider');
  await slider.scrollIntoViewIfNeeded();
  const box = await slider.boundingBox();
  await page.mouse.click(box.x + fraction * box.width, box.y + box.height / 2);
}

export async function clickButton(page, label) {
  const button = page.locator('#controls .lil-controller button', { hasText: label }).first();
  await button.scrollIntoViewIfNeeded();
  await button.click();
}

export async function setCheckbox(page, folder, checked) {
  // The folder whose own title is `folder` (not an ancestor that merely contains it).
  const box = page.locator(`#controls .lil-gui:has(> .lil-title:text-is("${folder}")) > .lil-children input[type=checkbox]`).first();
  await box.scrollIntoViewIfNeeded();
  await box.setChecked(checked);
}

export async function selectOption(page, label, value) {
  const select = controller(page, label).locator('select');
  await select.selectOption(value);
}

/** The session's view straight from the server (independent of the page). */
export async function sessionView(baseUrl, page) {
  const id = await debug(page, () => window.__quadlab.sessionId);
  const res = await fetch(`${baseUrl}/api/sessions/${id}`);
  if (!res.ok) throw new Error(`GET session ${id}: ${res.status}`);
  return res.json();
}

/** Figures measured by the tests: printed, and gathered in output/figures.json. */
export function report(name, value, unit = '') {
  const file = path.join(OUTPUT, 'figures.json');
  const figures = fs.existsSync(file) ? JSON.parse(fs.readFileSync(file, 'utf8')) : {};
  figures[name] = { value, unit };
  fs.writeFileSync(file, `${JSON.stringify(figures, null, 2)}\n`);
  console.log(`figure: ${name} = ${typeof value === 'number' ? value.toFixed(1) : JSON.stringify(value)} ${unit}`);
}

export const screenshotPath = (name) => path.join(OUTPUT, `${name}.png`);

/** Starts the server and the browser before a test file's tests and stops both after them:
 *  `const env = useServerAndBrowser();`, then `env.server.url`, `env.browser.context` in tests. */
export function useServerAndBrowser(serverOptions = {}) {
  const env = {};
  before(async () => {
    env.server = await startServer(serverOptions);
    env.browser = await launchBrowser();
  });
  after(async () => {
    await env.browser?.close();
    await env.server?.stop();
  });
  return env;
}

/** Opens `url` in a fresh tab, runs `body(page)`, requires a clean console, and closes the tab. */
export async function inTab(browser, url, body, { expectedErrors, beforeGoto } = {}) {
  const page = await openDashboard(browser.context, url, { expectedErrors, beforeGoto });
  try {
    await body(page);
    assert.deepEqual(page.problems, [], 'console errors or uncaught exceptions');
  } finally {
    await page.close();
  }
}

