// One time for every run: while replaying, each pinned run's vehicle is drawn faint, in the pin's
// colour, at its recorded pose at the replayed t, so runs can be compared pose by pose (as one
// cursor drives every view in Rerun's time panel). scene.js hands this module its THREE group and
// the pins it draws; replay_view.js sets the t.
import * as THREE from 'three';

const GHOST_OPACITY = 0.35; // under the vehicle drawn in full
const T_SLACK = 1e-9; // the same t on two runs of one dt, whatever the rounding

/** The index of the last step of `log` at or before t, or -1 (t before its first step). */
export function stepAtTime(log, t) {
  return log.indexAtTime(t + T_SLACK) - 1; // the one before the first step after t
}

// A faint body of arm length r (m) in `colour`: the bar and both rotors, no arrows.
function ghostBody(arm, colour) {
  const material = new THREE.MeshBasicMaterial({ color: colour, transparent: true, opacity: GHOST_OPACITY });
  const body = new THREE.Group();
  body.add(new THREE.Mesh(new THREE.BoxGeometry(2 * arm, 0.04, 0.01), material));
  for (const x of [arm, -arm]) {
    const rotor = new THREE.Mesh(new THREE.BoxGeometry(0.12, 0.035, 0.01), material);
    rotor.position.set(x, 0.02, 0);
    body.add(rotor);
  }
  return body;
}

/** The ghosts' state: the group they hang in (inside the scene), the pins and the t shown. One
 *  body per pin, built when the pins or the arm change and moved at each replayed step. */
export function createGhosts(group) {
  let pins = [];
  let bodies = []; // one per pin, in pins' order
  let builtArm = null;
  let shown = []; // [{colour, t, z}] as last placed, for tests

  const dispose = () => {
    for (const body of bodies) {
      body.traverse((o) => o.geometry?.dispose());
      body.children[0]?.material.dispose(); // one material for the whole body
      group.remove(body);
    }
    bodies = [];
    builtArm = null;
  };
  const build = (arm) => {
    dispose();
    bodies = pins.map(({ colour }) => ghostBody(arm, colour));
    bodies.forEach((b) => group.add(b));
    builtArm = arm;
  };

  return {
    /** The pinned runs ([{colour, log}]); their ghosts come at the next place(). */
    setPins(next) {
      pins = next;
      dispose();
      shown = [];
    },
    /** Each pin's ghost at t (s) for a vehicle of arm r; t null: none (live). */
    place(t, arm) {
      shown = [];
      if (t !== null && arm !== builtArm) build(arm);
      pins.forEach(({ colour, log }, k) => {
        const body = bodies[k];
        if (!body) return;
        const i = t === null ? -1 : stepAtTime(log, t);
        const z = i >= 0 ? log.z.map((c) => c[i]) : null;
        // Before its start or diverged (its nulls): no ghost.
        body.visible = Boolean(z) && Number.isFinite(z[0]) && Number.isFinite(z[2]);
        if (!body.visible) return;
        body.position.set(z[0], z[2], 0.9); // under the vehicle (z = 1), over the paths
        body.rotation.z = z[4];
        shown.push({ colour, t: log.t[i], z });
      });
    },
    /** The ghosts as placed: [{colour, t, z}], for tests. */
    shown: () => structuredClone(shown),
  };
}
