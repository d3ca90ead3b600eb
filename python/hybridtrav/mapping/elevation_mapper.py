"""Probabilistic robot-centric elevation mapping: the Python face of the C++ ElevationMapper.

``ElevationMapper(config)`` takes an :class:`ElevationMapperConfig`, a dict of the same fields, or
the path of a YAML file (missing fields take the defaults of ``config/mapper.yaml``). The sensor
noise model is a mapping or the name of a preset in ``config/sensors/`` (``ouster_os1_64``,
``velodyne_vlp32c``, ``kinect_v1``, ``realsense_d435``). The policies (what is kept out of view,
multi-height handling, visibility clean-up, confidence bounds) are in docs/elevation_mapping.md.

Threads: ``integrate``, ``predict`` and ``move_to`` release the GIL while the C++ core works; any
number of threads may read ``.map`` meanwhile. ``.map`` is a *copy* taken under the core's lock
(with ``lower_bound``, ``upper_bound`` and ``fused_elevation`` computed on the copy), so it is always
a consistent map and writing to it never changes the mapper.
"""

from __future__ import annotations

import os
from typing import Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, field_validator

from hybridtrav.config.loading import shipped_config

SENSOR_PRESETS = ("ouster_os1_64", "velodyne_vlp32c", "kinect_v1", "realsense_d435")


def _config_text(*parts: str) -> str:
    return shipped_config(*parts).read_text(encoding="utf-8")


def load_sensor_preset(name: str) -> dict[str, Any]:
    """The noise parameters of a shipped sensor preset, by name (KeyError lists the known names)."""
    if name not in SENSOR_PRESETS:
        raise KeyError(f"unknown sensor preset {name!r}; presets are {list(SENSOR_PRESETS)}")
    return yaml.safe_load(_config_text("sensors", f"{name}.yaml"))


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


class SensorNoise(_Section):
    """Sensor noise model (see docs/elevation_mapping.md for the formulas); each type reads its own fields."""

    type: Literal["perfect", "laser", "stereo", "structured_light"] = "laser"
    range_sigma: float = Field(0.02, ge=0.0)
    range_sigma_per_metre: float = Field(0.0, ge=0.0)
    beam_constant: float = Field(0.0, ge=0.0)
    beam_angle: float = Field(0.0, ge=0.0)
    normal_a: float = Field(0.0012, ge=0.0)
    normal_b: float = Field(0.0019, ge=0.0)
    normal_c: float = Field(0.4, ge=0.0)
    lateral_factor: float = Field(0.0, ge=0.0)
    focal_length_px: float = Field(0.0, ge=0.0)
    baseline: float = Field(0.0, ge=0.0)
    disparity_sigma_px: float = Field(0.0, ge=0.0)


class Preprocessing(_Section):
    """Which points are used: range limits, height band relative to the sensor, NaN rows, voxel filter."""

    min_range: float = Field(0.5, ge=0.0)
    max_range: float = Field(60.0, gt=0.0)
    min_height: float = -1.0e9
    max_height: float = 1.0e9
    voxel_size: float = Field(0.0, ge=0.0)
    drop_nonfinite: bool = True


class Fusion(_Section):
    """Kalman fusion, Mahalanobis gate, multi-height inflation and variance limits."""

    slope_prior: float = Field(0.1, ge=0.0)
    min_variance: float = Field(1.0e-6, gt=0.0)
    max_variance: float = Field(1.0e4, gt=0.0)
    mahalanobis_threshold: float = Field(2.5, gt=0.0)
    multi_height_noise: float = Field(1.0e-4, ge=0.0)
    multi_height_scans: int = Field(3, ge=1)
    min_horizontal_variance: float = -1.0
    max_horizontal_variance: float = Field(0.5, gt=0.0)


class Motion(_Section):
    """Motion update: pose covariances are multiplied by ``covariance_scale``."""

    covariance_scale: float = Field(1.0, ge=0.0)


class Cleanup(_Section):
    """Visibility clean-up along subsampled rays."""

    enabled: bool = True
    ray_stride: int = Field(16, ge=1)
    sigma_factor: float = Field(3.0, ge=0.0)
    height_margin: float = Field(0.05, ge=0.0)
    end_margin_cells: float = Field(1.0, ge=0.0)
    block_cells: int = Field(8, ge=1, le=64)


class Bounds(_Section):
    """Confidence bounds: envelope of h -/+ sigma_factor sigma over a neighbourhood."""

    sigma_factor: float = Field(2.0, gt=0.0)
    max_radius_cells: int = Field(2, ge=0, le=2)


class ElevationMapperConfig(_Section):
    """All parameters of the elevation mapper, with the defaults of ``config/mapper.yaml``."""

    length_x: float = Field(40.0, gt=0.0)
    length_y: float = Field(40.0, gt=0.0)
    resolution: float = Field(0.1, gt=0.0)
    sensor: SensorNoise = Field(
        default_factory=lambda: SensorNoise(**load_sensor_preset("ouster_os1_64"))
    )
    preprocessing: Preprocessing = Field(default_factory=Preprocessing)
    fusion: Fusion = Field(default_factory=Fusion)
    motion: Motion = Field(default_factory=Motion)
    cleanup: Cleanup = Field(default_factory=Cleanup)
    bounds: Bounds = Field(default_factory=Bounds)

    @field_validator("sensor", mode="before")
    @classmethod
    def _sensor_preset(cls, value: Any) -> Any:
        if isinstance(value, str):
            try:
                return load_sensor_preset(value)
            except KeyError as error:
                raise ValueError(str(error)) from None
        return value

    @classmethod
    def from_yaml(cls, path: str | os.PathLike) -> ElevationMapperConfig:
        """Load a YAML file; fields it leaves out take the defaults. FileNotFoundError if missing."""
        with open(path, encoding="utf-8") as stream:
            try:
                data = yaml.safe_load(stream)
            except yaml.YAMLError as error:  # malformed YAML is a ValueError like any bad value
                raise ValueError(f"{path}: not valid YAML ({error})") from None
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ValueError(  # noqa: TRY004 (a file whose content is wrong: a value error)
                f"{path}: an elevation mapper config must be a YAML mapping, got {type(data).__name__}"
            )
        return cls.model_validate(data)

    @classmethod
    def defaults(cls) -> ElevationMapperConfig:
        """The shipped ``config/mapper.yaml``."""
        return cls.model_validate(yaml.safe_load(_config_text("mapper.yaml")))

    def to_core(self) -> Any:
        """The C++ ``hybridtrav._core.MapperConfig`` with the same values (validated by the core)."""
        from hybridtrav import _core

        core = _core.MapperConfig()
        core.length_x, core.length_y, core.resolution = (
            self.length_x,
            self.length_y,
            self.resolution,
        )
        for section in ("sensor", "preprocessing", "fusion", "motion", "cleanup", "bounds"):
            target = getattr(core, section)
            for key, value in getattr(self, section).model_dump().items():
                setattr(target, key, value)
            setattr(core, section, target)  # pybind11 returns copies of nested structs
        core.validate()
        return core


ConfigLike = ElevationMapperConfig | dict | str | os.PathLike | None


def _as_config(config: ConfigLike) -> ElevationMapperConfig:
    if config is None:
        return ElevationMapperConfig.defaults()
    if isinstance(config, ElevationMapperConfig):
        return config
    if isinstance(config, dict):
        return ElevationMapperConfig.model_validate(config)
    if isinstance(config, (str, os.PathLike)):
        return ElevationMapperConfig.from_yaml(config)
    raise TypeError(
        f"config must be an ElevationMapperConfig, a dict or a YAML path, got {type(config).__name__}"
    )


def _float64_matrix(value: Any, name: str, shape: tuple[int, int]) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{name} must be a numeric {shape[0]}x{shape[1]} array: {error}") from None
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    return np.ascontiguousarray(array)


class ElevationMapper:
    """Robot-centric probabilistic elevation map fed with point clouds (see the module docstring)."""

    def __init__(self, config: ConfigLike = None, center: tuple[float, float] = (0.0, 0.0)) -> None:
        from hybridtrav import _core

        self.config = _as_config(config)
        self._core = _core.ElevationMapper(
            self.config.to_core(), (float(center[0]), float(center[1]))
        )

    def integrate(
        self,
        points: np.ndarray,
        T_map_sensor: np.ndarray,
        pose_covariance: np.ndarray | None = None,
        stamp: float = 0.0,
    ) -> dict[str, int]:
        """Fuse one scan: ``points`` (N, 3) float32 in the sensor frame (any memory layout, see
        docs/bindings.md), ``T_map_sensor`` a 4x4 rigid transform, ``pose_covariance`` an optional 6x6 (x, y, z, roll, pitch, yaw)
        covariance of the sensor pose (its drift since the previous one runs the motion update first;
        roll/pitch add to each point's height variance), ``stamp`` in seconds. Returns what happened
        to the points and cells. A bad argument raises TypeError/ValueError and changes nothing."""
        T = _float64_matrix(T_map_sensor, "T_map_sensor", (4, 4))
        cov = (
            None
            if pose_covariance is None
            else _float64_matrix(pose_covariance, "pose_covariance", (6, 6))
        )
        return self._core.integrate(points, T, cov, float(stamp))

    def predict(self, pose_covariance: np.ndarray, stamp: float) -> None:
        """Motion update to the absolute 6x6 pose covariance ``pose_covariance``: the growth since the
        previous covariance (x, y, z, yaw; clipped to positive semi-definite) inflates the cells'
        vertical and horizontal variances, with the yaw lever arm from the last sensor position."""
        self._core.predict(
            _float64_matrix(pose_covariance, "pose_covariance", (6, 6)), float(stamp)
        )

    def move_to(self, x: float, y: float) -> None:
        """Recentre the map near (x, y) without copying the cells that stay inside (they keep their
        values bit for bit; newly exposed cells are unknown)."""
        self._core.move_to(float(x), float(y))

    def snapshot(self, region: tuple[int, int, int, int] | None = None) -> Any:
        """A consistent copy of the map (a ``GridMap``), bounds computed for ``region`` =
        (row, col, rows, cols) only, or for the whole map when None."""
        return self._core.snapshot(region)

    @property
    def map(self) -> Any:
        """A consistent copy of the whole map with confidence bounds (see ``snapshot``)."""
        return self._core.snapshot(None)

    @property
    def scan_count(self) -> int:
        """Number of scans integrated so far."""
        return self._core.scan_count

    def __repr__(self) -> str:
        c = self.config
        return (
            f"ElevationMapper({c.length_x} m x {c.length_y} m at {c.resolution} m, "
            f"sensor={c.sensor.type}, scans={self.scan_count})"
        )
