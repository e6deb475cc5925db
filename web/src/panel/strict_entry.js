// A lil-gui number box that refuses what the server would not take, instead of clamping it to the
// slider's ends and snapping it to the slider's step on every keystroke. The typed text is read
// when the entry is finished (Enter or leaving the box): taken exactly, or refused with a toast
// naming the field and the box back at the value in force (field_bounds.js).
import { parseBounded } from './field_bounds.js';

/**
 * controller: a lil-gui NumberController. bound: {field, min, max, integer}. refuse(message):
 * says why a value was not taken. check(value): another reason to refuse it (or null).
 */
export function strictEntry(controller, bound, { refuse, check = () => null }) {
  const input = controller.$input;
  // lil-gui's own 'input' listener (on the box) clamps and snaps as one types: stop it here,
  // on the way down. Its drag, wheel and arrow keys stay, within the slider's range.
  controller.$widget.addEventListener('input', (e) => {
    if (e.target === input) e.stopPropagation();
  }, true);
  input.addEventListener('change', () => {
    const parsed = parseBounded(input.value, bound);
    const error = parsed.error ?? check(parsed.value);
    if (error) {
      refuse(error);
      controller.updateDisplay(); // the value in force
    } else if (parsed.value !== controller.getValue()) {
      controller.setValue(parsed.value); // exact: setValue neither clamps nor snaps
    }
  });
  input.addEventListener('keydown', (e) => {
    if (e.key !== 'Escape') return;
    controller.updateDisplay();
    input.blur();
  });
  return controller;
}
