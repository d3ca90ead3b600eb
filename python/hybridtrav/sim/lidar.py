"""Simulated spinning LIDARs: Ouster OS1-64 and Velodyne VLP-32C beam patterns, ray cast in a World.

Sensor frame (the simulator's ``lidar`` frame): x forward, y left, z up, origin at the optical
centre. (The real RELLIS-3D Ouster frame has x pointing backwards; the simulator writes its own
``transforms.yaml``, so calibration read from a simulated sequence is always consistent.)
Point order is column-major like RELLIS-3D's Ouster ``.bin``: index = column * beams + beam, beam 0
the highest; column 0 looks along +x and azimuth decreases with the column (clockwise from above).
Points with no return (beyond ``max_range``, sky, dropout) are written as zeros with class 0.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np

from hybridtrav.sim.world import World

# Published VLP-32C vertical angles (degrees), sorted from the highest to the lowest beam.
VLP32C_ELEVATIONS_DEG = (
    15.0,
    10.333,
    7.0,
    4.667,
    3.333,
    2.333,
    1.667,
    1.333,
    1.0,
    0.667,
    0.333,
    0.0,
    -0.333,
    -0.667,
    -1.0,
    -1.333,
    -1.667,
    -2.0,
    -2.333,
    -2.667,
    -3.0,
    -3.333,
    -3.667,
    -4.0,
    -4.667,
    -5.333,
    -6.148,
    -7.254,
    -8.843,
    -11.31,
    -15.639,
    -25.0,
)


@dataclass(frozen=True)
class LidarModel:
    """Beam pattern and noise of a spinning LIDAR: elevations (deg, top first), columns per turn,
    range limits (m), Gaussian range noise sigma (m), dropout probability, per-class reflectivity."""

    name: str
    elevations_deg: tuple[float, ...]
    columns: int
    max_range: float = 120.0
    min_range: float = 0.8
    range_noise: float = 0.02
    dropout: float = 0.0

    def __post_init__(self) -> None:
        if len(self.elevations_deg) < 1 or self.columns < 1:
            raise ValueError(f"{self.name}: need at least one beam and one column")
        if not 0 < self.min_range < self.max_range:
            raise ValueError(
                f"{self.name}: need 0 < min_range < max_range, got {self.min_range}, {self.max_range}"
            )
        if self.range_noise < 0 or not 0 <= self.dropout < 1:
            raise ValueError(f"{self.name}: range_noise must be >= 0 and dropout in [0, 1)")

    @property
    def beams(self) -> int:
        """Number of beams (rows)."""
        return len(self.elevations_deg)

    def with_noise(self, range_noise: float, dropout: float = 0.0) -> LidarModel:
        """A copy with other noise settings."""
        return replace(self, range_noise=range_noise, dropout=dropout)

    def directions(self) -> np.ndarray:
        """(columns * beams, 3) unit ray directions in the sensor frame, in point order (read-only)."""
        return _directions(self.elevations_deg, self.columns)


@lru_cache(maxsize=8)
def _directions(elevations_deg: tuple[float, ...], columns: int) -> np.ndarray:
    el = np.radians(np.asarray(elevations_deg))
    az = -2.0 * np.pi * np.arange(columns) / columns
    a, e = np.meshgrid(az, el, indexing="ij")  # (columns, beams)
    d = np.stack([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)], axis=-1).reshape(-1, 3)
    d.flags.writeable = False
    return d


def os1_64(**overrides) -> LidarModel:
    """Ouster OS1-64: 64 beams uniformly over +16.6..-16.6 deg, 2048 columns, 120 m."""
    base = LidarModel("OS1-64", tuple(np.linspace(16.6, -16.6, 64).tolist()), 2048, max_range=120.0)
    return replace(base, **overrides)


def vlp_32c(**overrides) -> LidarModel:
    """Velodyne VLP-32C: 32 beams on the published non-uniform table (+15..-25 deg), 1800 columns
    (0.2 deg at 10 Hz), 200 m."""
    base = LidarModel("VLP-32C", VLP32C_ELEVATIONS_DEG, 1800, max_range=200.0, min_range=1.0)
    return replace(base, **overrides)


@dataclass
class LidarScan:
    """One scan: xyz (N, 3) float32 in the sensor frame (zeros = no return), intensity (N,) float32,
    label (N,) uint16 raw class ids (0 = no return), valid (N,) bool, range (N,) float32."""

    xyz: np.ndarray
    intensity: np.ndarray
    label: np.ndarray
    valid: np.ndarray
    range: np.ndarray


# Rough reflectivity per raw class, so intensity carries some meaning (0..1 before range falloff).
_REFLECTIVITY = {3: 0.45, 4: 0.4, 19: 0.45, 1: 0.3, 33: 0.2, 10: 0.15, 23: 0.35, 6: 0.02, 31: 0.05}
_REFLECTIVITY_LUT = np.full(256, 0.3)
for _raw, _value in _REFLECTIVITY.items():
    _REFLECTIVITY_LUT[_raw] = _value


def scan(
    world: World, model: LidarModel, t_world_lidar: np.ndarray, rng: np.random.Generator
) -> LidarScan:
    """Cast one full scan of ``model`` from the pose ``t_world_lidar`` (4x4) and return a :class:`LidarScan`.

    Range noise is Gaussian with sigma ``model.range_noise`` along each ray; each beam drops out with
    probability ``model.dropout``; returns closer than ``min_range`` are discarded.
    """
    t_world_lidar = np.asarray(t_world_lidar, dtype=np.float64)
    if t_world_lidar.shape != (4, 4):
        raise ValueError(f"t_world_lidar must be a 4x4 matrix, got shape {t_world_lidar.shape}")
    d_sensor = model.directions()
    d_world = d_sensor @ t_world_lidar[:3, :3].T
    hits = world.raycast(
        t_world_lidar[:3, 3], d_world, model.max_range, grid=(model.columns, model.beams)
    )
    n = len(d_sensor)
    noise = rng.standard_normal(n) * model.range_noise if model.range_noise > 0 else np.zeros(n)
    drop = rng.uniform(size=n) < model.dropout if model.dropout > 0 else np.zeros(n, dtype=bool)
    r = hits.t + noise
    valid = hits.hit & ~drop & (r >= model.min_range) & (r <= model.max_range)
    r = np.where(valid, r, 0.0)
    xyz = (d_sensor * r[:, None]).astype(np.float32)
    cos_inc = np.abs(np.einsum("ij,ij->i", hits.normal, d_world))
    intensity = np.where(
        valid,
        _REFLECTIVITY_LUT[hits.class_id] * (0.3 + 0.7 * cos_inc) / (1.0 + 0.01 * r) * 0.01,
        0.0,
    )
    label = np.where(valid, hits.class_id, 0).astype(np.uint16)
    return LidarScan(xyz, intensity.astype(np.float32), label, valid, r.astype(np.float32))
