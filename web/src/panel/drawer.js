// The panel as a drawer in a narrow window (panel.css: under 1100 px it would squeeze the scene
// to nothing): the status bar's button opens and shuts it, Escape shuts it. In a wide window the
// button is not shown and the panel is always there, whatever the drawer's state.

/** button: the status bar's toggle; panel: #controls. */
export function initDrawer(button, panel) {
  const set = (open) => {
    panel.toggleAttribute('data-open', open);
    button.setAttribute('aria-expanded', String(open));
  };
  button.addEventListener('click', () => set(!panel.hasAttribute('data-open')));
  // Escape from anywhere in the drawer (a slider, a box) shuts it; the page's keys are not Escape.
  // Capture: lil-gui's controls keep their keys from bubbling.
  panel.addEventListener('keydown', (e) => {
    if (e.key === 'Escape' && panel.hasAttribute('data-open')) {
      set(false);
      button.focus();
    }
  }, true);
  return { open: () => set(true), close: () => set(false) };
}
