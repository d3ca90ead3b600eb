"""First hit of rays with the terrain's bilinear height surface (vectorised numpy).

The tracer keeps a pyramid of *dilated maximum heights*: level ``k`` has square tiles of ``2**k``
cells, each holding the highest node height of its own tile and its eight neighbours. Every point
within ``2**k`` cells (horizontally) of a point in a tile is therefore covered by that tile's value,
so a ray above it can safely advance until it either moves ``2**k`` cells sideways or descends to
that height. Rays climb to coarser levels while they are free, drop to finer ones near the ground,
and at level 0 walk in steps of half a cell, checking the sign of ``z - h(x, y)``; a sign change is
refined by bisection to ~1e-5 m. The surface hit is the same bilinear surface as
:meth:`Terrain.height`. Thin ground features narrower than half a cell may be stepped over.
"""

from __future__ import annotations

import cv2
import numpy as np

from hybridtrav.sim.terrain import Terrain

_ABOVE_EPS = 1e-4  # metres: a ray this close to a tile maximum counts as touching it
_BISECTIONS = 14


class HeightfieldTracer:
    """Ray caster for one :class:`Terrain`; build once, then call :meth:`trace` many times."""

    def __init__(self, terrain: Terrain, max_tile_m: float = 26.0) -> None:
        self.terrain = terrain
        h = terrain.heights
        self._h = h.astype(np.float64).ravel()
        self._nx = h.shape[1]
        level = np.maximum(np.maximum(h[:-1, :-1], h[1:, :-1]), np.maximum(h[:-1, 1:], h[1:, 1:]))
        kernel = np.ones((3, 3), np.uint8)
        flats, offsets, widths, tiles = [], [], [], []
        size = 1
        offset = 0
        while True:
            dilated = cv2.dilate(level, kernel, borderType=cv2.BORDER_REPLICATE)
            flats.append(dilated.astype(np.float64).ravel())
            offsets.append(offset)
            widths.append(dilated.shape[1])
            tiles.append(size * terrain.resolution)
            offset += dilated.size
            if size * 2 * terrain.resolution > max_tile_m or min(level.shape) <= 2:
                break
            ly, lx = level.shape
            padded = np.full((ly + ly % 2, lx + lx % 2), -np.inf, dtype=np.float32)
            padded[:ly, :lx] = level
            level = padded.reshape(padded.shape[0] // 2, 2, padded.shape[1] // 2, 2).max(axis=(1, 3))
            size *= 2
        self._mip = np.concatenate(flats)
        self._offsets = np.array(offsets, dtype=np.int64)
        self._widths = np.array(widths, dtype=np.int64)
        self._heights_of_level = np.array([len(f) // w for f, w in zip(flats, widths)], dtype=np.int64)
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
        return (h[k] * (1 - fu) + h[k + 1] * fu) * (1 - fv) + (h[k + nx] * (1 - fu) + h[k + nx + 1] * fu) * fv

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

    def trace(self, origins: np.ndarray, directions: np.ndarray, t_max) -> np.ndarray:
        """Return the ray parameter t (float64, (N,)) of the first ground hit, ``inf`` for no hit.

        ``origins`` is (3,) or (N, 3), ``directions`` (N, 3) unit vectors, ``t_max`` a scalar or (N,)
        limit on t. A ray that starts below the surface hits at its start.
        """
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        n = len(d)
        o = np.broadcast_to(np.asarray(origins, dtype=np.float64), (n, 3))
        tmax = np.broadcast_to(np.asarray(t_max, dtype=np.float64), (n,))
        result = np.full(n, np.inf)
        t0, t1 = self._entry_exit(o, d, tmax)
        idx = np.nonzero(t0 <= t1)[0]
        ox, oy, oz = o[idx, 0], o[idx, 1], o[idx, 2]
        dx, dy, dz = d[idx, 0], d[idx, 1], d[idx, 2]
        t, tend = t0[idx], t1[idx]
        # Starting under the surface: hit at once.
        under = oz + t * dz <= self._surface(ox + t * dx, oy + t * dy)
        result[idx[under]] = t[under]
        keep = ~under
        idx, ox, oy, oz, dx, dy, dz, t, tend = (a[keep] for a in (idx, ox, oy, oz, dx, dy, dz, t, tend))
        inv_h = 1.0 / np.maximum(np.hypot(dx, dy), 1e-12)
        level = np.full(len(idx), self.levels - 1, dtype=np.int64)
        res = self.terrain.resolution
        x0, y0 = self.terrain.origin
        hit_a, hit_b, hit_rows = [], [], []
        fine_cap = 2.0 * res
        while len(idx):
            px, py, pz = ox + t * dx, oy + t * dy, oz + t * dz
            tile = self._tiles[level]
            w = self._widths[level]
            tx = np.clip(((px - x0) / tile).astype(np.int64), 0, w - 1)
            ty = np.clip(((py - y0) / tile).astype(np.int64), 0, self._heights_of_level[level] - 1)
            top = self._mip[self._offsets[level] + ty * w + tx]
            above = pz > top + _ABOVE_EPS
            dt_side = tile * inv_h
            with np.errstate(divide="ignore"):
                dt_down = np.where(dz < 0, (pz - top) / np.maximum(-dz, 1e-300), np.inf)
            step = np.where(above, np.minimum(dt_side, dt_down), 0.0)
            fine = ~above & (level == 0)
            fine_dt = np.minimum(0.5 * res * inv_h, fine_cap)
            step = np.where(fine, fine_dt, step)
            t_new = t + step
            hit = np.zeros(len(idx), dtype=bool)
            if fine.any():
                f_idx = np.nonzero(fine)[0]
                tf = t_new[f_idx]
                zf = oz[f_idx] + tf * dz[f_idx]
                hf = self._surface(ox[f_idx] + tf * dx[f_idx], oy[f_idx] + tf * dy[f_idx])
                crossed = (zf <= hf) & (t[f_idx] <= tend[f_idx])
                hit[f_idx[crossed]] = True
            if hit.any():
                hit_a.append(t[hit])
                hit_b.append(t_new[hit])
                hit_rows.append(
                    np.stack([idx[hit], ox[hit], oy[hit], oz[hit], dx[hit], dy[hit], dz[hit], tend[hit]], 1)
                )
            side_limited = above & (dt_side <= dt_down)
            level = np.where(side_limited, np.minimum(level + 1, self.levels - 1), level)
            level = np.where(~above & (level > 0), level - 1, level)
            t = t_new
            alive = ~hit & (t <= tend)
            if not alive.all():
                idx, ox, oy, oz, dx, dy, dz, t, tend, inv_h, level = (
                    a[alive] for a in (idx, ox, oy, oz, dx, dy, dz, t, tend, inv_h, level)
                )
        if hit_rows:
            rows = np.concatenate(hit_rows)
            ta, tb = np.concatenate(hit_a), np.concatenate(hit_b)
            ridx = rows[:, 0].astype(np.int64)
            rox, roy, roz, rdx, rdy, rdz, rend = rows[:, 1:].T
            for _ in range(_BISECTIONS):
                tm = 0.5 * (ta + tb)
                below = roz + tm * rdz <= self._surface(rox + tm * rdx, roy + tm * rdy)
                tb = np.where(below, tm, tb)
                ta = np.where(below, ta, tm)
            ok = tb <= rend
            result[ridx[ok]] = tb[ok]
        return result
