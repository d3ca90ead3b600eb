"""Robot presets: everything robot-specific the geometry and the planner need (footprint, critical values,
Bellone, UPD, turning radius).

A preset is one YAML file under ``hybridtrav/config/robots`` (found by ``config.loading.shipped_config``),
or any file of that shape given by path.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import Field, model_validator

from hybridtrav.config.loading import shipped_config
from hybridtrav.geometry.traversability import GeometricTraversabilityConfig, _Strict

PRESET_DIR = shipped_config("robots")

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
    min_turning_radius: float = Field(1.0, gt=0, allow_inf_nan=False,
                                      description="m: the tightest arc the planner drives")
    turn_in_place: bool = Field(True, description="skid-steer: may turn on the spot")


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
