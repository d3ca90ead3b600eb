"""Slow, independent reference ray casting for the simulator tests (scalar marching, no shared code).

The terrain is sampled with its own bilinear formula; obstacles by point membership tests. A ray
is marched in small fixed steps and the first sample below the ground or inside a volume is the hit.
"""

from __future__ import annotations

import numpy as np


def bilinear(heights: np.ndarray, origin, res: float, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    ny, nx = heights.shape
    u = np.clip((x - origin[0]) / res, 0, nx - 1 - 1e-9)
    v = np.clip((y - origin[1]) / res, 0, ny - 1 - 1e-9)
    i, j = np.floor(u).astype(int), np.floor(v).astype(int)
    a, b = u - i, v - j
    h = heights.astype(np.float64)
    return (
        h[j, i] * (1 - a) * (1 - b)
        + h[j, i + 1] * a * (1 - b)
        + h[j + 1, i] * (1 - a) * b
        + h[j + 1, i + 1] * a * b
    )


def inside_primitives(prims, p: np.ndarray) -> np.ndarray:
    """(S,) index of the first primitive containing each sample point, -1 where none."""
    out = np.full(len(p), -1)
    for j in range(len(prims.kind)):
        c, s = np.cos(prims.yaw[j]), np.sin(prims.yaw[j])
        rel = p - prims.center[j]
        lx = c * rel[:, 0] + s * rel[:, 1]
        ly = -s * rel[:, 0] + c * rel[:, 1]
        lz = rel[:, 2]
        a, b, hz = prims.half[j]
        kind = int(prims.kind[j])
        if kind == 0:  # cylinder
            inside = (lx**2 + ly**2 <= a * a) & (np.abs(lz) <= hz)
        elif kind == 1:  # box
            inside = (np.abs(lx) <= a) & (np.abs(ly) <= b) & (np.abs(lz) <= hz)
        else:  # ellipsoid
            inside = (lx / a) ** 2 + (ly / b) ** 2 + (lz / hz) ** 2 <= 1.0
        out = np.where((out < 0) & inside, j, out)
    return out


def march(world, origin, direction, max_t: float, step: float = 0.005):
    """Return (t, kind, index) of the first hit: kind 'ground' (index -1), 'prim' (its index) or None."""
    t = np.arange(step, max_t, step)
    p = origin[None, :] + t[:, None] * direction[None, :]
    terr = world.terrain
    x0, y0 = terr.origin
    nx_, ny_ = terr.heights.shape[1], terr.heights.shape[0]
    inb = (p[:, 0] >= x0) & (p[:, 0] <= x0 + (nx_ - 1) * terr.resolution)
    inb &= (p[:, 1] >= y0) & (p[:, 1] <= y0 + (ny_ - 1) * terr.resolution)
    below = inb & (
        p[:, 2] <= bilinear(terr.heights, terr.origin, terr.resolution, p[:, 0], p[:, 1])
    )
    prim = (
        inside_primitives(world.primitives, p)
        if len(world.primitives.kind)
        else np.full(len(p), -1)
    )
    hit = below | (prim >= 0)
    if not hit.any():
        return None, None, -1
    k = int(np.argmax(hit))
    if prim[k] >= 0:
        return float(t[k]), "prim", int(prim[k])
    return float(t[k]), "ground", -1


def ground_class_vote(terrain, x: float, y: float) -> int:
    """Scalar bilinear vote: each class sums the weights of its corner nodes; the largest wins."""
    u = (x - terrain.origin[0]) / terrain.resolution
    v = (y - terrain.origin[1]) / terrain.resolution
    i, j = int(np.floor(u)), int(np.floor(v))
    a, b = u - i, v - j
    corners = [
        ((j, i), (1 - a) * (1 - b)),
        ((j, i + 1), a * (1 - b)),
        ((j + 1, i), (1 - a) * b),
        ((j + 1, i + 1), a * b),
    ]
    scores: dict[int, float] = {}
    for (jj, ii), w in corners:
        c = int(terrain.classes[jj, ii])
        scores[c] = scores.get(c, 0.0) + w
    return max(scores, key=lambda c: scores[c])
