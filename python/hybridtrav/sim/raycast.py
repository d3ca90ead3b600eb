"""First hit of rays with the terrain's bilinear height surface (vectorised numpy).

The tracer keeps a pyramid of *dilated maximum heights*: level ``k`` has square tiles of ``2**k``
cells, each holding the highest node height of its own tile and its eight neighbours. Every point
within ``2**k`` cells (horizontally) of a point in a tile is therefore covered by that tile's value,
so a ray above it can safely advance until it either moves ``2**k`` cells sideways or descends to
that height. Rays climb to coarser levels while they are free, drop to finer ones near the ground,
and at level 0 walk cell by cell: inside one cell the bilinear surface along a ray is a quadratic in
the ray parameter, so the first crossing is solved in closed form (float64). The surface hit is
exactly the bilinear surface of :meth:`Terrain.height`; no sampling step can skip a thin ridge.
"""

from __future__ import annotations

import cv2
import numpy as np

from hybridtrav.sim.terrain import Terrain

_ABOVE_EPS = 1e-4  # metres: a ray this close to a tile maximum counts as touching it
_MAX_ITERATIONS = 200_000  # a guard against a stuck ray (never reached in practice: ~400 are used)


class HeightfieldTracer:
    """Ray caster for one :class:`Terrain`; build once, then call :meth:`trace` many times."""

    def __init__(self, terrain: Terrain, max_tile_m: float = 26.0) -> None:
        self.terrain = terrain
        h = terrain.heights
        self._h = h.ravel()
        self._nx = h.shape[1]
        level = np.maximum(np.maximum(h[:-1, :-1], h[1:, :-1]), np.maximum(h[:-1, 1:], h[1:, 1:]))
        kernel = np.ones((3, 3), np.uint8)
        flats, offsets, widths, tiles = [], [], [], []
        size = 1
        offset = 0
        while True:
            dilated = cv2.dilate(level, kernel, borderType=cv2.BORDER_REPLICATE)
            flats.append(dilated.astype(np.float32).ravel())
            offsets.append(offset)
            widths.append(dilated.shape[1])
            tiles.append(size * terrain.resolution)
            offset += dilated.size
            if size * 2 * terrain.resolution > max_tile_m or min(level.shape) <= 2:
                break
            ly, lx = level.shape
            padded = np.full((ly + ly % 2, lx + lx % 2), -np.inf, dtype=np.float32)
            padded[:ly, :lx] = level
            level = padded.reshape(padded.shape[0] // 2, 2, padded.shape[1] // 2, 2).max(
                axis=(1, 3)
            )
            size *= 2
        self._mip = np.concatenate(flats)
        self._offsets = np.array(offsets, dtype=np.int64)
        self._widths = np.array(widths, dtype=np.int64)
        self._heights_of_level = np.array(
            [len(f) // w for f, w in zip(flats, widths)], dtype=np.int64
        )
        self._tiles = np.array(tiles)
        self.levels = len(tiles)
        self._zmin = float(h.min())
        self._zmax = float(h.max())

    def _surface(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        t = self.terrain
        ny, nx = t.shape
        u = np.clip((x - t.origin[0]) / t.resolution, 0.0, nx - 1.0)
        v = np.clip((y - t.origin[1]) / t.resolution, 0.0, ny - 1.0)
        iu = np.minimum(u.astype(np.int64), nx - 2)
        iv = np.minimum(v.astype(np.int64), ny - 2)
        fu, fv = u - iu, v - iv
        k = iv * nx + iu
        h = self._h
        return (h[k] * (1 - fu) + h[k + 1] * fu) * (1 - fv) + (
            h[k + nx] * (1 - fu) + h[k + nx + 1] * fu
        ) * fv

    def _cell_segment(self, px, py, pz, dx, dy, dz, cap):
        """Exact first crossing of rays with the bilinear patch of the cell they are in.

        From points (px, py, pz) (float64) along (dx, dy, dz), follow the ray to where it leaves the
        current cell (at most ``cap``). Within one cell the surface along the ray is a quadratic in
        the ray parameter, so the first root of ``z - h`` is solved in closed form. Returns
        (tau_hit or inf, tau_exit) relative to the start points.
        """
        t = self.terrain
        ny, nx = t.shape
        res = t.resolution
        u = np.clip((px - t.origin[0]) / res, 0.0, nx - 1.0)
        v = np.clip((py - t.origin[1]) / res, 0.0, ny - 1.0)
        a, b = dx / res, dy / res  # cell units per unit of t
        # On a cell edge, take the cell the ray moves into (else it would leave at once, forever).
        iu = np.clip(np.where(a < 0, np.ceil(u) - 1, np.floor(u)).astype(np.int64), 0, nx - 2)
        iv = np.clip(np.where(b < 0, np.ceil(v) - 1, np.floor(v)).astype(np.int64), 0, ny - 2)
        u0, v0 = u - iu, v - iv
        with np.errstate(divide="ignore", invalid="ignore"):
            tu = np.where(a > 0, (1.0 - u0) / a, np.where(a < 0, -u0 / a, np.inf))
            tv = np.where(b > 0, (1.0 - v0) / b, np.where(b < 0, -v0 / b, np.inf))
        tau_exit = np.minimum(np.minimum(tu, tv), cap)
        k = iv * nx + iu
        h = self._h
        h00, h10, h01, h11 = h[k].astype(np.float64), h[k + 1], h[k + nx], h[k + nx + 1]
        e, f, g = h10 - h00, h01 - h00, h00 - h10 - h01 + h11
        c0 = pz - (h00 + e * u0 + f * v0 + g * u0 * v0)  # F(0) = z - h at the start
        c1 = dz - (e * a + f * b + g * (u0 * b + v0 * a))
        c2 = -g * a * b
        tau = np.full(len(px), np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            lin = np.abs(c2) < 1e-12
            r_lin = np.where(c1 < 0, -c0 / c1, np.inf)
            disc = c1 * c1 - 4.0 * c2 * c0
            sq = np.sqrt(np.maximum(disc, 0.0))
            # Numerically stable roots of c2 t^2 + c1 t + c0.
            q = -0.5 * (c1 + np.copysign(sq, c1))
            r1, r2 = q / c2, c0 / q
            r1 = np.where(np.isfinite(r1) & (r1 >= 0), r1, np.inf)
            r2 = np.where(np.isfinite(r2) & (r2 >= 0), r2, np.inf)
            r_quad = np.where(disc >= 0, np.minimum(r1, r2), np.inf)
            tau = np.where(lin, r_lin, r_quad)
        tau = np.where(c0 <= 0, 0.0, tau)
        tau = np.where(tau <= tau_exit, tau, np.inf)
        return tau, tau_exit

    def _start_level(self, px: np.ndarray, py: np.ndarray, pz: np.ndarray) -> np.ndarray:
        """The coarsest level whose dilated tile maximum lies below each start point (0 if none)."""
        x0, y0 = self.terrain.origin
        level = np.zeros(len(px), dtype=np.int64)
        for k in range(1, self.levels):
            w, hgt = self._widths[k], self._heights_of_level[k]
            tx = np.clip(((px - x0) / self._tiles[k]).astype(np.int64), 0, w - 1)
            ty = np.clip(((py - y0) / self._tiles[k]).astype(np.int64), 0, hgt - 1)
            free = pz > self._mip[self._offsets[k] + ty * w + tx] + _ABOVE_EPS
            level = np.where(free, k, level)
        return level

    def _entry_exit(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray):
        """Clip rays to the box (terrain bounds) x (height range); return (t_start, t_end)."""
        x0, y0, x1, y1 = self.terrain.bounds
        lo = np.array([x0, y0, self._zmin - 1e-3])
        hi = np.array([x1, y1, self._zmax + 1e-3])
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / d
            ta = (lo - o) * inv
            tb = (hi - o) * inv
        tnear = np.where(np.isnan(ta), -np.inf, np.minimum(ta, tb))
        tfar = np.where(np.isnan(tb), np.inf, np.maximum(ta, tb))
        # A zero direction component: the ray is inside that slab for all t or never.
        inside = (o >= lo) & (o <= hi)
        zero = d == 0
        tnear = np.where(zero, np.where(inside, -np.inf, np.inf), tnear)
        tfar = np.where(zero, np.where(inside, np.inf, -np.inf), tfar)
        t_start = np.maximum(tnear.max(axis=1), 0.0)
        t_end = np.minimum(tfar.min(axis=1), t_max)
        return t_start, t_end

    def trace(self, origins: np.ndarray, directions: np.ndarray, t_max, t_min=None) -> np.ndarray:
        """Return the ray parameter t (float64, (N,)) of the first ground hit, ``inf`` for no hit.

        ``origins`` is (3,) or (N, 3), ``directions`` (N, 3) unit vectors, ``t_max`` a scalar or (N,)
        limit on t; ``t_min`` (scalar or (N,)) a start known to be above the ground (the search
        begins there). A ray that starts below the surface hits at its start.
        """
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        n = len(d)
        o = np.broadcast_to(np.asarray(origins, dtype=np.float64), (n, 3))
        tmax = np.broadcast_to(np.asarray(t_max, dtype=np.float64), (n,))
        result = np.full(n, np.inf)
        t0, t1 = self._entry_exit(o, d, tmax)
        if t_min is not None:
            t0 = np.maximum(t0, np.broadcast_to(np.asarray(t_min, dtype=np.float64), (n,)))
        idx = np.nonzero(t0 <= t1)[0]
        ox, oy, oz = o[idx, 0], o[idx, 1], o[idx, 2]
        dx, dy, dz = d[idx, 0], d[idx, 1], d[idx, 2]
        t, tend = t0[idx], t1[idx]
        # Starting under the surface: hit at once.
        under = oz + t * dz <= self._surface(ox + t * dx, oy + t * dy)
        result[idx[under]] = t[under]
        keep = ~under
        idx, ox, oy, oz, dx, dy, dz, t, tend = (
            a[keep] for a in (idx, ox, oy, oz, dx, dy, dz, t, tend)
        )
        f32 = np.float32
        # State rows: ox oy oz dx dy dz tend inv_h inv_down (one array, so compaction is one take).
        st = np.empty((9, len(idx)), dtype=f32)
        st[0], st[1], st[2], st[3], st[4], st[5], st[6] = ox, oy, oz, dx, dy, dz, tend
        st[7] = 1.0 / np.maximum(np.hypot(dx, dy), 1e-12)
        with np.errstate(divide="ignore"):
            st[8] = np.where(dz < 0, -1.0 / np.minimum(dz, -1e-30), np.inf)
        t = t.astype(f32)
        level = self._start_level(ox + t * dx, oy + t * dy, oz + t * dz)
        x0, y0 = f32(self.terrain.origin[0]), f32(self.terrain.origin[1])
        tiles = self._tiles.astype(f32)
        inv_tiles = (1.0 / self._tiles).astype(f32)
        top_level = self.levels - 1
        fine_cap = 4.0 * self.terrain.resolution
        errstate = np.errstate(invalid="ignore", over="ignore")
        errstate.__enter__()
        for _ in range(_MAX_ITERATIONS):
            if not len(idx):
                break
            ox, oy, oz, dx, dy, dz, tend, inv_h, inv_down = st
            px, py, pz = ox + t * dx, oy + t * dy, oz + t * dz
            w = self._widths[level]
            tx = np.minimum(np.maximum(((px - x0) * inv_tiles[level]).astype(np.int64), 0), w - 1)
            ty = np.minimum(
                np.maximum(((py - y0) * inv_tiles[level]).astype(np.int64), 0),
                self._heights_of_level[level] - 1,
            )
            clear = pz - self._mip[self._offsets[level] + ty * w + tx]
            above = clear > _ABOVE_EPS
            dt_side = tiles[level] * inv_h
            dt_down = clear * inv_down
            side_limited = dt_side <= dt_down
            step = np.where(above, np.where(side_limited, dt_side, dt_down), f32(0.0))
            fine = ~above & (level == 0)
            t_new = t + step
            # Climb after a free sideways step, descend after landing on a tile's top or touching it.
            level = np.where(
                above & side_limited, np.minimum(level + 1, top_level), np.maximum(level - 1, 0)
            )
            alive = t_new <= tend
            f_idx = np.nonzero(fine)[0]
            if len(f_idx):
                # Near the ground: walk cell by cell, solving each cell's crossing exactly.
                tf = t[f_idx].astype(np.float64)
                fo = st[:6, f_idx].astype(np.float64)
                tau, tau_exit = self._cell_segment(
                    fo[0] + tf * fo[3],
                    fo[1] + tf * fo[4],
                    fo[2] + tf * fo[5],
                    fo[3],
                    fo[4],
                    fo[5],
                    fine_cap,
                )
                t_hit = tf + tau
                crossed = np.isfinite(tau) & (t_hit <= tend[f_idx])
                t_new[f_idx] = (tf + tau_exit + 1e-6 + 5e-7 * tf).astype(
                    f32
                )  # > 2 float32 ulps: progress
                alive[f_idx] = t_new[f_idx] <= tend[f_idx]
                if crossed.any():
                    hit = f_idx[crossed]
                    result[idx[hit]] = t_hit[crossed]
                    alive[hit] = False
            t = t_new
            keep = np.flatnonzero(alive)
            if len(keep) < len(idx):
                st, t, level, idx = st[:, keep], t[keep], level[keep], idx[keep]
        else:
            errstate.__exit__(None, None, None)
            raise RuntimeError(
                f"ray caster: {len(idx)} rays not finished after {_MAX_ITERATIONS} steps"
            )
        errstate.__exit__(None, None, None)
        return result
