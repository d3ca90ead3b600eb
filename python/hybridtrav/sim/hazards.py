"""Extra hazards beside the drive, for training data: logs, people, ponds and rubble the camera sees.

The default world has two logs, one person and one pond, always at the same place along the path
(``placement.py``, ``terrain_gen.py``); the shipped network saw about 0.1 % log and 0.03 % water
pixels in its training images and never learnt either. ``extra_hazards = n`` adds, along the first
``S_MAX`` metres of the path and within the camera's view of it (off the pavement), ``n`` logs of
random length, radius and heading, ``n // 3`` people and ``n // 4`` ponds and rubble patches each.

They are drawn from their own Generator (``[seed, 7]``), so a world without extra hazards is the
same as before bit for bit; a world with them keeps the showcase features where they were (scattered
trees and bushes may differ where a pond now lies: placement skips water).
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim import features as F
from hybridtrav.sim.path import PathCurve
from hybridtrav.sim.placement import log, person
from hybridtrav.sim.semantics import raw
from hybridtrav.sim.terrain import Terrain

S_MIN, S_MAX = 3.0, 60.0  # metres along the path: what 25 frames at up to 12 m/s look at
PAVEMENT_CLEAR = 2.4  # metres from the centre line: the pavement's half width plus a margin
MAX_EXTRA_HAZARDS = 40


def check_extra_hazards(n) -> int:
    """``n`` as an int in [0, MAX_EXTRA_HAZARDS]; ValueError naming the problem otherwise."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"extra_hazards must be an integer, got {n!r}")
    if not 0 <= int(n) <= MAX_EXTRA_HAZARDS:
        raise ValueError(f"extra_hazards must lie in [0, {MAX_EXTRA_HAZARDS}], got {n}")
    return int(n)


def _beside_path(rng, path: PathCurve, near: float, far: float) -> np.ndarray:
    """A point at a random arc length, ``near``..``far`` metres left or right of the centre line."""
    s = rng.uniform(S_MIN, S_MAX)
    n = rng.uniform(near, far) * rng.choice((-1.0, 1.0))
    return np.asarray(path.point(s, n), dtype=np.float64)


def add_terrain_hazards(terrain: Terrain, path: PathCurve, rng, n: int, feats: list) -> Terrain:
    """Return ``terrain`` with ``n // 4`` ponds and ``n // 4`` rubble patches stamped beside the path."""
    if n // 4 == 0:
        return terrain
    grid = F.Grid(terrain.heights.astype(np.float64), terrain.classes.copy(), terrain.origin,
                  terrain.resolution)
    for _ in range(n // 4):
        r = rng.uniform(1.2, 3.0)
        x, y = _beside_path(rng, path, PAVEMENT_CLEAR + r + 1.0, PAVEMENT_CLEAR + r + 6.0)
        F.flatten(grid, x, y, r * 1.3 + 0.5, 2.0)
        F.basin(grid, rng, x, y, r, 0.25, raw("water"), bank=1.5)
        feats.append({"name": "water", "x": float(x), "y": float(y), "radius": float(r)})
    for _ in range(n // 4):
        r = rng.uniform(1.0, 2.5)
        x, y = _beside_path(rng, path, PAVEMENT_CLEAR + r, PAVEMENT_CLEAR + r + 6.0)
        F.rubble(grid, rng, x, y, r, 0.18, raw("rubble"))
        feats.append({"name": "rubble", "x": float(x), "y": float(y), "radius": float(r)})
    return Terrain(grid.heights.astype(np.float32), grid.classes, terrain.origin, terrain.resolution)


def add_object_hazards(rows: list, terrain: Terrain, path: PathCurve, rng, n: int, feats: list) -> None:
    """Append ``n`` logs and ``n // 3`` people beside the path to the primitive ``rows``."""
    for _ in range(n):
        length, radius = rng.uniform(1.5, 5.0), rng.uniform(0.12, 0.3)
        x, y = _beside_path(rng, path, PAVEMENT_CLEAR + 0.5, PAVEMENT_CLEAR + 9.0)
        log(rows, terrain, x, y, rng.uniform(0.0, np.pi), length, radius)
        feats.append({"name": "log", "x": float(x), "y": float(y)})
    for _ in range(n // 3):
        x, y = _beside_path(rng, path, PAVEMENT_CLEAR + 0.5, PAVEMENT_CLEAR + 8.0)
        person(rows, terrain, x, y)
        feats.append({"name": "person", "x": float(x), "y": float(y)})
