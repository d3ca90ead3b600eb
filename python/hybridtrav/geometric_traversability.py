"""Geometric traversability t_g (slope, roughness, step height) and the robot presets it uses.

``GeometricTraversability(config).compute(grid_map)`` adds the layers ``slope`` (radians),
``roughness`` (metres), ``step_height`` (metres) and ``geometric_cost`` in [0, 1] to a
``hybridtrav.GridMap`` that has an ``elevation`` layer (seed paper eq. 4; the computation is the C++
core, see docs/geometry.md). Robot presets (critical values, weights, radii, footprint, Bellone and
UPD parameters, footprint-check policy) are YAML files under ``hybridtrav/config/robots``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, model_validator

PRESET_DIR = Path(__file__).resolve().parent / "config" / "robots"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class GeometricTraversabilityConfig(_Strict):
    """Robot-specific parameters of t_g = w1 s/s_crit + w2 r/r_crit + w3 h/h_crit (1 past any limit).

    Angles in radians, lengths in metres. Radii are those of the plane fit (slope, roughness) and
    of the two step windows; each becomes the odd square window closest in area to its disc.
    """

    critical_slope: float = Field(0.5236, gt=0, lt=math.pi / 2, description="s_crit, rad")
    critical_roughness: float = Field(0.05, gt=0, description="r_crit, m")
    critical_step: float = Field(0.2, gt=0, description="h_crit, m")
    weight_slope: float = Field(0.4, ge=0, le=1)
    weight_roughness: float = Field(0.3, ge=0, le=1)
    weight_step: float = Field(0.3, ge=0, le=1)
    plane_fit_radius: float = Field(0.3, gt=0)
    step_first_radius: float = Field(0.1, gt=0)
    step_second_radius: float = Field(0.4, gt=0)
    step_critical_cells: int = Field(12, ge=1)
    step_count_ratio: float = Field(1.0, gt=0, le=1)
    min_valid_fraction: float = Field(0.5, gt=0, le=1)

    @model_validator(mode="after")
    def _weights_sum_to_one(self) -> GeometricTraversabilityConfig:
        total = self.weight_slope + self.weight_roughness + self.weight_step
        if abs(total - 1.0) > 1e-6:
            raise ValueError(f"weights (slope, roughness, step) must sum to 1, got {total:.6g}")
        return self

    def to_core(self) -> Any:
        """The equivalent ``hybridtrav._core.GeometricConfig``."""
        from hybridtrav import _core

        core = _core.GeometricConfig()
        for name, value in self.model_dump().items():
            setattr(core, name, value)
        core.validate()
        return core


class FootprintConfig(_Strict):
    """Robot footprint in the body frame (x forward, y left): a rectangle, a circle or a polygon."""

    shape: Literal["rectangle", "circle", "polygon"] = "rectangle"
    length: float = Field(1.0, gt=0, description="rectangle, along x, m")
    width: float = Field(1.0, gt=0, description="rectangle, along y, m")
    radius: float = Field(0.5, gt=0, description="circle, m")
    vertices: list[tuple[float, float]] | None = None

    @model_validator(mode="after")
    def _polygon_has_vertices(self) -> FootprintConfig:
        if self.shape == "polygon" and (self.vertices is None or len(self.vertices) < 3):
            raise ValueError("a polygon footprint needs at least 3 vertices")
        return self

    def extent(self) -> tuple[float, float]:
        """(length, width) of the axis-aligned box the roughness index uses."""
        if self.shape == "rectangle":
            return self.length, self.width
        if self.shape == "circle":
            return 2 * self.radius, 2 * self.radius
        xs = [v[0] for v in self.vertices or []]
        ys = [v[1] for v in self.vertices or []]
        return max(xs) - min(xs), max(ys) - min(ys)

    def to_core(self) -> Any:
        """The equivalent ``hybridtrav._core.Footprint``."""
        import numpy as np

        from hybridtrav import _core

        if self.shape == "rectangle":
            return _core.Footprint.rectangle(self.length, self.width)
        if self.shape == "circle":
            return _core.Footprint.circle(self.radius)
        return _core.Footprint.polygon(np.asarray(self.vertices, dtype=np.float64))


class BelloneSettings(_Strict):
    """Parameters of Bellone's functions (binary, elevation, roughness index, UPD membership)."""

    z_max: float = Field(0.3, gt=0)
    reference_height: float = 0.0
    b_max: float = Field(0.05, gt=0)
    min_valid_fraction: float = Field(0.5, gt=0, le=1)
    zeta_min: float = Field(0.0, ge=0, lt=1)
    theta_max: float = Field(0.5236, gt=0, le=math.pi)


class UpdSettings(_Strict):
    """Unevenness point descriptor: voxel downsampling, normal and descriptor radii, orientation."""

    voxel_size: float = Field(0.1, ge=0)
    normal_radius: float = Field(0.3, gt=0)
    descriptor_radius: float = Field(0.5, gt=0)
    orient_to_viewpoint: bool = False
    viewpoint: tuple[float, float, float] = (0.0, 0.0, 0.0)


class FootprintCheckSettings(_Strict):
    """Unknown-cell policy of the footprint check (see docs/geometry.md)."""

    unknown_policy: Literal["lethal", "ignore", "fixed_cost"] = "ignore"
    unknown_cost: float = Field(0.5, ge=0, le=1)
    max_unknown_fraction: float = Field(0.5, ge=0, le=1)
    lethal_cost: float = Field(1.0, gt=0, le=1)


class RobotPreset(_Strict):
    """Everything robot-specific the geometry needs, as loaded from one YAML file."""

    name: str
    description: str = ""
    geometric: GeometricTraversabilityConfig = GeometricTraversabilityConfig()
    footprint: FootprintConfig = FootprintConfig()
    bellone: BelloneSettings = BelloneSettings()
    upd: UpdSettings = UpdSettings()
    footprint_check: FootprintCheckSettings = FootprintCheckSettings()


def robot_preset_names() -> list[str]:
    """Names of the shipped robot presets (``hybridtrav/config/robots/<name>.yaml``)."""
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


def load_robot_preset(name_or_path: str | Path) -> RobotPreset:
    """Load a shipped preset by name (e.g. ``"warthog"``) or any preset YAML file by path.

    Raises FileNotFoundError naming the known presets when neither exists, TypeError when the file
    is not a YAML mapping, and ValueError (pydantic's ValidationError) naming the bad field.
    """
    path = Path(name_or_path)
    if not path.suffix:
        path = PRESET_DIR / f"{name_or_path}.yaml"
    if not path.is_file():
        raise FileNotFoundError(
            f"robot preset {str(name_or_path)!r} not found (looked for {path}); "
            f"shipped presets: {robot_preset_names()}"
        )
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict):
        raise TypeError(f"robot preset {path} must be a YAML mapping, got {type(data).__name__}")
    return RobotPreset.model_validate(data)


def _geometric_config(config: Any) -> GeometricTraversabilityConfig:
    if config is None:
        return GeometricTraversabilityConfig()
    if isinstance(config, GeometricTraversabilityConfig):
        return config
    if isinstance(config, RobotPreset):
        return config.geometric
    if isinstance(config, (str, Path)):
        return load_robot_preset(config).geometric
    if isinstance(config, dict):
        return GeometricTraversabilityConfig.model_validate(config)
    raise TypeError(
        "config must be a GeometricTraversabilityConfig, RobotPreset, preset name/path or dict, "
        f"got {type(config).__name__}"
    )


class GeometricTraversability:
    """Slope, roughness, step height and the geometric cost t_g of an elevation map.

    ``config`` is a GeometricTraversabilityConfig, a RobotPreset, a preset name or YAML path, a
    dict of config fields, or None for the defaults. ``compute`` runs in C++ (single thread,
    O(1) per cell whatever the radii) and releases the GIL.
    """

    def __init__(self, config: Any = None) -> None:
        self.config = _geometric_config(config)
        self._core_config = self.config.to_core()

    def compute(self, grid_map: Any, elevation_layer: str = "elevation") -> Any:
        """Add (or overwrite) ``slope``, ``roughness``, ``step_height``, ``geometric_cost``.

        Raises TypeError for anything but a ``hybridtrav.GridMap`` and KeyError when the map has
        no ``elevation_layer``. Returns the same map, for chaining.
        """
        from hybridtrav import _core

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        _core.compute_geometric_traversability(grid_map, self._core_config, elevation_layer)
        return grid_map
