# SemanticProjector defaults (see docs/projection.md).
elevation_layer: elevation   # map layer with the cell heights (map frame, metres)
min_depth: 0.3               # m: cells nearer the image plane are skipped
occlusion: true              # z-buffer test; false reproduces the seed paper (no occlusion handling)
depth_margin: 0.1            # m: absolute slack of the occlusion test
min_grazing_sine: 0.05       # floor of sin(view ray vs ground) when sizing the per-cell slack
evidence_decay: 0.9          # per-observation decay of class evidence (1 = plain counts)
