"""The ground as a fine raster: the definition of the true height and the true ground class.

The ground is a regular grid of *nodes* ``(x0 + i * res, y0 + j * res)`` for ``i < nx``, ``j < ny``
(arrays are indexed ``[j, i]``, i.e. row = y, column = x). The **true height** ``h(x, y)`` is the
bilinear interpolation of the node heights, so it is continuous, exact to evaluate and the same
surface that the ray caster hits. The **true ground class** at ``(x, y)`` is decided by a bilinear
vote of the four surrounding nodes: each class scores the sum of the bilinear weights of its nodes
and the highest score wins (ties: the lowest of the four node slots, in the order (i, j),
(i+1, j), (i, j+1), (i+1, j+1)). At a node this is the node's class; between two classes the
boundary is the smooth curve where the interpolated indicator is 1/2 (no staircase of cells).
Queries outside the raster clamp to its border (rays, by contrast, end at the border).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Terrain:
    """Node heights (ny, nx) float32 in metres, node classes (ny, nx) uint8 raw ids, origin and spacing."""

    heights: np.ndarray
    classes: np.ndarray
    origin: tuple[float, float]
    resolution: float

    def __post_init__(self) -> None:
        if self.heights.ndim != 2 or min(self.heights.shape) < 2:
            raise ValueError(
                f"heights must be a 2-D array of at least 2x2 nodes, got shape {self.heights.shape}"
            )
        if self.classes.shape != self.heights.shape:
            raise ValueError(
                f"classes shape {self.classes.shape} differs from heights shape {self.heights.shape}"
            )
        if not self.resolution > 0:
            raise ValueError(f"resolution must be > 0 metres, got {self.resolution}")
        if not np.all(np.isfinite(self.heights)):
            raise ValueError("heights must all be finite")
        object.__setattr__(self, "heights", np.ascontiguousarray(self.heights, dtype=np.float32))
        object.__setattr__(self, "classes", np.ascontiguousarray(self.classes, dtype=np.uint8))
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        object.__setattr__(self, "resolution", float(self.resolution))

    @property
    def shape(self) -> tuple[int, int]:
        """(ny, nx), the number of nodes along y and x."""
        return self.heights.shape  # type: ignore[return-value]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(x_min, y_min, x_max, y_max) of the node lattice in metres."""
        ny, nx = self.shape
        x0, y0 = self.origin
        return x0, y0, x0 + (nx - 1) * self.resolution, y0 + (ny - 1) * self.resolution

    def node_coordinates(self) -> tuple[np.ndarray, np.ndarray]:
        """Return 1-D arrays (xs, ys) of node coordinates along x and y."""
        ny, nx = self.shape
        return (
            self.origin[0] + self.resolution * np.arange(nx),
            self.origin[1] + self.resolution * np.arange(ny),
        )

    def contains(self, x, y) -> np.ndarray:
        """True where (x, y) lies inside the node lattice (border included)."""
        x0, y0, x1, y1 = self.bounds
        x, y = np.asarray(x), np.asarray(y)
        return (x >= x0) & (x <= x1) & (y >= y0) & (y <= y1)

    def _cell(self, x, y):
        ny, nx = self.shape
        u = (np.asarray(x, dtype=np.float64) - self.origin[0]) / self.resolution
        v = (np.asarray(y, dtype=np.float64) - self.origin[1]) / self.resolution
        u = np.clip(u, 0.0, nx - 1.0)
        v = np.clip(v, 0.0, ny - 1.0)
        iu = np.minimum(np.floor(u).astype(np.intp), nx - 2)
        iv = np.minimum(np.floor(v).astype(np.intp), ny - 2)
        return iu, iv, u - iu, v - iv

    def height(self, x, y) -> np.ndarray:
        """True height h(x, y): bilinear interpolation of the node heights (float64, broadcast shape)."""
        iu, iv, fu, fv = self._cell(x, y)
        h = self.heights
        h00, h10 = h[iv, iu], h[iv, iu + 1]
        h01, h11 = h[iv + 1, iu], h[iv + 1, iu + 1]
        return (h00 * (1 - fu) + h10 * fu) * (1 - fv) + (h01 * (1 - fu) + h11 * fu) * fv

    def gradient(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Exact (dh/dx, dh/dy) of the bilinear surface at (x, y) (one-sided on cell edges)."""
        iu, iv, fu, fv = self._cell(x, y)
        h = self.heights.astype(np.float64)
        h00, h10 = h[iv, iu], h[iv, iu + 1]
        h01, h11 = h[iv + 1, iu], h[iv + 1, iu + 1]
        dhdu = (h10 - h00) * (1 - fv) + (h11 - h01) * fv
        dhdv = (h01 - h00) * (1 - fu) + (h11 - h10) * fu
        return dhdu / self.resolution, dhdv / self.resolution

    def normal(self, x, y) -> np.ndarray:
        """Unit upward surface normal (..., 3) of the true surface at (x, y)."""
        gx, gy = self.gradient(x, y)
        n = np.stack([-gx, -gy, np.ones_like(gx)], axis=-1)
        return n / np.linalg.norm(n, axis=-1, keepdims=True)

    def slope_deg(self, x, y) -> np.ndarray:
        """Pointwise slope angle of the true surface at (x, y), in degrees."""
        gx, gy = self.gradient(x, y)
        return np.degrees(np.arctan(np.hypot(gx, gy)))

    def ground_class(self, x, y) -> np.ndarray:
        """True ground class (uint8 raw id) at (x, y): the bilinear vote of the four nodes around it."""
        return bilinear_vote(self.classes, *self._cell(x, y))


def bilinear_vote(classes: np.ndarray, iu, iv, fu, fv) -> np.ndarray:
    """Class with the largest summed bilinear weight among the 4 nodes of cells (iu, iv) at (fu, fv)."""
    c = (classes[iv, iu], classes[iv, iu + 1], classes[iv + 1, iu], classes[iv + 1, iu + 1])
    w = ((1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv)
    best_class, best_score = c[0], np.full(np.shape(fu), -1.0)
    for k in range(4):
        score = sum(np.where(c[m] == c[k], w[m], 0.0) for m in range(4))
        better = score > best_score + 1e-12
        best_class = np.where(better, c[k], best_class)
        best_score = np.where(better, score, best_score)
    return np.asarray(best_class, dtype=np.uint8)


def flat_terrain(
    size: float, resolution: float, height: float = 0.0, class_id: int = 3, center=(0.0, 0.0)
) -> Terrain:
    """A flat square of side ``size`` metres at ``height``, of one class (default grass), centred at ``center``."""
    if not size > 0:
        raise ValueError(f"size must be > 0 metres, got {size}")
    n = round(size / resolution) + 1
    return Terrain(
        heights=np.full((n, n), height, dtype=np.float32),
        classes=np.full((n, n), class_id, dtype=np.uint8),
        origin=(center[0] - size / 2, center[1] - size / 2),
        resolution=resolution,
    )
