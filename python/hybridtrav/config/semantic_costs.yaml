# Empirical traversability cost per RELLIS-3D class (t_t in the seed paper): 0 = free, 1 = lethal.
# `lethal` is written as 1.0. Classes listed under `no_update` never change a map cell (they say
# nothing about the ground). Values marked "seed" come from the hybrid framework paper; the others
# are our choices, with the reason beside each (see also GANav's traversability groups).
costs:
  grass: 0.1      # seed: the paper's preferred terrain
  water: 1.0      # deep water drowns a UGV; the seed's "water 0.5" is kept for puddles (RELLIS tells them apart)
  puddle: 0.5     # seed ("water 0.5"): shallow, passable but slippery and hides the ground
  bush: 0.8       # seed: pushable vegetation, slow and scratches sensors
  rubble: 1.0     # seed: not traversable
  tree: 1.0       # seed: not traversable
  fence: 1.0      # seed: not traversable
  asphalt: 0.05   # smooth paved surface (GANav "smooth")
  concrete: 0.05  # smooth paved surface (GANav "smooth")
  dirt: 0.1       # firm unpaved ground, like grass (GANav "rough")
  mud: 0.4        # drivable but loses traction (GANav "bumpy/granular")
  log: 1.0        # a fallen trunk is a step the wheels cannot climb (GANav obstacle)
  pole: 1.0       # obstacle
  vehicle: 1.0    # obstacle
  object: 1.0     # unknown object: treat as an obstacle
  building: 1.0   # obstacle
  person: 1.0     # obstacle, and a safety matter
  barrier: 1.0    # obstacle
no_update: [void, sky]
