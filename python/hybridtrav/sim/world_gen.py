"""``generate_world(seed)``: the default procedural off-road world, reproducible from a seed."""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.objects import Primitives
from hybridtrav.sim.placement import place_objects
from hybridtrav.sim.terrain_gen import generate_terrain
from hybridtrav.sim.world import DEFAULT_CLEARANCE_M, World


def generate_world(
    seed: int = 0,
    size: float = 200.0,
    resolution: float = 0.1,
    clearance: float = DEFAULT_CLEARANCE_M,
) -> World:
    """Build the world of ``seed``: a ``size`` x ``size`` m map centred at the origin, terrain nodes
    every ``resolution`` m. The same arguments always give the identical world (numpy Generator)."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    rng = np.random.default_rng(int(seed))
    terrain, path, feats = generate_terrain(rng, float(size), float(resolution))
    rows = place_objects(terrain, path, rng, feats)
    return World(
        terrain=terrain,
        primitives=Primitives.from_rows(rows),
        path=path,
        features=feats,
        clearance=clearance,
        seed=int(seed),
    )
