// The x–y plane seen from +z (y up) with an orthographic camera: metres on a grid, the vehicle
// with its thrust arrows, the reference (its targets draggable), the current plan as a ghost path,
// a fading trail, and an arrow at the edge toward the vehicle when it is out of view.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { PlanPath } from './plan_path.js';
import { attachPointer } from './scene_pointer.js';
import { createOffscreenArrow } from './offscreen.js';
import { rotorLayout } from './rotors.js';
import { draggableTargets } from './target_drag.js';
import { createGhosts } from './ghosts.js';

export const COLORS = {
  background: 0x10151b,
  grid: 0x1e2731,
  axes: 0x3a4a5a,
  body: 0xe6edf3,
  rotor1: 0xff8a3d, // u1, at body +x
  rotor2: 0x3db8ff, // u2, at body −x
  plan: 0x8fd16a,
  trail: 0xffd54a,
  reference: 0xc77dff,
};
const VIEW_HEIGHT = 7; // metres visible vertically at zoom 1
const TRAIL_POINTS = 600; // 6 s at dt = 0.01
const ARROW_M_PER_N = 0.1; // thrust arrow length per newton (hover ≈ 0.29 m)

let container, renderer, scene, camera, controls;
let vehicle, arrows, planPath, trail, referenceGroup, desMarker, offscreen, pinGroup, ghosts;
let vehicleArm = 0.25; // the vehicle model's arm (m): the pins' ghosts are drawn with it
let handles = []; // the reference's draggable targets (target_drag.js)
let hooks = {};
let vehicleMoved = false; // a new pose waits for the next render (onVehicleDrawn)
let dirty = true;
let follow = false;
let planRevision = null; // revision of a plan set but not yet rendered
const position = new THREE.Vector2();
const counters = { ticks: 0, renders: 0, renderMs: 0, plans: 0 }; // for the frame-rate figures and tests

/**
 * hooks: onPush(impulse [dvx, dvy, dω]), onTargetDrag(handle, x, y) (a target marker dragged to
 * (x, y) m), onPlanDrawn(revision, time), onVehicleDrawn(time).
 */
export function init(element, sceneHooks) {
  container = element;
  hooks = sceneHooks;

  renderer = new THREE.WebGLRenderer({ antialias: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  renderer.setClearColor(COLORS.background);
  container.append(renderer.domElement);

  scene = new THREE.Scene();
  camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.1, 100);
  camera.position.set(0, 0, 10);

  // GridHelper lies in x–z; turn it into the x–y plane. 1 m cells, axes drawn brighter.
  const grid = new THREE.GridHelper(60, 60, COLORS.axes, COLORS.grid);
  grid.rotation.x = Math.PI / 2;
  grid.position.z = -1;
  scene.add(grid);

  referenceGroup = new THREE.Group();
  scene.add(referenceGroup);
  desMarker = new THREE.Mesh(
    new THREE.RingGeometry(0.05, 0.075, 24),
    new THREE.MeshBasicMaterial({ color: COLORS.reference }),
  );
  scene.add(desMarker);

  planPath = new PlanPath(new THREE.LineBasicMaterial({ color: COLORS.plan, transparent: true, opacity: 0.5 }));
  scene.add(planPath.line);

  trail = makeTrail();
  scene.add(trail);
  pinGroup = new THREE.Group(); // pinned runs' paths, under the live trail
  scene.add(pinGroup);
  const ghostGroup = new THREE.Group(); // the pins' vehicles while replaying (ghosts.js)
  scene.add(ghostGroup);
  ghosts = createGhosts(ghostGroup);

  // The left button pushes or drags a target (scene_pointer.js); right or middle drag pans, the wheel zooms.
  controls = new OrbitControls(camera, renderer.domElement);
  controls.enableRotate = false;
  controls.zoomToCursor = true;
  controls.mouseButtons = { LEFT: null, MIDDLE: THREE.MOUSE.PAN, RIGHT: THREE.MOUSE.PAN };
  controls.addEventListener('change', () => (dirty = true));

  attachPointer(renderer.domElement, {
    clientToWorld, worldToClient, handles: () => handles, vehicle: () => position,
  }, { onPush: (impulse) => hooks.onPush?.(impulse), onTargetDrag: (...args) => hooks.onTargetDrag?.(...args) });
  offscreen = createOffscreenArrow(container, () => centreOn(position.x, position.y));
  new ResizeObserver(onWindowResize).observe(container);
  onWindowResize();
  setVehicleModel(0.2);
  renderer.setAnimationLoop(animate);
}

function onWindowResize() {
  const width = Math.max(1, container.clientWidth);
  const height = Math.max(1, container.clientHeight);
  const aspect = width / height;
  camera.left = (-VIEW_HEIGHT / 2) * aspect;
  camera.right = (VIEW_HEIGHT / 2) * aspect;
  camera.top = VIEW_HEIGHT / 2;
  camera.bottom = -VIEW_HEIGHT / 2;
  camera.updateProjectionMatrix();
  renderer.setSize(width, height);
  dirty = true;
}

function animate() {
  counters.ticks++;
  if (follow && vehicle) {
    const { x, y } = vehicle.position;
    camera.position.set(x, y, camera.position.z);
    controls.target.set(x, y, 0);
  }
  controls.update();
  if (!dirty) return;
  dirty = false;
  const start = performance.now();
  renderer.render(scene, camera);
  counters.renderMs += performance.now() - start;
  counters.renders++;
  showOffscreen();
  if (planRevision !== null) {
    hooks.onPlanDrawn?.(planRevision, performance.now());
    planRevision = null;
  }
  if (vehicleMoved) {
    hooks.onVehicleDrawn?.(performance.now());
    vehicleMoved = false;
  }
}

/** Rebuilds the vehicle for an arm length r (m): body, rotor 1 at +x, rotor 2 at −x, arrows. */
export function setVehicleModel(arm) {
  vehicleArm = arm;
  if (vehicle) scene.remove(vehicle);
  vehicle = new THREE.Group();
  const body = new THREE.Mesh(
    new THREE.BoxGeometry(2 * arm, 0.04, 0.01),
    new THREE.MeshBasicMaterial({ color: COLORS.body }),
  );
  vehicle.add(body);
  arrows = [];
  for (const { rotor: k, x, rotorY, arrowY } of rotorLayout(arm)) {
    const color = k === 1 ? COLORS.rotor1 : COLORS.rotor2;
    const rotor = new THREE.Mesh(new THREE.BoxGeometry(0.12, 0.035, 0.01), new THREE.MeshBasicMaterial({ color }));
    rotor.position.set(x, rotorY, 0);
    vehicle.add(rotor);
    const arrow = new THREE.ArrowHelper(new THREE.Vector3(0, 1, 0), new THREE.Vector3(x, arrowY, 0), 0.3, color, 0.06, 0.05);
    vehicle.add(arrow);
    arrows.push(arrow);
  }
  vehicle.position.z = 1; // above the paths
  scene.add(vehicle);
  dirty = true;
}

/** Places the vehicle at state z = [x, vx, y, vy, θ, ω] with rotor thrusts u = [u1, u2] (N). */
export function showVehicle(z, u, zDes) {
  vehicle.position.set(z[0], z[2], 1);
  vehicle.rotation.z = z[4];
  position.set(z[0], z[2]);
  u?.forEach((thrust, i) => {
    if (thrust === null) return;
    arrows[i].setDirection(new THREE.Vector3(0, Math.sign(thrust) || 1, 0));
    arrows[i].setLength(Math.max(Math.abs(thrust) * ARROW_M_PER_N, 1e-3), 0.06, 0.05);
  });
  if (zDes && zDes[0] !== null) desMarker.position.set(zDes[0], zDes[2], 0.5);
  vehicleMoved = true;
  dirty = true;
}

/** The planned trajectory (rows of [x, vx, y, vy, θ, ω]) as a faint path; for MPC its window. */
export function showPlan(plan) {
  planPath.set(plan.z);
  counters.plans++;
  planRevision = plan.revision;
  dirty = true;
}

/** Shows or hides the plan's path (a saved run's replay has no plans). */
export function setPlanVisible(on) {
  planPath.line.visible = on;
  dirty = true;
}

/** A replay's plan: the path of `z` (rows of the state), or none for null; not a new live plan. */
export function showPlanPath(z) {
  if (z) planPath.set(z);
  setPlanVisible(Boolean(z));
}

/** The plan path's first point ([x, y]) and its length, for tests. */
export const planShown = () => {
  const a = planPath.line.geometry.attributes.position.array;
  return { visible: planPath.line.visible, points: planPath.length, first: planPath.length ? [a[0], a[1]] : null };
};

function makeTrail() {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(TRAIL_POINTS * 3), 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(new Float32Array(TRAIL_POINTS * 3), 3));
  geometry.setDrawRange(0, 0);
  return new THREE.Line(geometry, new THREE.LineBasicMaterial({ vertexColors: true }));
}

const bg = new THREE.Color(COLORS.background);
const trailColor = new THREE.Color(COLORS.trail);
const mixed = new THREE.Color();

/** The last TRAIL_POINTS positions flown up to step index `end` (excluded), fading with age. */
export function showTrail(log, end = log.length) {
  const count = Math.min(end, TRAIL_POINTS);
  const start = end - count;
  const pos = trail.geometry.attributes.position;
  const col = trail.geometry.attributes.color;
  for (let i = 0; i < count; i++) {
    pos.setXYZ(i, log.z[0][start + i], log.z[2][start + i], 0.2);
    mixed.lerpColors(bg, trailColor, (i + 1) / count);
    col.setXYZ(i, mixed.r, mixed.g, mixed.b);
  }
  pos.needsUpdate = true;
  col.needsUpdate = true;
  trail.geometry.setDrawRange(0, count);
  trail.geometry.computeBoundingSphere();
  dirty = true;
}

/** The pinned runs' whole flown paths ([{colour, log}]), faded, each in its colour. */
export function showPins(pins) {
  for (const child of [...pinGroup.children]) {
    child.geometry.dispose();
    child.material.dispose();
    pinGroup.remove(child);
  }
  ghosts.setPins(pins);
  for (const { colour, log } of pins) {
    const points = log.t.map((_, i) => [log.z[0][i], log.z[2][i]])
      .filter(([x, y]) => Number.isFinite(x) && Number.isFinite(y)) // a diverged run's nulls
      .map(([x, y]) => new THREE.Vector3(x, y, 0.15));
    const material = new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.6 });
    pinGroup.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), material));
  }
  dirty = true;
}

/** The pins' vehicles, faint, at their poses at t (s), the replayed t; null: none (live). */
export function showGhosts(t) {
  ghosts.place(t, vehicleArm);
  dirty = true;
}

/** The ghosts drawn ([{colour, t, z}]), for tests. */
export const ghostsShown = () => ghosts.shown();

/** A pose marker: a bar across the body at angle θ with a tick along body +y (thrust up). */
function poseMarker(x, y, theta, arm) {
  const points = [[-arm, 0], [arm, 0], [0, 0], [0, 0.15], [arm, 0], [arm - 0.06, 0.05]];
  const geometry = new THREE.BufferGeometry().setFromPoints(points.map(([px, py]) => new THREE.Vector3(px, py, 0)));
  const marker = new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color: COLORS.reference }));
  marker.position.set(x, y, 0.1);
  marker.rotation.z = theta;
  return marker;
}

/**
 * The reference of a spec: the circle, the setpoint, or every schedule segment's target. Its
 * targets can be dragged unless `draggable` is false (a saved run's: the drag would edit the live session).
 */
export function showReference(spec, draggable = true) {
  for (const child of [...referenceGroup.children]) {
    child.geometry.dispose();
    referenceGroup.remove(child);
  }
  const ref = spec.reference ?? {};
  const arm = spec.model?.arm ?? 0.2;
  handles = draggable ? draggableTargets(spec) : [];
  if (ref.type === 'circle') {
    const curve = new THREE.EllipseCurve(0, 0, ref.radius, ref.radius);
    const circle = new THREE.LineLoop(
      new THREE.BufferGeometry().setFromPoints(curve.getPoints(128)),
      new THREE.LineDashedMaterial({ color: COLORS.reference, dashSize: 0.1, gapSize: 0.07 }),
    );
    circle.computeLineDistances();
    referenceGroup.add(circle);
  } else if (ref.type === 'schedule') {
    const seen = new Set();
    for (const segment of spec.controller?.schedule ?? []) {
      const [x, , y, , theta] = segment.target;
      const key = `${x},${y},${theta}`;
      if (!seen.has(key)) referenceGroup.add(poseMarker(x, y, theta, arm));
      seen.add(key);
    }
  } else if (ref.target) {
    referenceGroup.add(poseMarker(ref.target[0], ref.target[2], ref.target[4], arm));
  }
  dirty = true;
}

/** Centres the view on a box [xMin, yMin, xMax, yMax] (m) with a margin. */
export function frame([xMin, yMin, xMax, yMax]) {
  const cx = (xMin + xMax) / 2;
  const cy = (yMin + yMax) / 2;
  camera.position.set(cx, cy, 10);
  controls.target.set(cx, cy, 0);
  const aspect = container.clientWidth / Math.max(1, container.clientHeight);
  const fit = Math.min(VIEW_HEIGHT / (yMax - yMin + 2), (VIEW_HEIGHT * aspect) / (xMax - xMin + 2));
  camera.zoom = Math.min(fit, 1.5);
  camera.updateProjectionMatrix();
  controls.update();
  dirty = true;
}

/** The world box [xMin, yMin, xMax, yMax] (m) the view shows now. */
export function viewBox() {
  const rect = renderer.domElement.getBoundingClientRect();
  const a = clientToWorld(rect.left, rect.bottom);
  const b = clientToWorld(rect.right, rect.top);
  return [a.x, a.y, b.x, b.y];
}

export const following = () => follow;

/** Pans the view (same zoom) to put (x, y) m at its centre. */
export function centreOn(x, y) {
  camera.position.set(x, y, camera.position.z);
  controls.target.set(x, y, 0);
  controls.update();
  dirty = true;
}

// The arrow toward the vehicle, from the view as just rendered.
function showOffscreen() {
  const rect = renderer.domElement.getBoundingClientRect();
  const c = worldToClient(position.x, position.y);
  const centre = clientToWorld(rect.left + rect.width / 2, rect.top + rect.height / 2);
  offscreen.update({ x: c.x - rect.left, y: c.y - rect.top }, centre.distanceTo(position));
}

export function setFollow(on) {
  follow = on;
  dirty = true;
}

function clientToWorld(clientX, clientY) {
  const rect = renderer.domElement.getBoundingClientRect();
  const ndc = new THREE.Vector3(((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1, 0);
  ndc.unproject(camera);
  return new THREE.Vector2(ndc.x, ndc.y);
}

/** Client (CSS pixel) coordinates of a world point: for tests and overlays. */
export function worldToClient(x, y) {
  const rect = renderer.domElement.getBoundingClientRect();
  const p = new THREE.Vector3(x, y, 0).project(camera);
  return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
}

/** The vehicle as drawn: position (m), θ (rad), thrust arrow lengths and bases' x (m), for tests. */
export const vehiclePose = () => ({
  x: vehicle.position.x, y: vehicle.position.y, theta: vehicle.rotation.z,
  arrows: arrows.map((a) => a.cone.position.y),
  arrowBases: arrows.map((a) => a.position.x), // body frame: u1's, then u2's
  trailPoints: trail.geometry.drawRange.count,
});

export const stats = () => ({
  ...counters, pinPaths: pinGroup.children.length, planPoints: planPath.length, planAllocations: planPath.allocations, planVisible: planPath.line.visible,
});

/** Calls onFps(renders in the last second) once a second. */
export function sampleFps(onFps) {
  let last = counters.renders;
  setInterval(() => {
    onFps(counters.renders - last);
    last = counters.renders;
  }, 1000);
}
