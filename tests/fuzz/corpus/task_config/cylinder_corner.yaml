# Task network of a held cylinder on a box (the paper's Fig. 1: a cylindrical
# object pivoting on a corner). The box's top corner is (corner_x, corner_y,
# corner_z); its top edge through the corner runs along the world's x axis.
# The cylinder's axis is the tool frame's z axis. Lengths in metres.
task: cylinder_corner
description: held cylinder pivoting on a box's top corner and lying across its top edge
plugins: [cylinder_on_corner, cylinder_on_edge, pivot_on_edge, slide_along_edge]
parameters:
  corner_x:        {}
  corner_y:        {}
  corner_z:        {}
  cylinder_radius: {min: 0.0, max: 0.5}
contacts:
  # side on the corner: the contact stays on one generator of the cylinder
  # (no spin about its axis) and slides along it; the corner is fixed.
  corner: {model: cylinder_on_corner, motion: pivot_on_edge}
  # side across the edge: slides along the cylinder's axis and along the edge.
  edge: {model: cylinder_on_edge, motion: slide_along_edge}
states:
  free: []
  corner: [corner]
  edge: [edge]
initial_state: free
transitions:
  free: [corner, edge]
  corner: [free, edge]
  edge: [free, corner]
incompatible: [[corner, edge]]
estimation:
  estimator: iv
  rank_tolerance: 1.0e-9
  max_std: 1.0
