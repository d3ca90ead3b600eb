"""Obstacle volumes as simple primitives: vertical cylinders, yawed boxes and yawed ellipsoids.

All primitives of a world live in one :class:`Primitives` table (struct of arrays) so that ray
intersection and footprint rasterisation are vectorised over primitives. Each row has a kind, a
RELLIS-3D raw class id, a centre (x, y, z), half sizes (a, b, c) along its local x, y, z axes and a
yaw about the vertical. For a cylinder ``a`` is the radius and ``c`` the half height (``b`` unused).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CYLINDER, BOX, ELLIPSOID = 0, 1, 2
KIND_NAMES = {CYLINDER: "cylinder", BOX: "box", ELLIPSOID: "ellipsoid"}


@dataclass(frozen=True)
class Primitives:
    """Struct of arrays: kind (M,) int8, class_id (M,) uint8, center (M, 3), half (M, 3), yaw (M,)."""

    kind: np.ndarray
    class_id: np.ndarray
    center: np.ndarray
    half: np.ndarray
    yaw: np.ndarray

    @staticmethod
    def empty() -> Primitives:
        """A table with no primitives."""
        return Primitives(
            np.zeros(0, np.int8),
            np.zeros(0, np.uint8),
            np.zeros((0, 3)),
            np.zeros((0, 3)),
            np.zeros(0),
        )

    @staticmethod
    def from_rows(rows: list[tuple]) -> Primitives:
        """Build from rows ``(kind, class_id, (cx, cy, cz), (a, b, c), yaw)``; half sizes must be > 0."""
        if not rows:
            return Primitives.empty()
        kind = np.array([r[0] for r in rows], dtype=np.int8)
        bad = set(kind.tolist()) - set(KIND_NAMES)
        if bad:
            raise ValueError(f"unknown primitive kinds {sorted(bad)}; expected {KIND_NAMES}")
        half = np.array([r[3] for r in rows], dtype=np.float64).reshape(-1, 3)
        half[kind == CYLINDER, 1] = half[kind == CYLINDER, 0]
        if np.any(half <= 0):
            raise ValueError("primitive half sizes must all be > 0")
        return Primitives(
            kind=kind,
            class_id=np.array([r[1] for r in rows], dtype=np.uint8),
            center=np.array([r[2] for r in rows], dtype=np.float64).reshape(-1, 3),
            half=half,
            yaw=np.array([r[4] for r in rows], dtype=np.float64),
        )

    def __len__(self) -> int:
        return len(self.kind)

    def bounding_radius(self) -> np.ndarray:
        """Radius (M,) of a sphere about each centre that contains the primitive (tight for
        ellipsoids: their longest semi-axis; boxes and cylinders: their corners)."""
        corner = np.linalg.norm(self.half, axis=1)
        return np.where(self.kind == ELLIPSOID, self.half.max(axis=1), corner)

    def subset(self, mask: np.ndarray) -> Primitives:
        """The rows selected by a boolean or index array."""
        return Primitives(
            self.kind[mask], self.class_id[mask], self.center[mask], self.half[mask], self.yaw[mask]
        )

    def z_range(self) -> tuple[np.ndarray, np.ndarray]:
        """Lowest and highest z (M,) of each primitive."""
        return self.center[:, 2] - self.half[:, 2], self.center[:, 2] + self.half[:, 2]


def _to_local(prims: Primitives, j: np.ndarray, o: np.ndarray, d: np.ndarray):
    """Rotate ray origins/directions into each primitive's local frame (centre at 0, yaw removed)."""
    c, s = np.cos(prims.yaw[j]), np.sin(prims.yaw[j])
    rel = o - prims.center[j]
    lo = np.stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1], rel[:, 2]], 1)
    ld = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1], d[:, 2]], 1)
    return lo, ld


def _from_local_normal(prims: Primitives, j: np.ndarray, n: np.ndarray) -> np.ndarray:
    c, s = np.cos(prims.yaw[j]), np.sin(prims.yaw[j])
    out = np.stack([c * n[:, 0] - s * n[:, 1], s * n[:, 0] + c * n[:, 1], n[:, 2]], 1)
    return out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)


def intersect_pairs(
    prims: Primitives, j: np.ndarray, o: np.ndarray, d: np.ndarray, with_normals: bool = True
):
    """Exact entry of rays ``(o, d)`` (K, 3) into primitives ``j`` (K,): return (t, normal).

    ``t`` is ``inf`` where the ray misses or the entry lies behind the origin (a ray starting inside
    a volume hits it at t = 0). Normals are unit outward normals in the world frame (``None``
    when ``with_normals`` is false, which saves work when only the nearest hit will be kept).
    """
    k = len(j)
    t = np.full(k, np.inf)
    normal = np.zeros((k, 3)) if with_normals else None
    lo, ld = _to_local(prims, j, o, d)
    half = prims.half[j]
    kind = prims.kind[j]
    with np.errstate(divide="ignore", invalid="ignore"):
        # Boxes: slab method.
        m = kind == BOX
        if m.any():
            inv = 1.0 / ld[m]
            ta = (-half[m] - lo[m]) * inv
            tb = (half[m] - lo[m]) * inv
            tn = np.where(np.isnan(ta), -np.inf, np.minimum(ta, tb))
            tf = np.where(np.isnan(tb), np.inf, np.maximum(ta, tb))
            tnear = np.maximum(np.maximum(tn[:, 0], tn[:, 1]), tn[:, 2])
            tfar = np.minimum(np.minimum(tf[:, 0], tf[:, 1]), tf[:, 2])
            axis = tn.argmax(1)
            ok = (tnear <= tfar) & (tfar >= 0)
            t[m] = np.where(ok, np.maximum(tnear, 0.0), np.inf)
            if with_normals:
                nl = np.zeros((m.sum(), 3))
                rows = np.arange(len(axis))
                nl[rows, axis] = -np.sign(ld[m][rows, axis])
                normal[m] = nl
        # Ellipsoids: scale to a unit sphere.
        m = kind == ELLIPSOID
        if m.any():
            so, sd = lo[m] / half[m], ld[m] / half[m]
            a = np.einsum("ij,ij->i", sd, sd)
            b = np.einsum("ij,ij->i", so, sd)
            cc = np.einsum("ij,ij->i", so, so) - 1.0
            disc = b * b - a * cc
            root = np.sqrt(np.maximum(disc, 0.0))
            t1, t2 = (-b - root) / a, (-b + root) / a
            tt = np.where(disc < 0, np.inf, np.where(t1 >= 0, t1, np.where(t2 >= 0, 0.0, np.inf)))
            t[m] = tt
            if with_normals:
                p = so + np.where(np.isfinite(tt), tt, 0.0)[:, None] * sd
                normal[m] = p / half[m]
        # Vertical cylinders: side wall plus the top and bottom discs.
        m = kind == CYLINDER
        if m.any():
            r, hz = half[m, 0], half[m, 2]
            po, pd = lo[m], ld[m]
            a = pd[:, 0] ** 2 + pd[:, 1] ** 2
            b = po[:, 0] * pd[:, 0] + po[:, 1] * pd[:, 1]
            cc = po[:, 0] ** 2 + po[:, 1] ** 2 - r * r
            disc = b * b - a * cc
            root = np.sqrt(np.maximum(disc, 0.0))
            ts = (-b - root) / a
            zs = po[:, 2] + ts * pd[:, 2]
            side = (disc >= 0) & (a > 0) & (ts >= 0) & (np.abs(zs) <= hz)
            t_side = np.where(side, ts, np.inf)
            t_cap = np.full(len(r), np.inf)
            for sign in (1.0, -1.0):
                tc = (sign * hz - po[:, 2]) / pd[:, 2]
                pc = po[:, :2] + tc[:, None] * pd[:, :2]
                ok = (tc >= 0) & (pc[:, 0] ** 2 + pc[:, 1] ** 2 <= r * r) & (sign * pd[:, 2] < 0)
                t_cap = np.where(ok & (tc < t_cap), tc, t_cap)
            inside = (cc <= 0) & (np.abs(po[:, 2]) <= hz)
            tt = np.where(inside, 0.0, np.minimum(t_side, t_cap))
            t[m] = tt
            if with_normals:
                p = po + np.where(np.isfinite(tt), tt, 0.0)[:, None] * pd
                nl = np.stack([p[:, 0], p[:, 1], np.zeros(len(r))], 1)
                capn = np.stack([np.zeros(len(r)), np.zeros(len(r)), np.sign(p[:, 2])], 1)
                normal[m] = np.where((t_cap < t_side)[:, None], capn, nl)
    if not with_normals:
        return t, None
    return t, _from_local_normal(prims, j, normal)


def column_extent(prims: Primitives, x: np.ndarray, y: np.ndarray, j: np.ndarray):
    """Vertical extent (z_low, z_high) of primitives ``j`` above points (x, y) (K,); NaN where empty."""
    c, s = np.cos(prims.yaw[j]), np.sin(prims.yaw[j])
    rx, ry = x - prims.center[j, 0], y - prims.center[j, 1]
    lx, ly = c * rx + s * ry, -s * rx + c * ry
    a, b, hz = prims.half[j, 0], prims.half[j, 1], prims.half[j, 2]
    kind = prims.kind[j]
    cz = prims.center[j, 2]
    q = (lx / a) ** 2 + (ly / b) ** 2
    inside_box = (np.abs(lx) <= a) & (np.abs(ly) <= b)
    half_h = np.where(kind == ELLIPSOID, hz * np.sqrt(np.clip(1.0 - q, 0.0, None)), hz)
    inside = np.where(kind == BOX, inside_box, q <= 1.0)
    lo = np.where(inside, cz - half_h, np.nan)
    hi = np.where(inside, cz + half_h, np.nan)
    return lo, hi
