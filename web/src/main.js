// Wires the page together: each module is started on its part of the page and handed the
// controller's reactions (live/controller.js holds the page state); then the URL's run starts.
// The CSS comes in this order, so the cascade is the one the page was drawn with.
import './live/page.css';
import './scene/scene.css';
import './charts/charts.css';
import './panel/panel.css';
import './sweep/sweep.css';
import './replay/timeline.css';
import './pins/pins.css';
import * as api from './core/api.js';
import * as page from './live/controller.js';
import * as status from './live/status.js';
import { linkedStart, readUrlState } from './live/url.js';
import * as scene from './scene/scene.js';
import * as plots from './charts/plots.js';
import * as gui from './panel/gui.js';
import * as lqrInfo from './panel/lqr_info.js';
import * as replayView from './replay/replay_view.js';
import * as pinView from './pins/pin_view.js';
import * as sweepPanel from './sweep/sweep_panel.js';
import { initTab } from './sweep/sweep_tab.js';
import { initDrawer } from './panel/drawer.js';

const $ = (selector) => document.querySelector(selector);
// Page-load stages as performance marks (the browser suite reports them: tests/e2e/figures.test.mjs).
const mark = (name) => performance.mark(`quadlab:${name}`);

function wire() {
  status.init(document);
  scene.init($('#scene'), {
    onPush: page.push, onTargetDrag: page.dragTarget, onPlanDrawn: page.planDrawn, onVehicleDrawn: page.vehicleDrawn,
  });
  mark('scene');
  plots.init(document);
  mark('plots');
  $('#fit-view').addEventListener('click', page.fitView);
  $('#scene').addEventListener('pointerdown', () => page.holdPointer(true));
  window.addEventListener('pointerup', () => page.holdPointer(false));
  replayView.init(document, {
    liveLog: page.log, liveSpec: () => page.app().spec, refresh: page.refreshPlots, showLive: page.showLive,
    toast: status.toast, fileShown: status.scopeToLive, planAt: (n) => page.plans.at(n),
  });
  gui.init($('#controls'), {
    scenario: (name) => page.startScenario(name, {}),
    patch: page.edit,
    speed: page.setSpeed,
    command: page.runCommand,
    push: page.pushLive,
    follow: scene.setFollow,
    exportRun: page.exportRun,
    copyLink: page.copyLink,
    error: (message) => status.toast('error', message),
  });
  lqrInfo.init(gui.panel());
  initDrawer($('#panel-toggle'), $('#controls'));
  pinView.init($('#pins'), {
    liveLog: page.log, app: page.app, sessionId: page.sessionId, refresh: page.refreshPlots, saveUrl: page.saveUrl, toast: status.toast,
  });
  // The Sweep tab takes the charts' place; a cell + seed opens as a new live session.
  sweepPanel.init($('#sweep'), { base: page.sweepBase, open: page.startScenario, toast: status.toast });
  initTab($('#tab-sweep'), $('#charts'), $('#sweep'));
  // Capture: lil-gui's buttons keep their keys from bubbling.
  window.addEventListener('keydown', page.onKey, true);
  window.addEventListener('keyup', page.onKeyUp, true);
  window.addEventListener('pagehide', () => {
    page.stop();
    sweepPanel.stop();
  });
  scene.sampleFps(page.fpsMeasured);
}

// The run the link asks for (or hover), once the server's scenarios are known; then the pins.
async function open() {
  let wanted = { scenario: null, speed: 1, overrides: {} };
  try {
    wanted = readUrlState();
  } catch (err) {
    status.toast('error', err.message);
  }
  try {
    mark('wired');
    const { scenarios } = await api.scenarios();
    mark('scenarios');
    gui.setScenarios(scenarios);
    pinView.setDefaults(scenarios);
    const first = linkedStart(wanted, scenarios.map((s) => s.name));
    if (first.warning) status.toast('error', first.warning);
    await page.start(first.scenario, first.overrides, first.speed);
  } catch (err) {
    status.toast('error', status.describe(err, 'could not load the scenarios'));
  }
  // After the session's first solve: a link's pins flown again then do not queue behind it.
  pinView.restore(wanted.pins ?? null);
}

// Debug and test hooks: read-only views of what the page holds.
window.__quadlab = {
  get app() { return page.app(); },
  get sessionId() { return page.sessionId(); },
  log: page.log, params: gui.params, pins: pinView.debug, sweep: sweepPanel.debug, worldToClient: scene.worldToClient, sceneStats: scene.stats,
  vehiclePose: scene.vehiclePose, ghosts: scene.ghostsShown, planShown: scene.planShown, viewBox: scene.viewBox, chartZoom: plots.zoomed, replay: replayView.debug, lqrInfo: lqrInfo.debug,
  chartCursors: plots.cursors, plotLengths: plots.lengths, plotRanges: plots.xRanges, axisTitles: plots.axisTitles,
};

mark('main');
wire();
open();
