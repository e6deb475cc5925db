// Where the vehicle's rotors and thrust arrows sit in the body frame (m): rotor 1 (u1) at +x,
// rotor 2 (u2) at −x, as in the model (include/quadlab/model.hpp: torque r·(u1 − u2)).

const ROTOR_Y = 0.035; // the rotor's centre above the body's axis
const ARROW_Y = 0.06; // each thrust arrow's base, just above its rotor

/** [{rotor, x, rotorY, arrowY}] for rotors 1 and 2 of arm length `arm` (m), in u's order. */
export const rotorLayout = (arm) => [
  { rotor: 1, x: arm, rotorY: ROTOR_Y, arrowY: ARROW_Y },
  { rotor: 2, x: -arm, rotorY: ROTOR_Y, arrowY: ARROW_Y },
];
