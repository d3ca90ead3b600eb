"""Terrain feature stamps: each edits the node heights and classes of a :class:`Grid` in place.

Every stamp works on the window of nodes around the feature only, so stamping is cheap on a
2001 x 2001 raster. Heights are in metres, classes raw RELLIS-3D ids.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hybridtrav.sim.noise import smooth_field


@dataclass
class Grid:
    """Mutable node heights (ny, nx) float64 and classes (ny, nx) uint8 on a lattice (origin, res)."""

    heights: np.ndarray
    classes: np.ndarray
    origin: tuple[float, float]
    resolution: float

    def window(self, cx: float, cy: float, radius: float):
        """Slices and node coordinates (X, Y) of the nodes within a square of half side ``radius``."""
        ny, nx = self.heights.shape
        x0, y0 = self.origin
        i0 = max(0, int(np.floor((cx - radius - x0) / self.resolution)))
        i1 = min(nx, int(np.ceil((cx + radius - x0) / self.resolution)) + 1)
        j0 = max(0, int(np.floor((cy - radius - y0) / self.resolution)))
        j1 = min(ny, int(np.ceil((cy + radius - y0) / self.resolution)) + 1)
        if i0 >= i1 or j0 >= j1:
            return None
        xs = x0 + self.resolution * np.arange(i0, i1)
        ys = y0 + self.resolution * np.arange(j0, j1)
        gx, gy = np.meshgrid(xs, ys)
        return (slice(j0, j1), slice(i0, i1)), gx, gy


def smoothstep(t: np.ndarray) -> np.ndarray:
    """3t^2 - 2t^3 on [0, 1], clamped: a ramp with zero slope at both ends (max slope 1.5)."""
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def steep_hill(grid: Grid, cx, cy, height, r_steep, r_gentle, steep_dir) -> None:
    """A mound whose radius varies with direction from ``r_steep`` (toward ``steep_dir``) to
    ``r_gentle``: flank slopes range from about atan(1.5 h / r_gentle) to atan(1.5 h / r_steep)."""
    w = grid.window(cx, cy, r_gentle)
    if w is None:
        return
    sl, gx, gy = w
    ang = np.arctan2(gy - cy, gx - cx)
    r_dir = r_steep + (r_gentle - r_steep) * (0.5 - 0.5 * np.cos(ang - steep_dir))
    grid.heights[sl] += height * smoothstep(1.0 - np.hypot(gx - cx, gy - cy) / r_dir)


def ditch(grid: Grid, p0, p1, width, depth, bottom_class, bank_class) -> None:
    """A straight trench from p0 to p1 with a parabolic cross-section (bank slope 4 depth / width)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    mid, half_len = (p0 + p1) / 2, np.linalg.norm(p1 - p0) / 2
    w = grid.window(mid[0], mid[1], half_len + width)
    if w is None:
        return
    sl, gx, gy = w
    axis = (p1 - p0) / (2 * half_len)
    along = (gx - mid[0]) * axis[0] + (gy - mid[1]) * axis[1]
    across = -(gx - mid[0]) * axis[1] + (gy - mid[1]) * axis[0]
    # Depth tapers off over the last metre at both ends so the ends are ramps, not walls.
    taper = smoothstep((half_len - np.abs(along)) / 1.0)
    profile = np.clip(1.0 - (2.0 * across / width) ** 2, 0.0, None)
    cut = depth * profile * taper
    grid.heights[sl] -= cut
    cls = grid.classes[sl]
    cls[cut > 0.05] = bank_class
    cls[cut > 0.6 * depth] = bottom_class


def ledge(grid: Grid, cx, cy, size, step, yaw, class_id) -> None:
    """A square block of side ``size`` raised by ``step`` metres (a sharp step at its edges)."""
    w = grid.window(cx, cy, size)
    if w is None:
        return
    sl, gx, gy = w
    c, s = np.cos(yaw), np.sin(yaw)
    lx = c * (gx - cx) + s * (gy - cy)
    ly = -s * (gx - cx) + c * (gy - cy)
    inside = (np.abs(lx) <= size / 2) & (np.abs(ly) <= size / 2)
    # Flatten the top at the block's mean ground height so the step is exactly `step` at its rim.
    base = float(np.median(grid.heights[sl][inside])) if inside.any() else 0.0
    grid.heights[sl] = np.where(inside, base + step, grid.heights[sl])
    grid.classes[sl][inside] = class_id


def blob_mask(rng: np.random.Generator, gx, gy, cx, cy, radius, wobble=0.25) -> np.ndarray:
    """An irregular disc: r < radius * (1 + wobble * noise(angle-ish))."""
    noise = smooth_field(rng, gx.shape, max(2.0, gx.shape[0] / 6))
    return np.hypot(gx - cx, gy - cy) < radius * (1.0 + wobble * np.clip(noise, -2, 2) / 2)


def rubble(grid: Grid, rng: np.random.Generator, cx, cy, radius, amplitude, class_id) -> None:
    """A patch of stones: positive fine-scale bumps (0.2-0.5 m wide, up to ``amplitude``)."""
    w = grid.window(cx, cy, radius * 1.3)
    if w is None:
        return
    sl, gx, gy = w
    mask = blob_mask(rng, gx, gy, cx, cy, radius)
    cells = max(2.0, 0.35 / grid.resolution)
    bumps = np.abs(smooth_field(rng, gx.shape, cells)) * (amplitude / 2.5)
    fade = smoothstep((radius - np.hypot(gx - cx, gy - cy)) / 0.5)
    grid.heights[sl] += np.where(mask, bumps * fade, 0.0)
    grid.classes[sl][mask] = class_id


def basin(grid: Grid, rng, cx, cy, radius, depth_below, class_id, bank) -> None:
    """Water or puddle: a flat surface ``depth_below`` under the lowest ground of its disc, with the
    surrounding ground lowered over ``bank`` metres so it slopes gently down to the surface."""
    w = grid.window(cx, cy, radius * 1.3 + bank)
    if w is None:
        return
    sl, gx, gy = w
    mask = blob_mask(rng, gx, gy, cx, cy, radius, wobble=0.2)
    if not mask.any():
        return
    h = grid.heights[sl]
    level = float(h[mask].min()) - depth_below
    # Distance (metres) of each node from the water's edge, to grade the banks toward the level.
    dist = cv2.distanceTransform((~mask).astype(np.uint8), cv2.DIST_L2, 5) * grid.resolution
    graded = level + (h - level) * smoothstep(dist / bank)
    grid.heights[sl] = np.where(mask, level, np.minimum(h, graded))
    grid.classes[sl][mask] = class_id


def flatten(grid: Grid, cx, cy, radius, blend) -> None:
    """Level the disc of ``radius`` to its mean height, blending back to the terrain over ``blend`` m."""
    w = grid.window(cx, cy, radius + blend)
    if w is None:
        return
    sl, gx, gy = w
    r = np.hypot(gx - cx, gy - cy)
    h = grid.heights[sl]
    inner = r <= radius
    if not inner.any():
        return
    weight = smoothstep((radius + blend - r) / blend)
    grid.heights[sl] = h + (float(h[inner].mean()) - h) * weight
