task: peg_in_hole
contacts:
  c1: {model: c1_tangent, motion: fixed_in_object}
states:
  free: [
  c1: [c1]
