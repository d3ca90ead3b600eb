"""Obstacles on the generated ground: trees, bushes, a fence, logs, a person and a vehicle.

Every object stands on the true surface: its base is sunk to the lowest ground height under its
footprint so that no gap shows under it on slopes. Showcase objects are placed in path coordinates
next to the default drive; trees and bushes are also scattered in groves over the whole map, never
on the paved corridor or in water.
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.objects import BOX, CYLINDER, ELLIPSOID
from hybridtrav.sim.path import PathCurve
from hybridtrav.sim.semantics import raw
from hybridtrav.sim.terrain import Terrain


def _ground_min(terrain: Terrain, x, y, radius) -> float:
    a = np.linspace(0, 2 * np.pi, 9)
    xs = np.concatenate([[x], x + radius * np.cos(a)])
    ys = np.concatenate([[y], y + radius * np.sin(a)])
    return float(terrain.height(xs, ys).min())


def tree(rows, terrain, rng, x, y) -> None:
    """A trunk (cylinder) with an ellipsoid canopy whose underside is at least 2.2 m up."""
    r = rng.uniform(0.12, 0.3)
    trunk_h = rng.uniform(3.5, 6.5)
    z0 = _ground_min(terrain, x, y, r) - 0.2
    rows.append((CYLINDER, raw("tree"), (x, y, z0 + trunk_h / 2), (r, r, trunk_h / 2), 0.0))
    ca, cb, cc = rng.uniform(1.5, 3.0), rng.uniform(1.5, 3.0), rng.uniform(1.3, 2.2)
    cz = max(z0 + trunk_h, terrain.height(x, y) + 2.2 + cc)
    rows.append((ELLIPSOID, raw("tree"), (x, y, cz), (ca, cb, cc), rng.uniform(0, np.pi)))


def bush(rows, terrain, rng, x, y) -> None:
    """A low ellipsoid, partly sunk into the ground."""
    a, b, c = rng.uniform(0.5, 1.3), rng.uniform(0.5, 1.3), rng.uniform(0.35, 0.8)
    z = _ground_min(terrain, x, y, max(a, b) * 0.7) + 0.55 * c
    rows.append((ELLIPSOID, raw("bush"), (x, y, z), (a, b, c), rng.uniform(0, np.pi)))


def log(rows, terrain, x, y, yaw, length=4.0, radius=0.22) -> None:
    """A fallen trunk: a long ellipsoid lying on the ground."""
    z = _ground_min(terrain, x, y, length / 2) + 0.8 * radius
    rows.append((ELLIPSOID, raw("log"), (x, y, z), (length / 2, radius, radius), yaw))


def person(rows, terrain, x, y) -> None:
    """A standing person: a 1.7 m body ellipsoid and a head."""
    z = _ground_min(terrain, x, y, 0.25)
    rows.append((ELLIPSOID, raw("person"), (x, y, z + 0.78), (0.24, 0.18, 0.78), 0.0))
    rows.append((ELLIPSOID, raw("person"), (x, y, z + 1.62), (0.11, 0.11, 0.13), 0.0))


def vehicle(rows, terrain, x, y, yaw) -> None:
    """A parked car: a 4.4 x 1.8 m body box with a cabin box on top."""
    z = _ground_min(terrain, x, y, 2.2) - 0.05
    rows.append((BOX, raw("vehicle"), (x, y, z + 0.2 + 0.4), (2.2, 0.9, 0.4), yaw))
    c, s = np.cos(yaw), np.sin(yaw)
    rows.append(
        (BOX, raw("vehicle"), (x - 0.3 * c, y - 0.3 * s, z + 1.0 + 0.3), (1.2, 0.8, 0.3), yaw)
    )


def fence(rows, terrain, points: np.ndarray) -> None:
    """Posts (thin cylinders) at each point with two rails (thin boxes) between neighbours."""
    ground = terrain.height(points[:, 0], points[:, 1])
    for (x, y), g in zip(points, ground):
        rows.append((CYLINDER, raw("fence"), (x, y, g + 0.5), (0.06, 0.06, 0.7), 0.0))
    for k in range(len(points) - 1):
        (xa, ya), (xb, yb) = points[k], points[k + 1]
        g = 0.5 * (ground[k] + ground[k + 1])
        length = float(np.hypot(xb - xa, yb - ya))
        yaw = float(np.arctan2(yb - ya, xb - xa))
        for z in (0.5, 1.0):
            rows.append(
                (
                    BOX,
                    raw("fence"),
                    ((xa + xb) / 2, (ya + yb) / 2, g + z),
                    (length / 2, 0.02, 0.05),
                    yaw,
                )
            )


def place_objects(
    terrain: Terrain, path: PathCurve, rng: np.random.Generator, feats: list
) -> list[tuple]:
    """Return primitive rows for the showcase objects and the scattered vegetation."""
    rows: list[tuple] = []
    at, head = path.point, path.heading

    def inside(xy, margin=3.0):
        x0, y0, x1, y1 = terrain.bounds
        return x0 + margin < xy[0] < x1 - margin and y0 + margin < xy[1] < y1 - margin

    showcase = [
        ("person", at(24.0, -3.6), lambda p: person(rows, terrain, *p)),
        ("vehicle", at(43.0, -5.5), lambda p: vehicle(rows, terrain, *p, head(43.0))),
        ("log", at(17.0, -4.2), lambda p: log(rows, terrain, *p, head(17.0))),
        ("log", at(33.0, 4.5), lambda p: log(rows, terrain, *p, head(33.0) + 0.4, 3.0, 0.18)),
    ]
    for s, n in ((8.0, 3.8), (14.0, -4.5), (26.0, 4.2), (31.0, -4.0), (40.0, 3.8)):
        showcase.append(("bush", at(s, n), lambda p: bush(rows, terrain, rng, *p)))
    for s, n in ((3.0, -6.0), (20.0, -6.5), (36.0, 7.0), (46.0, 9.0), (50.0, -8.0)):
        showcase.append(("tree", at(s, n), lambda p: tree(rows, terrain, rng, *p)))
    for name, xy, build in showcase:
        if inside(xy):
            build(xy)
            feats.append({"name": name, "x": float(xy[0]), "y": float(xy[1])})
    posts = np.array([at(s, 10.5) for s in np.arange(2.0, 24.0, 2.5)])
    posts = posts[[inside(p) for p in posts]]
    if len(posts) >= 2:
        fence(rows, terrain, posts)
        feats.append({"name": "fence", "x": float(posts[0, 0]), "y": float(posts[0, 1])})
    _scatter_vegetation(rows, terrain, path, rng, inside)
    return rows


def _scatter_vegetation(rows, terrain: Terrain, path: PathCurve, rng, inside) -> None:
    """Groves of trees and bushes: candidate points kept with a probability that varies smoothly."""
    x0, y0, x1, y1 = terrain.bounds
    area = (x1 - x0) * (y1 - y0)
    blocked = {raw("water"), raw("puddle"), raw("asphalt"), raw("concrete"), raw("rubble")}
    for kind, per_m2 in (("tree", 1 / 220.0), ("bush", 1 / 160.0)):
        count = int(area * per_m2)
        xs, ys = rng.uniform(x0, x1, count), rng.uniform(y0, y1, count)
        grove = np.sin(xs / 23.0 + rng.uniform(0, 6)) * np.sin(ys / 17.0 + rng.uniform(0, 6))
        keep = rng.uniform(size=count) < 0.25 + 0.75 * (grove > 0)
        for x, y in zip(xs[keep], ys[keep]):
            if not inside((x, y)) or abs(float(path.lateral(x, y))) < 6.0:
                continue
            s = float(np.hypot(x - path.point(0.0)[0], y - path.point(0.0)[1]))
            if s < 55.0 and abs(float(path.lateral(x, y))) < 30.0:
                continue  # keep the showcase area readable
            if int(terrain.ground_class(x, y)) in blocked:
                continue
            (tree if kind == "tree" else bush)(rows, terrain, rng, x, y)
