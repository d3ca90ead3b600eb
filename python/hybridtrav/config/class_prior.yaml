# Class prior of the risk fusion (semantics/risk.py, docs/risk.md): the probability of each class for a
# cell the camera has not seen, by the slope of its ground (the map's `slope` layer). Ground the LIDAR
# sees as traversable on simulated worlds 1-30: nodes within 20 m of the drive path with no
# obstacle on them and not lethal by step or slope (benchmarks/risk_prior.py). Classes left out: 0.
# 24257284 nodes; lethal classes 1.85% in all. Set your own per site (fusion.prior: <path>);
# each table must sum to 1 (within 1e-3); `by_slope` is optional (then `frequencies` is used everywhere).
# Made by: python benchmarks/risk_prior.py --write.
source: simulated worlds 1-30, traversable ground within 20 m of the path
frequencies:
  grass: 0.69345   # cost 0.1
  dirt: 0.14827   # cost 0.1
  mud: 0.05040   # cost 0.4
  asphalt: 0.04832   # cost 0.05
  concrete: 0.03942   # cost 0.05
  rubble: 0.01062   # cost 1.0
  water: 0.00791   # cost 1.0
  puddle: 0.00161   # cost 0.5
by_slope:  # upper slope edge in degrees (the last bin is open) -> frequencies
  - below_deg: 1.0   # 1115928 nodes, lethal 16.73%
    frequencies: {grass: 0.29988, dirt: 0.17169, asphalt: 0.16694, water: 0.16429, concrete: 0.14376, puddle: 0.02893, mud: 0.02148, rubble: 0.00304}
  - below_deg: 3.0   # 3739540 nodes, lethal 0.76%
    frequencies: {grass: 0.60769, dirt: 0.14910, asphalt: 0.10522, concrete: 0.08365, mud: 0.04495, rubble: 0.00708, puddle: 0.00182, water: 0.00050}
  - below_deg: 10.0   # 15385255 nodes, lethal 1.02%
    frequencies: {grass: 0.72653, dirt: 0.14908, mud: 0.04975, asphalt: 0.03490, concrete: 0.02952, rubble: 0.00987, water: 0.00034}
  - below_deg: 90.0   # 4016561 nodes, lethal 1.92%
    frequencies: {grass: 0.75593, dirt: 0.13788, mud: 0.06601, rubble: 0.01886, asphalt: 0.01383, concrete: 0.00717, water: 0.00032}
