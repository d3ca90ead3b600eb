"""Procedural off-road ground: rolling hills, a steep hill, a paved path, a ditch, ledges, rubble,
a pond, puddles and grass/dirt/mud regions, reproducible from a seed.

The *showcase* features are placed in path coordinates (arc length ``s`` from the drive start,
offset ``n`` to the left) so that the default drive passes them all within its first ~45 m; extra
copies are scattered over the rest of the map. A feature that falls off a small map is skipped.
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim import features as F
from hybridtrav.sim.noise import fractal_field
from hybridtrav.sim.path import PathCurve
from hybridtrav.sim.semantics import raw
from hybridtrav.sim.terrain import Terrain

PATH_HALF_WIDTH = 1.75  # metres of pavement either side of the centre line
LEDGE_STEPS = (0.1, 0.2, 0.3, 0.4, 0.5)


def _base_heights(rng, shape, res):
    hills = fractal_field(rng, shape, 70.0 / res, octaves=3) * 2.2
    bumps = fractal_field(rng, shape, 6.0 / res, octaves=2) * 0.12
    return (hills + bumps).astype(np.float64)


def _region_classes(rng, shape, res):
    cls = np.full(shape, raw("grass"), dtype=np.uint8)
    dirt = fractal_field(rng, shape, 12.0 / res, octaves=3)
    mud = fractal_field(rng, shape, 9.0 / res, octaves=2)
    cls[dirt > 1.1] = raw("dirt")
    cls[mud > 1.6] = raw("mud")
    return cls


def _pave(grid: F.Grid, path: PathCurve, gx, gy, s_concrete: float) -> np.ndarray:
    """Flatten the corridor along the path to a smoothed profile; return the lateral offset field."""
    res = grid.resolution
    xs = np.arange(path.x_min, path.x_max + res / 2, res)
    ys = path.y(xs)
    t = Terrain(grid.heights.astype(np.float32), grid.classes, grid.origin, res)
    profile = t.height(xs, ys)
    k = max(1, int(12.0 / res))
    kernel = np.ones(k) / k
    padded = np.pad(profile, (k, k), mode="edge")
    profile = np.convolve(padded, kernel, mode="same")[k:-k]
    n = path.lateral(gx, gy)
    road = np.interp(gx, xs, profile)
    weight = F.smoothstep((PATH_HALF_WIDTH + 2.5 - np.abs(n)) / 2.5)
    grid.heights += (road - grid.heights) * weight
    paved = np.abs(n) <= PATH_HALF_WIDTH
    x_concrete = path.x_at(s_concrete)
    grid.classes[paved & (gx < x_concrete)] = raw("asphalt")
    grid.classes[paved & (gx >= x_concrete)] = raw("concrete")
    shoulder = (np.abs(n) > PATH_HALF_WIDTH) & (np.abs(n) <= PATH_HALF_WIDTH + 0.6)
    grid.classes[shoulder] = raw("dirt")
    return n


def generate_terrain(rng: np.random.Generator, size: float, resolution: float):
    """Return (Terrain, PathCurve, features) for a square map of side ``size`` centred at the origin.

    ``features`` is a list of dicts ``{"name", "x", "y", ...}`` describing what was stamped where.
    """
    if not size >= 20.0:
        raise ValueError(f"world size must be >= 20 m, got {size}")
    if not 0.02 <= resolution <= 0.5:
        raise ValueError(f"terrain resolution must lie in [0.02, 0.5] m, got {resolution}")
    n_nodes = round(size / resolution) + 1
    half = (n_nodes - 1) * resolution / 2
    origin = (-half, -half)
    shape = (n_nodes, n_nodes)
    grid = F.Grid(
        _base_heights(rng, shape, resolution),
        _region_classes(rng, shape, resolution),
        origin,
        resolution,
    )
    path = PathCurve.random(rng, -half + 1.0, half - 1.0, x_start=-0.1 * size)
    at = path.point
    feats: list[dict] = []

    def note(name, xy, **extra):
        feats.append({"name": name, "x": float(xy[0]), "y": float(xy[1]), **extra})

    # A steep hill right of the path, its steep flank (> 35 deg) facing the path.
    hill = at(38.0, -24.0)
    yaw = path.heading(38.0)
    F.steep_hill(grid, hill[0], hill[1], 6.0, 7.0, 24.0, steep_dir=yaw + np.pi / 2)
    note("steep_hill", hill, height=6.0)
    # Water and puddle sites are levelled before the path so their surroundings are flat.
    pond = at(22.0, 22.0)
    F.flatten(grid, pond[0], pond[1], 9.0, 6.0)
    ys = np.arange(grid.heights.shape[0]) * resolution + origin[1]
    xs = np.arange(grid.heights.shape[1]) * resolution + origin[0]
    gx, gy = np.meshgrid(xs, ys)
    _pave(grid, path, gx, gy, s_concrete=32.0)
    del gx, gy
    F.ditch(
        grid,
        at(5.0, 7.5),
        at(30.0, 7.5),
        width=3.0,
        depth=0.8,
        bottom_class=raw("mud"),
        bank_class=raw("dirt"),
    )
    note("ditch", at(17.5, 7.5), depth=0.8, width=3.0)
    for k, step in enumerate(LEDGE_STEPS):
        c = at(6.0 + 5.0 * k, -9.0)
        F.ledge(grid, c[0], c[1], 3.5, step, path.heading(6.0 + 5.0 * k), raw("dirt"))
        note("ledge", c, step=step)
    for s, n_off, r in ((35.0, 12.0, 4.0), (12.0, -14.0, 3.0)):
        c = at(s, n_off)
        F.rubble(grid, rng, c[0], c[1], r, 0.18, raw("rubble"))
        note("rubble", c, radius=r)
    F.basin(grid, rng, pond[0], pond[1], 6.0, 0.25, raw("water"), bank=3.0)
    note("water", pond, radius=6.0)
    for s, n_off, r in ((10.0, 0.3, 1.3), (28.0, -0.6, 0.9), (19.0, 3.6, 1.0)):
        c = at(s, n_off)
        F.flatten(grid, c[0], c[1], r * 1.3 + 0.5, 1.5)
        F.basin(grid, rng, c[0], c[1], r, 0.04, raw("puddle"), bank=0.8)
        note("puddle", c, radius=r)
    _scatter_extra(grid, rng, path, size, feats)
    terrain = Terrain(grid.heights.astype(np.float32), grid.classes, origin, resolution)
    return terrain, path, feats


def _scatter_extra(grid: F.Grid, rng, path: PathCurve, size: float, feats: list) -> None:
    """More rubble, puddles and ponds away from the showcase, about one of each per 4000 m^2."""
    count = int(size * size / 4000.0)
    half = size / 2 - 5.0
    for _ in range(count):
        x, y = rng.uniform(-half, half, 2)
        if abs(float(path.lateral(x, y))) < 8.0:
            continue
        kind = rng.integers(3)
        if kind == 0:
            F.rubble(grid, rng, x, y, rng.uniform(2.0, 4.0), 0.18, raw("rubble"))
            feats.append({"name": "rubble", "x": float(x), "y": float(y)})
        elif kind == 1:
            r = rng.uniform(0.8, 1.8)
            F.flatten(grid, x, y, r * 1.3 + 0.5, 2.0)
            F.basin(grid, rng, x, y, r, 0.04, raw("puddle"), bank=0.8)
            feats.append({"name": "puddle", "x": float(x), "y": float(y)})
        else:
            r = rng.uniform(3.0, 5.0)
            F.flatten(grid, x, y, r * 1.3 + 1.0, 5.0)
            F.basin(grid, rng, x, y, r, 0.25, raw("water"), bank=3.0)
            feats.append({"name": "water", "x": float(x), "y": float(y)})
