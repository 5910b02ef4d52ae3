# Every problem below must be reported, not just the first.
task: broken_peg
plugins: [c1_tangent, fixed_in_object]
parameters:
  peg_radius: {min: 0.2, max: 0.1}
contacts:
  c1: {model: c1_tangent, motion: fixed_in_object}
  c2: {model: c1_tangent, motoin: fixed_in_object}
states:
  free: []
  c1: [c1, c9]
transitions:
  free: [c1, nowhere]
  c1: [free]
initial_state: start
segmentation:
  window: abc
  r2_threshold: 2
