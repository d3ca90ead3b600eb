# Intel RealSense D435 (active stereo) in the structured-light form a + b (d - c)^2 fitted by
# ANYbotics/elevation_mapping (config/sensor_processors/realsense_d435; see
# ../shared/research/anchors_gridmap.md, section 1.3): a 0.000611, b 0.003587, c 0.3515, lateral
# 0.01576. A disparity-based alternative is `type: stereo` with focal_length_px ~ 640 / (2 tan(87/2 deg))
# at 640 px width, baseline 0.050 m and the sub-pixel disparity noise of your unit.
# Suggested preprocessing: min_range 0.2, max_range 3.25 (the same config's depth cut-offs).
type: structured_light
normal_a: 0.000611
normal_b: 0.003587
normal_c: 0.3515
lateral_factor: 0.01576
