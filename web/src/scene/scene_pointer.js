// What the left button does in the scene: pressed on a target marker it drags the target (and
// pushes nothing); shift + click anywhere else pushes the vehicle toward the pointer on release.
// A plain click (to focus the page, say) or drag pushes nothing.
// Right and middle drags (pan) and the wheel (zoom) belong to OrbitControls.

const HIT_PX = 14; // a press this close to a marker's centre grabs it
const DRAG_PX = 3; // movement below this is a click on the marker: no edit
const PUSH_GAIN = 1; // impulse in m/s per metre between the vehicle and the click
const PUSH_MAX = 3; // m/s, so a far click is a shove and not a teleport

/** The impulse [dvx, dvy, dω] for a click at `point` with the vehicle at `vehicle` (world m), or null. */
export function pushToward(vehicle, point) {
  const [dx, dy] = [point.x - vehicle.x, point.y - vehicle.y];
  const distance = Math.hypot(dx, dy);
  if (distance < 1e-3) return null;
  const speed = Math.min(PUSH_GAIN * distance, PUSH_MAX);
  return [(dx / distance) * speed, (dy / distance) * speed, 0];
}

/** Does this left press push? Only with shift held: push is a modifier, never a plain click. */
export const wantsPush = (event) => event.button === 0 && Boolean(event.shiftKey);

/**
 * canvas: the renderer's element. view: {clientToWorld(x, y), worldToClient(x, y), handles(),
 * vehicle()} where handles() are the draggable targets (target_drag.js) in world m.
 * hooks: {onPush(impulse), onTargetDrag(handle, x, y)}.
 */
export function attachPointer(canvas, view, hooks) {
  let press = null; // {id, handle|null, x, y, dragged, push}

  const grab = (event) => {
    let best = null;
    let bestPx = HIT_PX;
    for (const handle of view.handles()) {
      const c = view.worldToClient(handle.x, handle.y);
      const d = Math.hypot(c.x - event.clientX, c.y - event.clientY);
      if (d <= bestPx) [best, bestPx] = [handle, d];
    }
    return best;
  };

  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0) return;
    const handle = grab(event);
    press = { id: event.pointerId, handle, x: event.clientX, y: event.clientY, dragged: false, push: wantsPush(event) };
    if (handle) {
      canvas.setPointerCapture(event.pointerId);
      canvas.style.cursor = 'grabbing';
    }
  });

  canvas.addEventListener('pointermove', (event) => {
    if (!press) {
      canvas.style.cursor = grab(event) ? 'grab' : '';
      return;
    }
    if (press.id !== event.pointerId || !press.handle) return;
    press.dragged ||= Math.hypot(event.clientX - press.x, event.clientY - press.y) >= DRAG_PX;
    if (!press.dragged) return;
    const p = view.clientToWorld(event.clientX, event.clientY);
    hooks.onTargetDrag?.(press.handle, p.x, p.y);
  });

  const release = (event, cancelled) => {
    if (!press || press.id !== event.pointerId) return;
    const { handle, dragged, push } = press;
    press = null;
    if (handle) {
      canvas.style.cursor = 'grab';
      if (dragged && !cancelled) {
        const p = view.clientToWorld(event.clientX, event.clientY);
        hooks.onTargetDrag?.(handle, p.x, p.y);
      }
      return; // a press on a marker never pushes
    }
    if (cancelled || !push) return;
    const impulse = pushToward(view.vehicle(), view.clientToWorld(event.clientX, event.clientY));
    if (impulse) hooks.onPush?.(impulse);
  };
  canvas.addEventListener('pointerup', (event) => release(event, false));
  canvas.addEventListener('pointercancel', (event) => release(event, true));
}
