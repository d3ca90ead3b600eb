"""``generate_world(seed)``: the default procedural off-road world, reproducible from a seed."""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.hazards import add_object_hazards, add_terrain_hazards, check_extra_hazards
from hybridtrav.sim.objects import Primitives
from hybridtrav.sim.placement import place_objects
from hybridtrav.sim.terrain_gen import generate_terrain
from hybridtrav.sim.world import DEFAULT_CLEARANCE_M, World


def generate_world(
    seed: int = 0,
    size: float = 200.0,
    resolution: float = 0.1,
    clearance: float = DEFAULT_CLEARANCE_M,
    extra_hazards: int = 0,
) -> World:
    """Build the world of ``seed``: a ``size`` x ``size`` m map centred at the origin, terrain nodes
    every ``resolution`` m. The same arguments always give the identical world (numpy Generator).
    ``extra_hazards`` > 0 adds logs, people, ponds and rubble beside the drive (sim/hazards.py,
    for training data); 0 is the default world."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    extra = check_extra_hazards(extra_hazards)
    rng = np.random.default_rng(int(seed))
    terrain, path, feats = generate_terrain(rng, float(size), float(resolution))
    hazard_rng = np.random.default_rng([int(seed), 7])
    added: list[dict] = []  # listed after the default features, which keep their order
    terrain = add_terrain_hazards(terrain, path, hazard_rng, extra, added)
    rows = place_objects(terrain, path, rng, feats)
    add_object_hazards(rows, terrain, path, hazard_rng, extra, added)
    feats.extend(added)
    return World(
        terrain=terrain,
        primitives=Primitives.from_rows(rows),
        path=path,
        features=feats,
        clearance=clearance,
        seed=int(seed),
    )
