"""Geometric traversability t_g (slope, roughness, step height): eq. 4 of the seed paper.

``GeometricTraversability(config).compute(grid_map)`` adds the layers ``slope`` (radians),
``roughness`` (metres), ``step_height`` (metres) and ``geometric_cost`` in [0, 1] to a
``hybridtrav.GridMap`` that has an ``elevation`` layer. Eq. 4 of "Hybrid Terrain Traversability
Analysis in Off-road Environments" weighs the three against the robot's critical values; the
computation is the C++ core (docs/geometry.md). The values come from a robot preset (geometry/robots.py).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from hybridtrav.layers import ELEVATION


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


def check_step_ground_share(share: Any) -> float:
    """The step's ground share g in (0, 1] as a float (ValueError naming the value otherwise)."""
    if isinstance(share, bool) or not (0.0 < float(share) <= 1.0):
        raise ValueError(f"step_ground_share must lie in (0, 1], got {share}")
    return float(share)


def _geometric_config(config: Any) -> GeometricTraversabilityConfig:
    from hybridtrav.geometry.robots import RobotPreset, load_robot_preset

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

    def compute(self, grid_map: Any, elevation_layer: str = ELEVATION) -> Any:
        """Add (or overwrite) ``slope``, ``roughness``, ``step_height``, ``geometric_cost``.

        Raises TypeError for anything but a ``hybridtrav.GridMap`` and KeyError when the map has
        no ``elevation_layer``. Returns the same map, for chaining.
        """
        from hybridtrav import _core

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        _core.compute_geometric_traversability(grid_map, self._core_config, elevation_layer)
        return grid_map

    def compute_uncertainty(self, grid_map: Any, bounds_sigma_factor: float = 2.0, *,
                            lethal_event: str = "filter_windows", step_ground_share: float = 1.0) -> Any:
        """Add the exceedance probabilities of slope, roughness and step, ``geometric_lethal_probability``
        and ``geometric_safe_cost`` (C++ geometric_uncertainty.hpp; docs/risk.md).

        Needs ``compute`` first and the mapper's ``variance``, ``lower_bound`` and ``upper_bound``
        layers (KeyError naming a missing one); ``bounds_sigma_factor`` is the mapper's
        ``bounds.sigma_factor`` (bounds = elevation -/+ s sigma). ``lethal_event``: ``filter_windows``
        (t_g's three limits over t_g's windows) or ``definition`` (docs/lethal.md's wheel-window step,
        times ``step_ground_share`` in (0, 1], and gentler one-sided slope; what the risk fusion uses).
        Returns the same map.
        """
        from hybridtrav import _core
        from hybridtrav.layers import LOWER_BOUND, ROUGHNESS, SLOPE, STEP_HEIGHT, UPPER_BOUND, VARIANCE

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        for name in (SLOPE, ROUGHNESS, STEP_HEIGHT, VARIANCE, LOWER_BOUND, UPPER_BOUND):
            if name not in grid_map:
                raise KeyError(f"geometric uncertainty needs the layer {name!r} (run compute() on a mapper snapshot "
                               f"first); the map has {list(grid_map.layers)}")
        if not (math.isfinite(bounds_sigma_factor) and bounds_sigma_factor > 0):
            raise ValueError(f"bounds_sigma_factor must be > 0, got {bounds_sigma_factor}")
        events = {"filter_windows": _core.LethalEvent.filter_windows, "definition": _core.LethalEvent.definition}
        if lethal_event not in events:
            raise ValueError(f"lethal_event must be one of {sorted(events)}, got {lethal_event!r}")
        _core.compute_geometric_uncertainty(grid_map, self._core_config, float(bounds_sigma_factor),
                                            lethal_event=events[lethal_event],
                                            step_ground_share=check_step_ground_share(step_ground_share))
        return grid_map
