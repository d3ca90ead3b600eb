"""Planning on a finished cost map: start at the robot, a goal ahead of it, the exact footprint check."""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np

from hybridtrav.layers import FUSED_COST
from hybridtrav.planning.planner import PlannedPath, PlannerConfig, footprint_costs, plan_path


def goal_ahead(grid, pose: tuple[float, float, float], distance: float, config: PlannerConfig,
               layer: Optional[str] = None, acceptable: Optional[Callable[[int, int], bool]] = None,
               tries: int = 400) -> Optional[tuple[int, int]]:
    """The known cell reachable from the robot (8-connected through unblocked cells) nearest to
    ``distance`` metres ahead of ``pose`` = (x, y, yaw); ``acceptable(row, col)`` (e.g. the exact
    footprint check) must hold too, tried on the ``tries`` nearest candidates. ``layer`` defaults to
    ``config.cost_layer``."""
    import cv2

    cost = np.array(grid[layer or config.cost_layer])
    blocked, _ = footprint_costs(cost, grid.resolution, config)
    if not grid.contains_position(pose[0], pose[1]):
        return None
    start = grid.index_of(pose[0], pose[1])
    _, component = cv2.connectedComponents((~blocked).astype(np.uint8), connectivity=8)
    reachable = (component == component[start]) & ~blocked[start]
    candidates = np.argwhere(np.isfinite(cost) & reachable)
    if not len(candidates):
        return None
    x, y, yaw = pose
    target = (x + distance * math.cos(yaw), y + distance * math.sin(yaw))
    x0, y0 = grid.position_of(0, 0)
    xs = x0 + grid.resolution * candidates[:, 1]
    ys = y0 + grid.resolution * candidates[:, 0]
    order = np.argsort((xs - target[0]) ** 2 + (ys - target[1]) ** 2)[:tries]
    for index in order:
        row, col = int(candidates[index, 0]), int(candidates[index, 1])
        if acceptable is None or acceptable(row, col):
            return row, col
    return None


def footprint_predicate(grid, footprint_checker, layer: str = FUSED_COST) -> Callable[[int, int, float], bool]:
    """``ok(row, col, yaw)``: the robot's exact footprint at that cell is not lethal."""

    def ok(row: int, col: int, yaw: float) -> bool:
        x, y = grid.position_of(row, col)
        return not footprint_checker.check(grid, (x, y, yaw), cost_layer=layer).lethal

    return ok


def plan_on_grid(grid, start_xy: tuple[float, float], goal_cell: tuple[int, int], config: PlannerConfig,
                 footprint_checker=None, layer: Optional[str] = None) -> Optional[PlannedPath]:
    """A* on ``layer`` of ``grid`` from the cell at ``start_xy`` to ``goal_cell``; every pose of the
    result is re-checked with ``footprint_checker`` (the robot's exact footprint) when given."""
    layer = layer or config.cost_layer
    start = grid.index_of(*start_xy)
    footprint_ok = footprint_predicate(grid, footprint_checker, layer) if footprint_checker is not None else None
    return plan_path(np.array(grid[layer]), grid.resolution, start, goal_cell, config,
                     position_of=grid.position_of, footprint_ok=footprint_ok)
