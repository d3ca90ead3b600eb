# Empirical traversability cost per RELLIS-3D class (t_t in the seed paper): 0 = free, 1 = lethal.
# `lethal` is written as 1.0. Classes listed under `no_update` never change a map cell (they say
# nothing about the ground). Values marked "seed" come from the hybrid framework paper; the others
# are our choices, with the reason beside each (GANav's traversability groups and the notes in
# shared/research/erfnet_rellis.md section 4). Loaded and validated by hybridtrav.semantics.costs:
# every class of the ontology must appear exactly once, under `costs` or under `no_update`.
costs:
  grass: 0.1      # seed: the paper's preferred terrain (GANav "rough")
  water: 1.0      # deep water drowns a UGV; the seed's "water 0.5" is kept for puddles (RELLIS tells them apart; GANav forbidden)
  puddle: 0.5     # seed ("water 0.5"): shallow, passable but slippery and hides the ground (GANav says forbidden; we keep the seed)
  bush: 0.8       # seed: pushable vegetation, slow and scratches sensors (GANav RELLIS: forbidden; the seed keeps it passable at a price)
  rubble: 1.0     # seed: not traversable (GANav calls it "bumpy" but navigable; the seed's robot cannot climb it)
  tree: 1.0       # seed: not traversable
  fence: 1.0      # seed: not traversable
  asphalt: 0.05   # smooth paved surface (GANav "smooth"); not 0 so that planners still prefer shorter paths
  concrete: 0.05  # smooth paved surface (GANav "smooth")
  dirt: 0.1       # firm unpaved ground, like grass (GANav "rough"); a benchmark-trained net never predicts it
  mud: 0.4        # drivable but loses traction and ruts (GANav "bumpy/granular"; AnyTraverse: traversable)
  log: 1.0        # a fallen trunk is a step the wheels cannot climb (GANav obstacle); the geometric cost sees it too
  pole: 1.0       # obstacle (GANav obstacle)
  vehicle: 1.0    # obstacle, and it may move
  object: 1.0     # unidentified object: treat as an obstacle
  building: 1.0   # obstacle
  person: 1.0     # obstacle, and a safety matter
  barrier: 1.0    # obstacle, placed to stop traffic
no_update: [void, sky]  # void: unlabelled/unknown; sky: ground cells projected onto sky mean a calibration or timing error
