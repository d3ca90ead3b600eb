"""Planning part of the multi-world evaluation: one planner function, the same start and goal for
every segmenter, and the planned path judged on the *true* cost map.

* start: the robot's cell at the last frame; goal: the cell nearest to ``goal_distance`` ahead of the
  robot that is reachable on the true cost map, seen by the LIDAR (so a map-based planner can know
  it), and whose exact footprint is free on the true map (``planning.goal.goal_ahead``);
* ``true_path``: whether the planner finds a path on the true cost map between them; its cost is
  the optimum the planned path is compared with;
* the planned path (on ``fused_cost``) is re-costed on the true map with the planner's own step cost
  (``distance * (1 + cost_weight * mean true cost under the footprint)``), and its points on truly
  lethal cells are counted.

The planner is a function ``plan(grid, layer, start_xy, goal_cell) -> (PlannedPath | None, reason)``;
``python_planner`` wraps today's Python A*. When the C++ footprint planner lands, pass a function
with the same signature to ``evaluate_worlds(plan=...)`` (or change the default here).
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np

GOAL_DISTANCE_M = 15.0
PlanFunction = Callable[..., tuple]


def python_planner(config) -> PlanFunction:
    """Today's planner: disc A* on the layer, then the exact footprint re-check of every pose."""
    from hybridtrav.pipeline.build import make_footprint_checker
    from hybridtrav.planning.planner import PlannerConfig, footprint_costs
    from hybridtrav.planning.goal import plan_on_grid

    settings = PlannerConfig(**config.planner.model_dump())
    checker = make_footprint_checker(config)

    def plan(grid, layer: str, start_xy, goal_cell):
        blocked, _ = footprint_costs(np.array(grid[layer]), grid.resolution, settings)
        start = grid.index_of(*start_xy)
        if blocked[start]:
            return None, "start blocked"
        if blocked[tuple(goal_cell)]:
            return None, "goal blocked"
        path = plan_on_grid(grid, start_xy, tuple(goal_cell), settings, checker, layer=layer)
        if path is not None:
            return path, "ok"
        loose = plan_on_grid(grid, start_xy, tuple(goal_cell), settings, None, layer=layer)
        return None, "no path" if loose is None else "rejected by the footprint re-check"

    plan.settings = settings
    plan.checker = checker
    return plan


def _set_layer(grid, name: str, values: np.ndarray) -> None:
    if name not in grid:
        grid.add_layer(name)
    grid[name] = values.astype(np.float32)


def true_cost_of_path(cells: np.ndarray, resolution: float, mean_true: np.ndarray, cost_weight: float) -> float:
    """The planner's step cost summed along ``cells`` (row, col) with the true mean footprint cost."""
    total = 0.0
    for (r0, c0), (r1, c1) in zip(cells[:-1], cells[1:]):
        step = resolution * math.hypot(int(r1) - int(r0), int(c1) - int(c0))
        total += step * (1.0 + cost_weight * float(mean_true[r1, c1]))
    return total


def plan_world(grid, T_map_lidar: np.ndarray, on_grid: dict, truth, config, plan: PlanFunction,
               goal_distance: float = GOAL_DISTANCE_M) -> dict:
    """Plan on the map and on the truth between the same start and goal; the figures of the docstring."""
    from hybridtrav.pipeline.outputs import robot_pose_2d
    from hybridtrav.planning.planner import PlannerConfig, footprint_costs
    from hybridtrav.planning.goal import footprint_predicate, goal_ahead

    settings = getattr(plan, "settings", None) or PlannerConfig(**config.planner.model_dump())
    true_cost = on_grid["cost"].astype(np.float32)
    seen = np.isfinite(np.array(grid["geometric_cost"]))
    _set_layer(grid, "true_cost", true_cost)
    _set_layer(grid, "true_cost_seen", np.where(seen, true_cost, np.nan))
    pose = robot_pose_2d(T_map_lidar)
    checker = getattr(plan, "checker", None)
    acceptable = None
    if checker is not None:
        ok = footprint_predicate(grid, checker, layer="true_cost")
        acceptable = lambda r, c: ok(r, c, pose[2])  # noqa: E731
    row: dict = {"status": "no goal", "true_path": False, "true_reason": "no goal", "goal_xy": None,
                 "length_m": None, "cost_ratio": None, "points_on_true_lethal": None, "poses_blocked_on_truth": None}
    if not grid.contains_position(pose[0], pose[1]):
        row["status"] = row["true_reason"] = "robot outside the map"
        return row
    goal = goal_ahead(grid, pose, goal_distance, settings, layer="true_cost_seen", acceptable=acceptable)
    if goal is None:
        return row
    row["goal_xy"] = [float(v) for v in grid.position_of(*goal)]
    optimal, row["true_reason"] = plan(grid, "true_cost", pose[:2], goal)
    row["true_path"] = optimal is not None
    path, row["status"] = plan(grid, "fused_cost", pose[:2], goal)
    if path is None:
        return row
    blocked_true, mean_true = footprint_costs(true_cost, grid.resolution, settings)
    cells = np.asarray(path.cells)
    row["length_m"] = float(path.length)
    row["points_on_true_lethal"] = int(on_grid["lethal"][cells[:, 0], cells[:, 1]].sum())
    row["poses_blocked_on_truth"] = int(blocked_true[cells[:, 0], cells[:, 1]].sum())
    if optimal is not None:
        planned = true_cost_of_path(cells, grid.resolution, mean_true, settings.cost_weight)
        best = true_cost_of_path(np.asarray(optimal.cells), grid.resolution, mean_true, settings.cost_weight)
        row["cost_ratio"] = planned / best if best > 0 else None
    return row
