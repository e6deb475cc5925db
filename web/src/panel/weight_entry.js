// Typed entry and a reset for a weight's log slider. The slider covers a few decades and rounds
// to three digits; a student copying Q from a textbook needs the exact number, a zero (Q ≥ 0), or
// a value past the slider's ends, and a way back to the scenario's default.

/**
 * The weight typed in `text`, or why it is not one. Q may be 0 (positive semi-definite); R must
 * be > 0 (positive definite). Returns {value} or {error}.
 */
export function parseWeight(text, { allowZero }) {
  const trimmed = String(text).trim();
  // Number('') is 0 and Number('0x10') is 16: accept plain decimal notation only.
  if (!/^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i.test(trimmed)) return { error: `"${trimmed}" is not a number` };
  const value = Number(trimmed);
  if (!Number.isFinite(value)) return { error: `${trimmed} is too large` };
  if (allowZero ? value < 0 : value <= 0) return { error: allowZero ? 'must be ≥ 0' : 'must be > 0' };
  return { value };
}

/** Short text for a weight in the entry box: exact up to 6 significant digits. */
export const weightText = (v) => String(Number(v.toPrecision(6)));

/**
 * Puts an entry box and a reset button into a lil-gui controller's widget.
 * get(): the weight now; set(v): a typed weight; reset(): back to the default;
 * defaultValue(): the default (for the button's title); error(message): a refused entry.
 * Returns {update()} to show the current weight.
 */
export function attachEntry(controller, { label, allowZero, get, set, reset, defaultValue, error }) {
  const input = document.createElement('input');
  input.className = 'weight-entry';
  input.setAttribute('aria-label', `${label} value`);
  input.inputMode = 'decimal';
  const button = document.createElement('button');
  button.type = 'button';
  button.className = 'weight-reset';
  button.textContent = '↺';
  button.setAttribute('aria-label', `reset ${label}`);
  controller.$widget.append(input, button);

  const update = () => {
    if (document.activeElement !== input) input.value = weightText(get());
    const d = defaultValue();
    button.title = d === undefined ? 'reset to the scenario default' : `reset to the scenario default, ${weightText(d)}`;
  };
  input.addEventListener('change', () => {
    const parsed = parseWeight(input.value, { allowZero });
    if (parsed.error) error(`${label}: ${parsed.error}`);
    else set(parsed.value);
    input.blur();
    update();
  });
  input.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') input.blur(); // commits through 'change'
    if (e.key === 'Escape') {
      input.value = weightText(get());
      input.blur();
    }
  });
  button.addEventListener('click', () => {
    reset();
    update();
  });
  return { update };
}
