# Small wheeled research robot (Clearpath Jackal-like): about 0.51 m x 0.43 m, small wheels and
# about 6.5 cm of ground clearance (approximate). Our
# planning limits: 20 deg slopes, 6 cm steps (below the clearance), 3 cm roughness.
name: small_wheeled
description: Small wheeled UGV (Jackal-like), 0.51 x 0.43 m
geometric:
  critical_slope: 0.3491      # rad = 20 deg
  critical_roughness: 0.03    # m
  critical_step: 0.06         # m
  weight_slope: 0.4
  weight_roughness: 0.3
  weight_step: 0.3
  plane_fit_radius: 0.2       # m
  step_first_radius: 0.05     # m: clamped to a 3 x 3 window
  step_second_radius: 0.2     # m
  step_critical_cells: 12
  step_count_ratio: 1.0
  min_valid_fraction: 0.5
min_turning_radius: 0.5     # m: skid-steer (Jackal-like), it can also turn on the spot
turn_in_place: true
footprint:
  shape: rectangle
  length: 0.51
  width: 0.43
bellone:
  z_max: 0.06
  reference_height: 0.0
  b_max: 0.03
  min_valid_fraction: 0.5
  zeta_min: 0.0
  theta_max: 0.3491
upd:
  voxel_size: 0.05
  normal_radius: 0.15
  descriptor_radius: 0.25
  orient_to_viewpoint: false
footprint_check:
  unknown_policy: lethal      # a small robot cannot risk a hidden hole
  unknown_cost: 0.5
  max_unknown_fraction: 0.1
  lethal_cost: 1.0
