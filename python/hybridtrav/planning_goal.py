"""Planning on a finished cost map: start at the robot, a goal ahead of it, the exact footprint check."""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from hybridtrav.planning import PlannedPath, PlannerConfig, footprint_costs, plan_path


def goal_ahead(grid, pose: tuple[float, float, float], distance: float, config: PlannerConfig,
               layer: str = "fused_cost") -> Optional[tuple[int, int]]:
    """The drivable known cell nearest to ``distance`` metres ahead of ``pose`` = (x, y, yaw)."""
    cost = np.array(grid[layer])
    blocked, _ = footprint_costs(cost, grid.resolution, config)
    candidates = np.argwhere(np.isfinite(cost) & ~blocked)
    if not len(candidates):
        return None
    x, y, yaw = pose
    target = (x + distance * math.cos(yaw), y + distance * math.sin(yaw))
    x0, y0 = grid.position_of(0, 0)
    xs = x0 + grid.resolution * candidates[:, 1]
    ys = y0 + grid.resolution * candidates[:, 0]
    best = int(np.argmin((xs - target[0]) ** 2 + (ys - target[1]) ** 2))
    return int(candidates[best, 0]), int(candidates[best, 1])


def plan_on_grid(grid, start_xy: tuple[float, float], goal_cell: tuple[int, int], config: PlannerConfig,
                 footprint_checker=None, layer: str = "fused_cost") -> Optional[PlannedPath]:
    """A* on ``layer`` of ``grid`` from the cell at ``start_xy`` to ``goal_cell``; every pose of the
    result is re-checked with ``footprint_checker`` (the robot's exact footprint) when given."""
    start = grid.index_of(*start_xy)

    def footprint_ok(row: int, col: int, yaw: float) -> bool:
        if footprint_checker is None:
            return True
        x, y = grid.position_of(row, col)
        return not footprint_checker.check(grid, (x, y, yaw), cost_layer=layer).lethal

    return plan_path(np.array(grid[layer]), grid.resolution, start, goal_cell, config,
                     position_of=grid.position_of, footprint_ok=footprint_ok)
