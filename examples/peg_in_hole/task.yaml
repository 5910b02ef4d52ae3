# Task network of the 3-D peg-in-hole insertion. Keys are checked: a misspelt
# or unknown key is an error naming the file and line. Lengths are in metres.
task: peg_in_hole
description: 3-D peg-in-hole insertion (Debus, Dupont & Howe)
# Plugins the task needs; each name must be found by the registry.
plugins: [c1_tangent, c2_tangent, c3_tangent, fixed_in_object, pivot_on_edge, slide_along_axis]
parameters:                     # every global property the contact models use
  peg_radius:     {min: 0.0, max: 0.1}   # plausibility bounds in metres (optional)
  peg_length:     {min: 0.0, max: 1.0}
  surface_height: {}
  hole_center_x:  {}
  hole_center_y:  {}
  hole_radius:    {min: 0.0, max: 0.1}
contacts:                       # a contact = a contact-model plugin + a motion-constraint plugin
  c1: {model: c1_tangent, motion: fixed_in_object}
  c2: {model: c2_tangent, motion: pivot_on_edge}
  c3: {model: c3_tangent, motion: slide_along_axis}
states:                         # a state = the set of contacts active at once
  free: []
  c1: [c1]
  c2: [c2]
  c3: [c3]
  c23: [c2, c3]
initial_state: free             # the state every trial starts in
default_state: free             # chosen when no contact state is accepted
transitions:                    # allowed successors of each state
  free: [c1]
  c1: [free, c2]
  c2: [free, c1, c3, c23]
  c3: [free, c2, c23]
  c23: [free, c2]
incompatible: []                # pairs of contacts that cannot be active together
segmentation:                   # which state each sample is in (docs/segmentation.md)
  method: likelihood            # likelihood (default) | paper (R^2 acceptance, for comparison)
  window: 30                    # samples (paper: 30); or window_seconds: 0.6 for any rate
  # window_stride: 1            # fit every n-th window start only; default window / 30 (1 here,
                                # 20 for 0.6 s at 1 kHz); or window_stride_seconds
  alignment: centered           # centered | trailing | leading
  min_segment_samples: 10       # no run of a state is shorter; or min_segment_seconds: 0.2
  switch_penalty: 50.0          # log-likelihood cost of a change of state
  # switch_penalty_rate: 50     # the rate the penalty is set for; scaled by sqrt(rate / 50)
                                # at others: set it with window_seconds for logs above 50 Hz
  outlier_scale: 3.0            # spread of residuals no contact explains, in noise stds
  residual_cap: 25.0            # cap on a row's squared normalised residual (outliers)
  lift_off_cost: 3.0            # cost per sample of a contact lost for a moment (a bounce); 1e9: off
  boundaries: posterior_median  # posterior_median | most_likely: where a change of state goes
  onset_reach_seconds: 0.4      # move a free -> contact change to the onset fitted to the contact's residuals, this far (s); 0: off
  max_iterations: 10            # segmentation-estimation rounds
  proposal_support_windows: 200 # the loop's start is scored on at most this many windows of samples; 0: all
  r2_threshold: 0.99            # paper method: R^2 acceptance (paper: 0.99)
  condition_limit: 1.0e4        # paper method: column-scaled condition number limit
  estimator: tls                # paper method: ls | tls (mixed LS-TLS, the paper's choice)
# noise:                        # pose noise; estimated from the data when absent
#   position_std: 5.0e-5        # m, per axis
#   orientation_std: 8.7e-4     # rad, per axis of the rotation vector
estimation:                     # estimates over whole segments, once they are known
  estimator: iv                 # ls | tls | iv; iv is consistent under orientation noise (docs/estimation.md)
  rank_tolerance: 1.0e-9        # relative, on unscaled singular values
  max_std: 1.0                  # metres; a direction with a larger std is not identifiable
  outlier_threshold: 8          # noise stds; poses this far from the smooth motion through
                                # their neighbours give no rows (0: off; docs/reliability.md)
  circle_fit:                   # fit a circle through the environment points labelled point_label
    point_label: rim
    center_x: hole_center_x
    center_y: hole_center_y
    radius: hole_radius
  refinement:                   # joint refinement of the two-pass estimate over all segments at once
    enabled: true               # false: the two-pass estimate only (docs/estimation.md, "Joint refinement")
    huber_scale: 3.0            # noise stds per sample where the Huber loss turns linear; 0: plain least squares
    max_iterations: 100         # Ceres iterations
    boundary_margin_seconds: 0.1 # left out at each end of a segment that meets another: near a
                                # change of state the contact is uncertain (docs/accuracy.md); 0: none
    misfit_limit: 4.0           # chi2/dof beyond which the contact models do not fit the data (a warning)
    instruments: true           # correct the least squares with the neighbours' rows as instruments
                                # (consistent under weak excitation; docs/accuracy.md)
    exact_conditions: false     # true: refine by the contacts' exact conditions, not their rows
                                # (a real peg's c2 under heading changes; docs/accuracy.md)
    grasp_tilt: false           # true: also estimate the peg axis' tilt from G's z (2 angles, radians)
    environment_tilt: false     # true: also estimate the hole and surface tilt (2 angles) about tilt_pivot
    tilt_pivot: [hole_center_x, hole_center_y, surface_height]  # the point the environment tilt turns about
    tilt_search_deg: 0          # > 0 with a tilt: first search the tilts' start on a grid of +-this (degrees)
    tilt_search_step_deg: 1     # the grid's step (degrees), halved twice about the best cell
