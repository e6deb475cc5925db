// The ghost of the flying plan: one THREE.Line whose position buffer is reused from plan to plan.
// MPC re-plans up to ~30 times a second; each plan only rewrites the buffer (no new geometry, no
// GPU buffer re-created) unless it is longer than any plan before, when the buffer doubles.
import * as THREE from 'three';

const INITIAL_POINTS = 256;
const Z = 0; // below the trail (0.2) and the vehicle (1)

export class PlanPath {
  constructor(material) {
    this.line = new THREE.Line(new THREE.BufferGeometry(), material);
    this.line.frustumCulled = false; // no bounding sphere to recompute for every plan
    this.allocations = 0; // buffers made so far: stays small however many plans arrive
    this.allocate(INITIAL_POINTS);
  }

  allocate(points) {
    const geometry = this.line.geometry;
    geometry.dispose(); // frees the GPU buffer of the old attribute
    geometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(points * 3), 3));
    geometry.setDrawRange(0, 0);
    this.capacity = points;
    this.allocations++;
  }

  /** Rows of [x, vx, y, vy, θ, ω] become the path through their (x, y). */
  set(z) {
    if (z.length > this.capacity) {
      let points = this.capacity;
      while (points < z.length) points *= 2;
      this.allocate(points);
    }
    const attribute = this.line.geometry.attributes.position;
    const array = attribute.array;
    for (let i = 0; i < z.length; i++) {
      array[3 * i] = z[i][0];
      array[3 * i + 1] = z[i][2];
      array[3 * i + 2] = Z;
    }
    attribute.clearUpdateRanges();
    attribute.addUpdateRange(0, 3 * z.length); // upload only the points drawn
    attribute.needsUpdate = true;
    this.line.geometry.setDrawRange(0, z.length);
  }

  get length() {
    return this.line.geometry.drawRange.count;
  }
}
