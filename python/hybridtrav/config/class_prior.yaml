# Class prior of the risk fusion (semantics/risk.py, docs/risk.md): the probability of each class for a
# cell the camera has not seen. Default = class frequencies of the simulator's training worlds (seeds 1 and
# 2, the worlds the shipped ERFNet was trained on), from the ground-truth class raster (World.class_raster:
# an obstacle in the robot's height band, else the ground class) of every node within 20 m of the drive
# path (what a 40 m map around the robot covers): 1640562 nodes. Classes left out have frequency 0.
# Set your own per site (fusion.prior: <path>); the frequencies must sum to 1 (within 1e-3).
# Made by: python benchmarks/risk_prior.py (see docs/risk.md).
source: simulator training worlds, seeds 1 and 2, nodes within 20 m of the path
frequencies:
  grass: 0.70615   # cost 0.1
  dirt: 0.11245   # cost 0.1
  mud: 0.06558   # cost 0.4
  asphalt: 0.04762   # cost 0.05
  concrete: 0.03881   # cost 0.05
  rubble: 0.01191   # cost 1.0
  water: 0.00856   # cost 1.0
  bush: 0.00544   # cost 0.8
  puddle: 0.00132   # cost 0.5
  vehicle: 0.00104   # cost 1.0
  fence: 0.00038   # cost 1.0
  tree: 0.00037   # cost 1.0
  log: 0.00034   # cost 1.0
  person: 0.00003   # cost 1.0
