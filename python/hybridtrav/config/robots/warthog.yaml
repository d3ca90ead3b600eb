# Warthog-like off-road UGV: the seed paper's platform (Clearpath Warthog, skid-steer, 6 wheels).
# Footprint 1.52 m x 1.38 m. The critical values below are engineering choices for planning,
# not manufacturer ratings:
#   critical_slope 30 deg: a conservative limit for a skid-steer vehicle on loose, wet off-road
#     ground (traction and side-slip degrade well before the rollover angle of a wide, low body);
#   critical_step 0.20 m: roughly a third of its large (~0.6 m) wheels and below its ground
#     clearance (~0.25 m), so a step this high can be climbed slowly;
#   critical_roughness 0.10 m: std of the ground about the local plane that shakes the body and
#     the sensors hard at speed; twice the legged-robot value of traversability_estimation.
# Radii scale with the robot: the plane is fitted over about a third of its width, UPD looks at
# half its length (Bellone fixes d_m from the robot size).
name: warthog
description: Warthog-like off-road UGV, 1.52 x 1.38 m, skid-steer
geometric:
  critical_slope: 0.5236      # rad = 30 deg
  critical_roughness: 0.10    # m
  critical_step: 0.20         # m
  weight_slope: 0.4
  weight_roughness: 0.3
  weight_step: 0.3
  plane_fit_radius: 0.5       # m
  step_first_radius: 0.1      # m: a 3 x 3 window at 0.1 m
  step_second_radius: 0.4     # m: 7 x 7 at 0.1 m
  step_critical_cells: 1      # every step over h_crit counts, however few cells see it (docs/lethal.md):
                              # a partly seen ledge edge is as lethal as a long one, and a 0.2 m spike
                              # is beyond the LIDAR's noise (2 cm); 12 had the same verdicts only by a
                              # float-rounding accident (0.2f > 0.2) fixed in geometric_cost
  step_count_ratio: 1.0       # count cells whose first-window step exceeds h_crit (as traversability_estimation)
  min_valid_fraction: 0.5
min_turning_radius: 1.0     # m: skid-steer, it can also turn on the spot; the arcs the lattice planner drives
turn_in_place: true
footprint:
  shape: rectangle
  length: 1.52
  width: 1.38
bellone:
  z_max: 0.25                 # m: elevation above the reference that the body clears
  reference_height: 0.0
  b_max: 0.10                 # m: roughness index (std under the footprint) at which T = 0
  min_valid_fraction: 0.5
  zeta_min: 0.0               # T = zeta exactly
  theta_max: 0.5236           # rad: as critical_slope
upd:
  voxel_size: 0.1
  normal_radius: 0.3
  descriptor_radius: 0.76
  orient_to_viewpoint: false  # map-frame clouds: normals towards +z
footprint_check:
  unknown_policy: ignore
  unknown_cost: 0.5
  max_unknown_fraction: 0.3
  lethal_cost: 1.0
