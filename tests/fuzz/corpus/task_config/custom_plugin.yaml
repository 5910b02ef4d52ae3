# The peg-in-hole task network with contact c1 served by the outside plugin
# tip_rim_on_table instead of the built-in c1_tangent. Lengths in metres.
task: peg_in_hole_custom_c1
description: 3-D peg-in-hole insertion, c1 from the tip_rim_on_table plugin
plugins: [tip_rim_on_table, c2_tangent, c3_tangent, fixed_in_object, pivot_on_edge,
          slide_along_axis]
parameters:
  peg_radius:     {min: 0.0, max: 0.1}
  peg_length:     {min: 0.0, max: 1.0}
  surface_height: {}
  hole_center_x:  {}
  hole_center_y:  {}
  hole_radius:    {min: 0.0, max: 0.1}
contacts:
  c1: {model: tip_rim_on_table, motion: fixed_in_object}
  c2: {model: c2_tangent, motion: pivot_on_edge}
  c3: {model: c3_tangent, motion: slide_along_axis}
states:
  free: []
  c1: [c1]
  c2: [c2]
  c3: [c3]
  c23: [c2, c3]
initial_state: free
transitions:
  free: [c1]
  c1: [free, c2]
  c2: [free, c1, c3, c23]
  c3: [free, c2, c23]
  c23: [free, c2, c3]
estimation:
  estimator: iv
  circle_fit:
    point_label: rim
    center_x: hole_center_x
    center_y: hole_center_y
    radius: hole_radius
