# hybridtrav pipeline defaults. Every value here can be changed in a user file (`hybridtrav run
# --config my.yaml`) or by an environment variable HYBRIDTRAV_<SECTION>__<FIELD>=value.
robot: warthog            # geometry preset from config/robots/<name>.yaml (critical values, footprint)
mapper:                   # ElevationMapper settings on top of config/mapper.yaml
  preprocessing:
    max_height: 0.45      # m above the LIDAR: a 1.5 m tall robot with its LIDAR at 1.05 m drives under
                          # anything higher (tree canopies), so it must not become a wall in the 2.5D map
geometry: {}              # overrides on top of the robot preset
projection: {}            # SemanticProjector settings; empty = config/projection/default.yaml
semantic_costs: null      # per-class cost YAML; null = config/semantic_costs.yaml
segmentation:
  kind: torchscript       # torchscript (a model from `hybridtrav export-model`), oracle (label images), none
  model: null             # null = the demo model shipped in the package
  mask_size: [640, 400]   # the network's output size; the camera is scaled to it
  device: cpu
  ahead: true             # replay: segment frame i+1 in a thread while frame i is mapped (same maps)
fusion:                   # t_f = alpha t_t + beta t_g (normalised), lethal where either is lethal
  alpha: 0.5
  beta: 0.5
  one_known: use_known    # where only one cost is known: use it (use_known) or leave unknown
  mode: eq5               # eq5: fused_cost only; risk: also traversable_probability, expected_cost, risk_cost
  cvar_alpha: 0.9         # risk_cost = mean of the worst (1 - cvar_alpha) of a cell's cost distribution
  prior: null             # class prior YAML for cells the camera has not seen; null = config/class_prior.yaml
  prior_strength: 1.0     # pseudo-observations the prior is worth against the decayed class counts
planner:                  # the footprint lattice planner (docs/planning.md)
  footprint_length: null  # m, body x; null = the robot preset's footprint (warthog 1.52, small_wheeled 0.51)
  footprint_width: null   # m, body y; null = from the robot preset (warthog 1.38, small_wheeled 0.43)
  min_turning_radius: null  # m; null = the robot preset's (warthog 1.0, small_wheeled 0.5)
  in_place_rotation: null # turn on the spot (skid-steer); null = the robot preset's turn_in_place
  cost_weight: 10.0       # step cost = distance * (1 + cost_weight * mean cost under the footprint)
  unknown: cost           # unknown cells: lethal, cost (unknown_cost) or ignore (left out of the mean)
  unknown_cost: 0.5
  max_unknown_fraction: 1.0  # a pose seeing more unknown ground than this is blocked; 1.0: unseen ground is
                             # planned through at unknown_cost (docs/planning.md, "Unseen ground")
  lethal_cost: 1.0
  yaw_bins: 16            # headings of the lattice, a multiple of 8
  step_length: 0.5        # m, nominal length of a motion primitive
  reverse: false          # also drive backwards (cost x reverse_penalty)
  reverse_penalty: 2.0
  rotation_cost: 1.0      # m of travel equivalent to one radian turned on the spot
  heuristic_weight: 1.5   # weighted A*: <= 1.5x the optimum (2-4 % in practice), 10-2000x fewer expansions
  max_expansions: 200000  # search budget (expanded states)
  goal_tolerance: 0.3     # m: a pose this close to the goal reaches it
  goal_relocation: null   # m: a goal blocked within goal_tolerance moves to a reachable pose this close;
                          # null = the footprint's circumscribed radius (warthog 1.03 m), 0 = never
  cost_layer: fused_cost    # the layer planned on; risk_cost with fusion.mode risk
outputs:
  nav2_mode: trinary      # nav2 map_server image mode: trinary or scale
  occupied_thresh: 0.65
  free_thresh: 0.196
  bags: [ros1, ros2]      # cost-map bags to write
  bag_every: 100          # every n-th frame's map goes into the bags (and the last frame's): 10 s at 10 Hz
  bag_compression: true   # LZ4 chunks (ROS 1), zstd messages (ROS 2): about 3x smaller
  bag_layers: [elevation, geometric_cost, semantic_cost, fused_cost]  # grid_map_msgs/GridMap layers
  pictures: false         # frames/NNNNNN.png; `run --pictures-every N` turns them on (demo: every frame)
  pictures_every: 1       # with pictures: every n-th frame
  animation: true         # drive.mp4 at the data's real rate, encoded as it goes (needs imageio-ffmpeg)
  animation_every: 5      # draw every n-th frame for the video (2 pictures/s at 10 Hz, each held until the next)
  video_fps: 2.0          # the video's frame rate: 10 Hz data / animation_every, so each picture is encoded once
  video_style: fast       # video pictures drawn with arrays (~10 ms, io/video_frame.py) or figure (matplotlib, ~0.4 s)
  render_when_busy: drop  # render queue full: drop that frame's picture (the run never waits) or wait
  render_queue: 4         # frames waiting to be drawn at most (memory stays flat)
  render_worker: process  # process (its own core) or thread
  rerun: false            # .rrd recording (needs the rerun extra)
live:
  generation_period: 0.2  # s between traversability-map generations (timer)
  cloud_queue: 2          # clouds waiting for the mapper; the oldest is dropped beyond this
  image_queue: 2
global_map:               # the whole drive in tiles (mapping/global_map.py, docs/global_map.md)
  enabled: true
  tile_size_cells: 128
  max_ram_mib: 256        # tiles beyond this are spilled to disk
  spill_dir: null         # null = the system temporary folder
  layers: [elevation, fused_cost]  # add geometric_cost, semantic_cost, ... to keep them too (256 KiB/tile each)
  absorb_every: 1         # absorb the generated window every n-th frame (cells leave it only on moves)
  save_tiles: true        # global_map/ tile set at the end of the run
  save_npz: true          # whole_drive.npz (every kept layer over the known box) and whole_drive.yaml (nav2)
  npz_max_cells: 25000000  # a larger known area gets the tile set only (the npz needs all its cells in RAM)
