// The status bar's "Sweep" button: the sweep panel takes the charts' place, and gives it back.
import * as sweepPanel from './sweep_panel.js';

/** tab: the button; charts, panel: the sections it swaps. */
export function initTab(tab, charts, panel) {
  tab.addEventListener('click', () => {
    const on = tab.getAttribute('aria-pressed') !== 'true';
    tab.setAttribute('aria-pressed', String(on));
    [charts.hidden, panel.hidden] = [on, !on];
    if (on) sweepPanel.shown();
  });
}
