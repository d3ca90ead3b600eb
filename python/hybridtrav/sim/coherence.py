"""Safe start distances for bundles of nearby rays, found by marching one cone per bundle.

Rays of a camera image or a LIDAR scan come in a grid from one origin, and neighbours hit the
ground at similar distances. A block of neighbouring rays lies inside a cone around its mean
direction with half-angle ``alpha``; at parameter t every member point is within ``t tan(alpha)``
of the axis point. Marching the axis through the tracer's max-height pyramid while keeping the
whole sphere of that radius above the tile maxima (and inside the tile neighbourhood) proves that
no member ray meets the ground before the cone stops. Member rays then start there: the result
is exact, and most of the approach is done once per block instead of once per ray.
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.raycast import _ABOVE_EPS, _MAX_ITERATIONS, HeightfieldTracer


def _blocks(grid: np.ndarray, block: tuple[int, int]):
    a, b, _ = grid.shape
    ba, bb = block
    pa, pb = (-a) % ba, (-b) % bb
    padded = np.pad(grid, ((0, pa), (0, pb), (0, 0)), mode="edge")
    na, nb = padded.shape[0] // ba, padded.shape[1] // bb
    members = (
        padded.reshape(na, ba, nb, bb, 3).transpose(0, 2, 1, 3, 4).reshape(na * nb, ba * bb, 3)
    )
    return members, (na, nb), (pa, pb)


def cone_march(
    tracer: HeightfieldTracer,
    origin: np.ndarray,
    axis: np.ndarray,
    spread: np.ndarray,
    t_max: float,
):
    """Largest t (K,) up to which cones (unit ``axis`` (K, 3), radius ``spread * t``) clear the ground."""
    x0, y0, x1, y1 = tracer.terrain.bounds
    k = len(axis)
    safe = np.zeros(k)
    if not (x0 <= origin[0] <= x1 and y0 <= origin[1] <= y1):
        return safe
    dx, dy, dz = axis[:, 0], axis[:, 1], axis[:, 2]
    hxy = np.hypot(dx, dy)
    with np.errstate(divide="ignore"):
        tx_exit = np.where(
            dx > 0, (x1 - origin[0]) / dx, np.where(dx < 0, (x0 - origin[0]) / dx, np.inf)
        )
        ty_exit = np.where(
            dy > 0, (y1 - origin[1]) / dy, np.where(dy < 0, (y0 - origin[1]) / dy, np.inf)
        )
    tend = np.minimum(np.minimum(tx_exit, ty_exit), t_max)
    idx = np.arange(k)
    t = np.zeros(k)
    sig = spread.astype(np.float64)
    level = np.full(k, tracer.levels - 1)
    top_level = tracer.levels - 1
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(_MAX_ITERATIONS):
            if not len(idx):
                break
            px, py, pz = origin[0] + t * dx, origin[1] + t * dy, origin[2] + t * dz
            rho = sig * t
            tile = tracer._tiles[level]
            w = tracer._widths[level]
            ix = np.clip(((px - x0) / tile).astype(np.int64), 0, w - 1)
            iy = np.clip(
                ((py - y0) / tile).astype(np.int64), 0, tracer._heights_of_level[level] - 1
            )
            clear = pz - rho - tracer._mip[tracer._offsets[level] + iy * w + ix]
            above = clear > _ABOVE_EPS
            too_fine = tile <= 2.0 * rho
            dt_side = (tile - rho) / (hxy + sig)
            dt_down = np.where(sig - dz > 0, clear / (sig - dz), np.inf)
            side_limited = dt_side <= dt_down
            move = above & ~too_fine
            step = np.where(move, np.minimum(dt_side, dt_down), 0.0)
            finer_ok = (level > 0) & (tracer._tiles[np.maximum(level - 1, 0)] > 2.0 * rho)
            done = (~above & ~finer_ok) | (too_fine & (level == top_level)) | (t + step > tend)
            level = np.where(
                too_fine | (move & side_limited), np.minimum(level + 1, top_level), level
            )
            level = np.where(~too_fine & ~(move & side_limited), np.maximum(level - 1, 0), level)
            t = np.where(done, t, t + step)
            safe[idx[done]] = t[done]
            keep = ~done
            idx, t, level, dx, dy, dz, hxy, sig, tend = (
                a[keep] for a in (idx, t, level, dx, dy, dz, hxy, sig, tend)
            )
        else:
            raise RuntimeError(
                f"cone march: {len(idx)} cones not finished after {_MAX_ITERATIONS} steps"
            )
    return safe


def grid_safe_starts(
    tracer: HeightfieldTracer,
    origin: np.ndarray,
    directions: np.ndarray,
    grid: tuple[int, int],
    block: tuple[int, int],
    t_max: float,
) -> np.ndarray:
    """Per-ray safe start t (N,) for unit ``directions`` (N, 3) laid out row-major as ``grid``."""
    a, b = grid
    if a * b != len(directions):
        raise ValueError(f"grid {grid} does not match {len(directions)} directions")
    members, (na, nb), (_pa, _pb) = _blocks(directions.reshape(a, b, 3), block)
    axis = members.sum(1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    cos = np.clip((members * axis[:, None, :]).sum(2).min(1), -1.0, 1.0)
    spread = np.tan(np.minimum(np.arccos(cos), 1.2)) * 1.01 + 1e-6
    safe = cone_march(tracer, np.asarray(origin, dtype=np.float64), axis, spread, t_max)
    per_block = np.repeat(np.repeat(safe.reshape(na, nb), block[0], 0), block[1], 1)
    return per_block[:a, :b].reshape(-1) * (1 - 1e-6)
