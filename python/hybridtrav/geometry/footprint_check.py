"""Footprint check: is a robot pose on a cost layer lethal, and how costly is it?

A pose is lethal when any cell under the footprint is lethal (cost >= ``lethal_cost``); otherwise
it gets the mean and maximum cost of those cells. Unknown cells (NaN, or beyond the map edge)
follow the preset's policy: ``lethal`` (any unknown cell is lethal), ``ignore`` (left out of the
mean and max) or ``fixed_cost`` (counted as ``unknown_cost``); with every policy the pose is
lethal when more than ``max_unknown_fraction`` of its cells are unknown.
"""

from __future__ import annotations

from typing import Any

from hybridtrav.geometry.robots import (
    FootprintCheckSettings,
    FootprintConfig,
    RobotPreset,
    load_robot_preset,
)
from hybridtrav.layers import GEOMETRIC_COST


class FootprintChecker:
    """Checks poses (x, y, yaw) of one robot footprint against a cost layer."""

    def __init__(
        self,
        footprint: FootprintConfig | RobotPreset | str,
        settings: FootprintCheckSettings | None = None,
    ) -> None:
        if isinstance(footprint, str):
            footprint = load_robot_preset(footprint)
        if isinstance(footprint, RobotPreset):
            settings = settings or footprint.footprint_check
            footprint = footprint.footprint
        if not isinstance(footprint, FootprintConfig):
            raise TypeError(
                f"footprint must be a FootprintConfig or RobotPreset, got {type(footprint).__name__}"
            )
        self.footprint = footprint
        self.settings = settings or FootprintCheckSettings()
        self._core_footprint = footprint.to_core()
        self._core_config = self._config_core(self.settings)

    @staticmethod
    def _config_core(settings: FootprintCheckSettings) -> Any:
        from hybridtrav import _core

        core = _core.FootprintCheckConfig()
        for name, value in settings.model_dump().items():
            setattr(core, name, value)
        core.validate()
        return core

    def check(
        self, grid_map: Any, pose: tuple[float, float, float], cost_layer: str = GEOMETRIC_COST
    ) -> Any:
        """``FootprintCheckResult`` (lethal, mean_cost, max_cost, cells, unknown_cells,
        unknown_fraction, reason) of the footprint at ``pose`` = (x, y, yaw) in the map frame.
        Raises KeyError for a missing layer and ValueError for a non-finite pose."""
        from hybridtrav import _core

        return _core.check_footprint(
            grid_map, cost_layer, tuple(pose), self._core_footprint, self._core_config
        )
