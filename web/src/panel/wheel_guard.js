// lil-gui turns a wheel over a number control into value steps: scrolling the panel past a
// slider would retune the weights it passes (five ticks took R u1 from 1 to 0.001 and sent three
// PATCHes). A wheel changes a control only while its input has focus; otherwise it scrolls.
export function guardWheel(root) {
  root.addEventListener('wheel', (e) => {
    const control = e.target instanceof Element ? e.target.closest('.lil-controller') : null;
    if (!control || control.contains(document.activeElement)) return;
    e.stopPropagation(); // before lil-gui's listener on the slider; the default (scroll) goes on
  }, { capture: true });
}
