"""Recompute config/class_prior.yaml: class frequencies of the simulator's training worlds (seeds 1, 2).

Counts the ground-truth class raster (World.class_raster) of every node within 20 m of the drive path
and prints the frequencies of the classes with a cost (paste them under `frequencies:`). About 10 s.
    PYTHONPATH=python python benchmarks/risk_prior.py
"""

from __future__ import annotations

import cv2
import numpy as np

from hybridtrav.semantics import ontology
from hybridtrav.semantics.costs import default_cost_table
from hybridtrav.sim.world_gen import generate_world

SEEDS = (1, 2)
RADIUS_M = 20.0


def near_path_counts(seed: int) -> np.ndarray:
    world = generate_world(seed)
    classes = world.class_raster()
    terrain = world.terrain
    s0, s1 = world.path.s_range()
    xy = np.array([world.path.point(s) for s in np.linspace(s0, s1, 400)])[:, :2]
    pixels = ((xy - np.asarray(terrain.origin)) / terrain.resolution).astype(np.int32)
    near = np.zeros(classes.shape, np.uint8)
    cv2.polylines(near, [pixels.reshape(-1, 1, 2)], False, 1, thickness=int(2 * RADIUS_M / terrain.resolution))
    return np.bincount(classes[near > 0].ravel(), minlength=256)


def main() -> None:
    counts = sum(near_path_counts(seed) for seed in SEEDS)
    table = default_cost_table()
    costed = {ontology.by_raw_id(i).name: int(n) for i, n in enumerate(counts) if n and ontology.by_raw_id(i).name in table.costs}
    total = sum(costed.values())
    for name, n in sorted(costed.items(), key=lambda kv: -kv[1]):
        print(f"  {name}: {n / total:.5f}   # cost {table.costs[name]}")
    print(f"# {total} nodes")


if __name__ == "__main__":
    main()
