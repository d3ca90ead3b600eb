"""The drivable path of a world: a smooth curve y = f(x) (sum of two sines) across the map.

Points near the path are addressed in *path coordinates*: ``s`` is the arc length along the curve
from the drive start and ``n`` the signed offset to the left of the direction of travel (+x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PathCurve:
    """y = sum_k a_k sin(2 pi x / L_k + phase_k) + y0, for x in [x_min, x_max]; ``s = 0`` at ``x_start``."""

    amplitudes: tuple[float, ...]
    wavelengths: tuple[float, ...]
    phases: tuple[float, ...]
    y0: float
    x_min: float
    x_max: float
    x_start: float

    @staticmethod
    def random(
        rng: np.random.Generator, x_min: float, x_max: float, x_start: float, y0: float = 0.0
    ) -> PathCurve:
        """A gently curving path with random amplitudes, wavelengths and phases."""
        return PathCurve(
            amplitudes=(float(rng.uniform(3.0, 7.0)), float(rng.uniform(1.0, 2.0))),
            wavelengths=(float(rng.uniform(100.0, 150.0)), float(rng.uniform(40.0, 60.0))),
            phases=(float(rng.uniform(0, 2 * np.pi)), float(rng.uniform(0, 2 * np.pi))),
            y0=y0,
            x_min=x_min,
            x_max=x_max,
            x_start=x_start,
        )

    def y(self, x) -> np.ndarray:
        """The curve's y at x."""
        x = np.asarray(x, dtype=np.float64)
        out = np.full_like(x, self.y0)
        for a, wl, ph in zip(self.amplitudes, self.wavelengths, self.phases):
            out = out + a * np.sin(2 * np.pi * x / wl + ph)
        return out

    def dydx(self, x) -> np.ndarray:
        """Slope of the curve dy/dx at x."""
        x = np.asarray(x, dtype=np.float64)
        out = np.zeros_like(x)
        for a, wl, ph in zip(self.amplitudes, self.wavelengths, self.phases):
            out = out + a * 2 * np.pi / wl * np.cos(2 * np.pi * x / wl + ph)
        return out

    def _table(self):
        xs = np.arange(self.x_min, self.x_max + 1e-9, 0.05)
        seg = np.hypot(np.diff(xs), np.diff(self.y(xs)))
        s = np.concatenate([[0.0], np.cumsum(seg)])
        s -= np.interp(self.x_start, xs, s)
        return xs, s

    def x_at(self, s) -> np.ndarray:
        """The x of the point at arc length s (clamped to the curve's ends)."""
        xs, table = self._table()
        return np.interp(s, table, xs)

    def s_range(self) -> tuple[float, float]:
        """Arc length of the curve's two ends relative to the drive start."""
        _, table = self._table()
        return float(table[0]), float(table[-1])

    def point(self, s, n=0.0) -> np.ndarray:
        """(..., 2) world xy of the point at arc length s, offset n metres to the left."""
        x = self.x_at(s)
        y = self.y(x)
        slope = self.dydx(x)
        norm = np.sqrt(1 + slope**2)
        return np.stack([x - n * slope / norm, y + n / norm], axis=-1)

    def heading(self, s) -> np.ndarray:
        """Yaw (radians) of the direction of travel at arc length s."""
        return np.arctan(self.dydx(self.x_at(s)))

    def lateral(self, x, y) -> np.ndarray:
        """Approximate signed offset n of (x, y) from the curve (exact on straight stretches)."""
        return (np.asarray(y) - self.y(x)) / np.sqrt(1 + self.dydx(x) ** 2)

    def polyline(self, step: float = 0.5) -> np.ndarray:
        """(M, 2) points along the whole curve, every ``step`` metres in x."""
        xs = np.arange(self.x_min, self.x_max + 1e-9, step)
        return np.stack([xs, self.y(xs)], axis=1)
