// The arrow at the scene's edge that points toward the vehicle when it is off screen, with its
// distance from the view's centre. Clicking it brings the vehicle back into view.
import { formatMetres } from '../core/format.js';

const MARGIN_PX = 30; // the arrow's centre stays this far inside the scene's edge

/**
 * Where the arrow goes for a vehicle at (px, py) in a width × height scene (CSS px, y down):
 * null while the vehicle is inside; else {x, y} on the rectangle MARGIN_PX inside the edge, on
 * the line from the centre to the vehicle, and angle (rad, clockwise from +x as on screen).
 */
export function edgeArrow(width, height, px, py, margin = MARGIN_PX) {
  if (px >= 0 && px <= width && py >= 0 && py <= height) return null;
  const [cx, cy] = [width / 2, height / 2];
  const [dx, dy] = [px - cx, py - cy];
  const scale = Math.min(Math.max(0, cx - margin) / Math.abs(dx), Math.max(0, cy - margin) / Math.abs(dy));
  return { x: cx + dx * scale, y: cy + dy * scale, angle: Math.atan2(dy, dx) };
}

/** The arrow element inside `container` (positioned). onClick() runs when the user clicks it. */
export function createOffscreenArrow(container, onClick) {
  const el = document.createElement('button');
  el.id = 'offscreen';
  el.title = 'the vehicle is off screen: click to bring it into view';
  el.hidden = true;
  const ns = 'http://www.w3.org/2000/svg';
  const svg = document.createElementNS(ns, 'svg');
  svg.setAttribute('viewBox', '-12 -12 24 24');
  svg.setAttribute('class', 'offscreen-arrow');
  const head = document.createElementNS(ns, 'path');
  head.setAttribute('d', 'M 11 0 L -7 -9 L -3 0 L -7 9 Z'); // points along +x before rotation
  svg.append(head);
  const label = document.createElement('span');
  label.className = 'offscreen-distance';
  el.append(svg, label);
  el.addEventListener('click', () => onClick?.());
  container.append(el);

  let shown = '';
  return {
    /** point: the vehicle in container pixels; distance: metres from the view's centre. */
    update(point, distance) {
      const at = edgeArrow(container.clientWidth, container.clientHeight, point.x, point.y);
      el.hidden = !at;
      if (!at) return;
      const text = formatMetres(distance);
      const key = `${at.x.toFixed(0)},${at.y.toFixed(0)},${at.angle.toFixed(2)},${text}`;
      if (key === shown) return; // only touch the DOM when the arrow moved
      shown = key;
      el.style.left = `${at.x}px`;
      el.style.top = `${at.y}px`;
      el.dataset.angle = at.angle.toFixed(3);
      svg.style.transform = `rotate(${at.angle}rad)`;
      label.textContent = text;
    },
  };
}
