"""Bellone's traversability functions on a GridMap, and the UPD on raw point clouds.

Methods (each a membership T in [0, 1], 1 = traversable, turned into a cost 1 - T by the one
function ``cost_from_traversability``): ``binary`` (eq. 10), ``elevation`` (eq. 12),
``roughness_index`` (eqs. 13-14, over the robot footprint) and ``upd`` (eqs. 15-17; T = zeta, see
docs/geometry.md for why not 1 - zeta). The work is done in the C++ core.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from hybridtrav.geometry.robots import (
    BelloneSettings,
    FootprintConfig,
    RobotPreset,
    UpdSettings,
    load_robot_preset,
)
from hybridtrav.layers import ELEVATION

BelloneMethod = Literal["binary", "elevation", "roughness_index", "upd"]
METHODS: tuple[str, ...] = ("binary", "elevation", "roughness_index", "upd")


def cost_from_traversability(traversability: Any) -> Any:
    """The one conversion of a traversability score T (1 = traversable) into a cost (1 = lethal).

    cost = 1 - T clipped to [0, 1]; NaN (unknown) stays NaN. Works on floats and arrays.
    """
    from hybridtrav import _core

    return _core.cost_from_traversability(np.asarray(traversability, dtype=np.float32))


def _upd_core(settings: UpdSettings) -> Any:
    from hybridtrav import _core

    core = _core.UpdConfig()
    core.voxel_size = settings.voxel_size
    core.normal_radius = settings.normal_radius
    core.descriptor_radius = settings.descriptor_radius
    core.orient_to_viewpoint = settings.orient_to_viewpoint
    core.viewpoint = np.asarray(settings.viewpoint, dtype=np.float64)
    core.validate()
    return core


def unevenness_point_descriptor(points: np.ndarray, settings: UpdSettings | None = None) -> Any:
    """UPD of a raw cloud: an (N, 3) float32 array of finite points (metres).

    Returns a ``hybridtrav._core.UpdResult`` with ``points`` (after the optional voxel-grid
    downsampling), ``normals``, ``zeta`` = |sum of normals| / k (1 = even), ``theta`` (radians,
    the mean surface inclination) and ``neighbours`` k. Raises TypeError for a wrong dtype and
    ValueError for a wrong shape or a NaN point (naming its index).
    """
    from hybridtrav import _core

    return _core.compute_upd(points, _upd_core(settings or UpdSettings()))


class BelloneTraversability:
    """Bellone's traversability functions for one robot, as cost layers of a GridMap.

    ``preset`` is a RobotPreset, a preset name or YAML path (its ``bellone``, ``footprint`` and
    ``upd`` sections are used), or None for the defaults.
    """

    def __init__(self, preset: RobotPreset | str | None = None) -> None:
        if preset is None:
            preset = RobotPreset(name="default")
        elif not isinstance(preset, RobotPreset):
            preset = load_robot_preset(preset)
        self.preset = preset
        self._core_config = self._bellone_core(preset.bellone, preset.footprint)

    @staticmethod
    def _bellone_core(settings: BelloneSettings, footprint: FootprintConfig) -> Any:
        from hybridtrav import _core

        core = _core.BelloneConfig()
        for name, value in settings.model_dump().items():
            setattr(core, name, value)
        core.footprint_length, core.footprint_width = footprint.extent()
        core.validate()
        return core

    def compute(
        self, grid_map: Any, method: BelloneMethod, elevation_layer: str = ELEVATION
    ) -> Any:
        """Write ``<method>_cost`` (plus ``roughness_index`` in metres for that method).

        ``upd`` reads the ``upd_zeta``/``upd_theta`` layers written by ``rasterize_upd``. Raises
        ValueError for an unknown method and KeyError for a missing input layer.
        """
        from hybridtrav import _core

        if method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {method!r}")
        _core.compute_bellone_cost(grid_map, method, self._core_config, elevation_layer)
        return grid_map

    def rasterize_upd(self, grid_map: Any, points_in_map: np.ndarray) -> Any:
        """UPD of a map-frame cloud, rasterised into ``upd_zeta``, ``upd_theta`` and ``upd_cost``.

        Each cell gets the mean zeta and theta of the (downsampled) points that fall in it; cells
        without points stay unknown. Returns the UpdResult.
        """
        from hybridtrav import _core

        upd = unevenness_point_descriptor(points_in_map, self.preset.upd)
        _core.rasterize_upd(grid_map, upd, self._core_config)
        return upd
