// Keyboard shortcuts: space pauses or resumes, → steps once while paused, r resets (while
// replaying, space and the arrows drive the replay: replayKey). Keys typed
// into a field (the panel's number boxes, the sweep's inputs) are the field's, never a shortcut.

const TYPING = new Set(['INPUT', 'TEXTAREA', 'SELECT']);

/** Is the key event aimed at something the user types into? */
export const typing = (target) => Boolean(target) && (TYPING.has(target.tagName) || target.isContentEditable === true);

/**
 * The run command for a keydown, or null. event: {key, target, ctrlKey, metaKey, altKey, repeat};
 * status: the run's status ('running' | 'paused' | 'holding' | undefined).
 */
export function keyCommand(event, status) {
  if (event.ctrlKey || event.metaKey || event.altKey || typing(event.target)) return null;
  if (event.key === ' ') return event.repeat ? null : status === 'paused' ? 'resume' : 'pause';
  if (event.key === 'ArrowRight') return status === 'paused' ? 'step' : null;
  if (event.key === 'r' || event.key === 'R') return event.repeat ? null : 'reset';
  return null;
}

/**
 * While replaying, space plays or pauses the replay and ← / → step it; r still resets the live
 * run (keyCommand). Returns 'toggle' | 'back' | 'forward' | null.
 */
export function replayKey(event) {
  if (event.ctrlKey || event.metaKey || event.altKey || typing(event.target)) return null;
  if (event.key === ' ') return event.repeat ? null : 'toggle';
  if (event.key === 'ArrowRight') return 'forward';
  if (event.key === 'ArrowLeft') return 'back';
  return null;
}
