# hybridtrav elevation mapper: defaults (the same numbers as the C++ MapperConfig and the pydantic
# model in hybridtrav/mapping/elevation_mapper.py; docs/elevation_mapping.md explains each).
length_x: 40.0          # m
length_y: 40.0          # m
resolution: 0.1         # m per cell
sensor: ouster_os1_64   # a preset from config/sensors/, or a mapping {type: laser, range_sigma: ...}
preprocessing:
  min_range: 0.5        # m; closer returns hit the robot
  max_range: 60.0       # m
  min_height: -1.0e9    # m, relative to the sensor origin's height in the map frame
  max_height: 1.0e9     # m, e.g. 1.0 to drop tree canopy more than 1 m above the sensor
  voxel_size: 0.0       # m; > 0 downsamples each scan with PCL VoxelGrid first
  drop_nonfinite: true  # NaN/inf rows (lidar no-returns) are dropped and counted; false: refused
fusion:
  slope_prior: 0.1      # typical terrain slope; turns horizontal point noise into height variance
  min_variance: 1.0e-6  # m^2; floor of point and cell variances (no NaN holes with a perfect sensor)
  max_variance: 1.0e4   # m^2; cap (cells are never deleted by variance growth)
  mahalanobis_threshold: 2.5
  multi_height_noise: 1.0e-4  # m^2; least inflation per disagreeing scan
  multi_height_scans: 3       # a cell that keeps disagreeing adopts the new height after this many scans
  min_horizontal_variance: -1.0  # m^2; < 0 means (resolution / 2)^2
  max_horizontal_variance: 0.5   # m^2
motion:
  covariance_scale: 1.0 # multiplies every pose covariance handed in
cleanup:
  enabled: true
  ray_stride: 16        # one ray per 16 accepted points, every scan
  sigma_factor: 3.0     # the stored surface's lower edge: elevation - 3 sigma
  height_margin: 0.05   # m; a ray must pass this far below that edge to clear the cell
  end_margin_cells: 1.0 # the last cell before a ray's end is not checked
  block_cells: 8        # coarse block size of the first pass along each ray
bounds:
  sigma_factor: 2.0     # lower/upper bound = min/max of h -/+ 2 sigma over the neighbourhood
  max_radius_cells: 2
