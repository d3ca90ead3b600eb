"""A simulated world: the terrain raster, obstacle primitives, and exact truth queries.

Truth definitions (see also ``docs/sim.md``):

* **height** ``h(x, y)``: the bilinear ground surface of :class:`Terrain` (obstacles excluded).
* **class** at ``(x, y)``: the bilinear vote of the four nodes around it (see :mod:`terrain`), where
  a node takes the class of an
  obstacle that occupies the vertical band ``[h, h + clearance]`` above it (default clearance
  1.5 m, about the height of a Warthog with its sensors: a canopy higher than that is not an obstacle
  to the robot) and the ground class otherwise. Where several obstacles share a node, the one with the
  highest semantic cost wins.
* **surface height**: the highest point of ground or any obstacle above a node (what a perfect
  elevation mapper that keeps the top surface would see).
* **first hit** of a ray: the nearest of the ground surface and the primitives' exact surfaces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hybridtrav.sim.coherence import grid_safe_starts
from hybridtrav.sim.culling import candidate_pairs
from hybridtrav.sim.objects import Primitives, column_extent, intersect_pairs
from hybridtrav.sim.raycast import HeightfieldTracer
from hybridtrav.sim.semantics import cost_of
from hybridtrav.sim.terrain import Terrain, bilinear_vote

DEFAULT_CLEARANCE_M = 1.5
_PAIR_BUDGET = 4_000_000
_BLOCK = (
    8,
    8,
)  # rays per shared-approach block in a ray grid  # ray x primitive tests per chunk (bounds memory)


@dataclass
class RayHits:
    """First hits of N rays: t (inf = miss), points (N, 3), class_id (N,) uint8 (0 = miss),
    normal (N, 3) unit, primitive (N,) int (-1 = ground or miss)."""

    t: np.ndarray
    points: np.ndarray
    class_id: np.ndarray
    normal: np.ndarray
    primitive: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        """True where the ray hit something within its range."""
        return np.isfinite(self.t)


@dataclass
class World:
    """Terrain + obstacles + the drivable path polyline (M, 2) and a list of named features."""

    terrain: Terrain
    primitives: Primitives = field(default_factory=Primitives.empty)
    path: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    features: list = field(default_factory=list)
    clearance: float = DEFAULT_CLEARANCE_M
    seed: int | None = None

    def __post_init__(self) -> None:
        self._tracer = HeightfieldTracer(self.terrain)
        self._rasterise_obstacles()

    def _rasterise_obstacles(self) -> None:
        t = self.terrain
        ny, nx = t.shape
        self.obstacle_class = np.zeros((ny, nx), dtype=np.uint8)
        self.surface_height = t.heights.copy()
        prims = self.primitives
        if not len(prims):
            return
        # Grow footprints by half a cell so that thin obstacles (fence rails, posts) cover a node.
        grown = Primitives(
            prims.kind,
            prims.class_id,
            prims.center,
            prims.half + [t.resolution / 2, t.resolution / 2, 0],
            prims.yaw,
        )
        radius = np.hypot(grown.half[:, 0], grown.half[:, 1])
        costs = np.array([cost_of(int(c)) for c in prims.class_id])
        best_cost = np.full((ny, nx), -1.0)
        x0, y0 = t.origin
        for j in np.argsort(costs, kind="stable"):
            cx, cy = prims.center[j, :2]
            i0 = max(0, int(np.floor((cx - radius[j] - x0) / t.resolution)))
            i1 = min(nx - 1, int(np.ceil((cx + radius[j] - x0) / t.resolution)))
            j0 = max(0, int(np.floor((cy - radius[j] - y0) / t.resolution)))
            j1 = min(ny - 1, int(np.ceil((cy + radius[j] - y0) / t.resolution)))
            if i0 > i1 or j0 > j1:
                continue
            gx, gy = np.meshgrid(
                x0 + t.resolution * np.arange(i0, i1 + 1), y0 + t.resolution * np.arange(j0, j1 + 1)
            )
            lo, hi = column_extent(grown, gx.ravel(), gy.ravel(), np.full(gx.size, j))
            lo, hi = lo.reshape(gx.shape), hi.reshape(gx.shape)
            ground = t.heights[j0 : j1 + 1, i0 : i1 + 1]
            occupied = np.isfinite(lo) & (lo < ground + self.clearance) & (hi > ground)
            win = occupied & (costs[j] >= best_cost[j0 : j1 + 1, i0 : i1 + 1])
            self.obstacle_class[j0 : j1 + 1, i0 : i1 + 1][win] = prims.class_id[j]
            best_cost[j0 : j1 + 1, i0 : i1 + 1][win] = costs[j]
            sh = self.surface_height[j0 : j1 + 1, i0 : i1 + 1]
            np.fmax(sh, np.where(np.isfinite(hi), hi, -np.inf).astype(np.float32), out=sh)

    # ---- truth queries -------------------------------------------------------------------------
    def height(self, x, y) -> np.ndarray:
        """True ground height at (x, y) (bilinear surface, obstacles excluded)."""
        return self.terrain.height(x, y)

    def ground_class(self, x, y) -> np.ndarray:
        """True ground class at (x, y) (bilinear vote of the ground classes), ignoring obstacles."""
        return self.terrain.ground_class(x, y)

    def class_raster(self) -> np.ndarray:
        """(ny, nx) uint8 true class per node: obstacle class where one occupies the band, else ground."""
        return np.where(self.obstacle_class > 0, self.obstacle_class, self.terrain.classes)

    def class_at(self, x, y) -> np.ndarray:
        """True class at (x, y): the bilinear vote (as for the ground class) over the class raster."""
        if not hasattr(self, "_class_raster"):
            self._class_raster = self.class_raster()
        return bilinear_vote(self._class_raster, *self.terrain._cell(x, y))

    # ---- rays ----------------------------------------------------------------------------------
    def _obstacle_hits(self, o: np.ndarray, d: np.ndarray, t_max: np.ndarray):
        n = len(d)
        best_t = np.full(n, np.inf)
        best_j = np.full(n, -1, dtype=np.int64)
        best_n = np.zeros((n, 3))
        prims = self.primitives
        if not len(prims) or not n:
            return best_t, best_j, best_n
        radius = prims.bounding_radius()
        single = o.ndim == 1
        js = np.arange(len(prims))
        if single:
            js = js[np.linalg.norm(prims.center - o, axis=1) - radius <= float(t_max.max())]
        if not len(js):
            return best_t, best_j, best_n
        for ri, ci in self._candidates(o, d, t_max, prims.center[js], radius[js]):
            for s in range(0, len(ri), _PAIR_BUDGET):
                r, c = ri[s : s + _PAIR_BUDGET], ci[s : s + _PAIR_BUDGET]
                oo = np.broadcast_to(o, (len(r), 3)) if single else o[r]
                tt, _ = intersect_pairs(prims, js[c], oo, d[r], with_normals=False)
                ok = np.isfinite(tt) & (tt <= t_max[r])
                r, c, tt = r[ok], c[ok], tt[ok]
                order = np.lexsort((tt, r))
                r, c, tt = r[order], c[order], tt[order]
                first = np.ones(len(r), dtype=bool)
                first[1:] = r[1:] != r[:-1]
                r, c, tt = r[first], c[first], tt[first]
                better = tt < best_t[r]
                r, c, tt = r[better], c[better], tt[better]
                best_t[r], best_j[r] = tt, js[c]
        # Normals only for the winning hits.
        won = np.nonzero(best_j >= 0)[0]
        if len(won):
            oo = np.broadcast_to(o, (len(won), 3)) if single else o[won]
            _, best_n[won] = intersect_pairs(prims, best_j[won], oo, d[won])
        return best_t, best_j, best_n

    @staticmethod
    def _candidates(o, d, t_max, centers, radii):
        """Yield (ray, primitive) index arrays whose ray passes within the bounding sphere."""
        if o.ndim == 1:
            ri, ci = candidate_pairs(o, d, centers, radii)
            rel = centers[ci] - o
            tc = np.einsum("ij,ij->i", d[ri], rel)
            d2 = np.einsum("ij,ij->i", rel, rel) - tc * tc
            ok = (d2 <= radii[ci] ** 2) & (tc >= -radii[ci]) & (tc - radii[ci] <= t_max[ri])
            yield ri[ok], ci[ok]
            return
        chunk = max(1, _PAIR_BUDGET // len(centers))
        for s in range(0, len(d), chunk):
            e = min(len(d), s + chunk)
            rel = centers[None, :, :] - o[s:e, None, :]
            tc = np.einsum("nk,nmk->nm", d[s:e], rel)
            d2 = (rel * rel).sum(2) - tc * tc
            cand = (
                (d2 <= radii[None, :] ** 2)
                & (tc >= -radii[None, :])
                & (tc - radii[None, :] <= t_max[s:e, None])
            )
            ri, ci = np.nonzero(cand)
            yield ri + s, ci

    def raycast(
        self,
        origins,
        directions,
        max_range: float | np.ndarray,
        grid: tuple[int, int] | None = None,
    ) -> RayHits:
        """First surface hit (ground or obstacle) of rays from ``origins`` ((3,) or (N, 3)) along unit
        ``directions`` (N, 3), up to ``max_range`` metres (scalar or (N,)).

        ``grid`` (rows, cols), for rays from one origin laid out row-major in an image-like grid,
        lets blocks of neighbouring rays share their approach to the ground (same result, faster).
        """
        d = np.asarray(directions, dtype=np.float64).reshape(-1, 3)
        o = np.asarray(origins, dtype=np.float64)
        if o.shape != (3,) and o.shape != d.shape:
            raise ValueError(f"origins must be (3,) or {d.shape}, got {o.shape}")
        if len(d) and np.abs(np.einsum("ij,ij->i", d, d) - 1.0).max() > 2e-6:
            raise ValueError("directions must be unit vectors")
        t_max = np.broadcast_to(np.asarray(max_range, dtype=np.float64), (len(d),)).copy()
        t_obj, j_obj, n_obj = self._obstacle_hits(o, d, t_max)
        t_min = None
        if grid is not None and o.ndim == 1 and len(d):
            t_min = grid_safe_starts(self._tracer, o, d, grid, _BLOCK, float(t_max.max()))
        t_ground = self._tracer.trace(o, d, np.minimum(t_max, t_obj), t_min)
        ground_first = t_ground <= t_obj
        t = np.where(ground_first, t_ground, t_obj)
        ob = o if o.ndim == 2 else o[None, :]
        pts = ob + np.where(np.isfinite(t), t, 0.0)[:, None] * d
        cls = np.zeros(len(d), dtype=np.uint8)
        normal = n_obj.copy()
        prim = np.where(ground_first, -1, j_obj)
        g = ground_first & np.isfinite(t_ground)
        if g.any():
            cls[g] = self.terrain.ground_class(pts[g, 0], pts[g, 1])
            normal[g] = self.terrain.normal(pts[g, 0], pts[g, 1])
        ob_hit = ~ground_first & np.isfinite(t_obj)
        cls[ob_hit] = self.primitives.class_id[j_obj[ob_hit]]
        return RayHits(t=t, points=pts, class_id=cls, normal=normal, primitive=prim)
