"""Planning part of the multi-world evaluation: one planner function, the same start and goal for
every segmenter, and the planned path judged on the *true* cost map.

* start: the robot's cell at the last frame; goal: the cell nearest to ``goal_distance`` ahead of the
  robot that is reachable on the true cost map, seen by the LIDAR (so a map-based planner can know
  it), and whose exact footprint is free on the true map (``planning.goal.goal_ahead``);
* ``true_path``: whether the planner finds a path on the true cost map between them; its cost is
  the optimum the planned path is compared with;
* ``cost_ratio_known``: the same ratio against the optimum planned on the true costs of the cells the
  map knows (a finite ``fused_cost``; the others unknown, as on the map): the issue's optimum may
  cross ground the robot never saw, which no planner on the map may drive through; this one
  separates the search's and the map's costs' share of the excess from the map's coverage
  (reported beside, not instead);
* the planned path (on ``fused_cost``) and the optimal one are both re-costed on the true map with the
  planner's own step cost (``distance * (1 + cost_weight * mean true cost under the oriented
  footprint)``, ``true_cost_of_poses``), and the planned path's points on truly lethal cells are
  counted.

The planner is a function ``plan(grid, layer, start_pose, goal_xy) -> PlanOutcome``;
``footprint_planner`` is the C++ state-lattice planner with the robot's oriented footprint
(planning/planner.py). The optimum on the true map is planned with ``heuristic_weight`` 1 (A*, not
weighted A*), the map's path with the configured settings.
"""

from __future__ import annotations

import math
from typing import Callable, Optional

import numpy as np

GOAL_DISTANCE_M = 15.0
PlanFunction = Callable[..., "PlanOutcome"]  # noqa: F821


def footprint_planner(config, **overrides) -> PlanFunction:
    """The state-lattice planner with the configured settings (``overrides`` replace some)."""
    from hybridtrav.planning.planner import plan_on_grid

    settings = config.planner.model_copy(update=overrides) if overrides else config.planner

    def plan(grid, layer: str, start_pose, goal_xy):
        return plan_on_grid(grid, layer, tuple(start_pose), tuple(goal_xy), settings)

    plan.settings = settings
    return plan


def _set_layer(grid, name: str, values: np.ndarray) -> None:
    if name not in grid:
        grid.add_layer(name)
    grid[name] = values.astype(np.float32)


def true_cost_of_poses(positions: np.ndarray, mean_costs: np.ndarray, cost_weight: float) -> float:
    """The planner's step cost summed along ``positions`` (N, 2): each step's length times
    ``1 + cost_weight * mean_costs[i]`` of the pose it reaches."""
    steps = np.hypot(*np.diff(np.asarray(positions, dtype=np.float64), axis=0).T)
    return float(np.sum(steps * (1.0 + cost_weight * np.asarray(mean_costs, dtype=np.float64)[1:])))


def footprint_means(grid, true_cost: np.ndarray, poses: np.ndarray, settings) -> tuple[np.ndarray, np.ndarray]:
    """Per pose (x, y, yaw): the mean true cost under the oriented footprint (unknown cells at
    ``unknown_cost``) and whether a truly lethal cell lies under it."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=np.float64) * 0.5 * np.array(
        [settings.footprint_length, settings.footprint_width])
    means, lethal = np.zeros(len(poses)), np.zeros(len(poses), dtype=bool)
    for i, (x, y, yaw) in enumerate(poses):
        c, s = math.cos(yaw), math.sin(yaw)
        corners = half @ np.array([[c, s], [-s, c]]) + np.array([x, y])
        cells = np.asarray(grid.cells_in_polygon(corners))
        if not len(cells):
            continue
        values = true_cost[cells[:, 0], cells[:, 1]]
        filled = np.where(np.isfinite(values), values, settings.unknown_cost)
        means[i], lethal[i] = float(filled.mean()), bool((filled >= settings.lethal_cost).any())
    return means, lethal


def plan_world(grid, pose: tuple[float, float, float], on_grid: dict, truth, config, plan: PlanFunction,
               goal_distance: float = GOAL_DISTANCE_M) -> dict:
    """Plan on the map and on the truth between the same start and goal; the figures of the docstring.
    ``pose`` is the robot body's (x, y, yaw) at the last frame."""
    from hybridtrav.planning.goal import goal_ahead

    settings = getattr(plan, "settings", None) or config.planner
    optimal_plan = footprint_planner(config, heuristic_weight=1.0)
    true_cost = on_grid["cost"].astype(np.float32)
    seen = np.isfinite(np.array(grid["geometric_cost"]))
    _set_layer(grid, "true_cost", true_cost)
    _set_layer(grid, "true_cost_seen", np.where(seen, true_cost, np.nan))
    _set_layer(grid, "true_cost_known", np.where(np.isfinite(np.array(grid["fused_cost"])), true_cost, np.nan))
    row: dict = {"status": "no goal", "true_path": False, "true_reason": "no goal", "goal_xy": None,
                 "length_m": None, "cost_ratio": None, "cost_ratio_known": None, "points_on_true_lethal": None,
                 "poses_blocked_on_truth": None}
    if not grid.contains_position(pose[0], pose[1]):
        row["status"] = row["true_reason"] = "robot outside the map"
        return row
    goal, _ = goal_ahead(grid, pose, goal_distance, optimal_plan.settings, layer="true_cost_seen")
    if goal is None:
        return row
    row["goal_xy"] = [float(v) for v in goal]
    optimal = optimal_plan(grid, "true_cost", pose, goal)
    row["true_path"], row["true_reason"] = optimal.ok, optimal.status
    path = plan(grid, "fused_cost", pose, goal)
    row["status"] = "ok" if path.ok else path.status
    if not path.ok:
        return row
    cells = np.asarray(path.cells)
    means, blocked = footprint_means(grid, true_cost, path.poses, settings)
    row["length_m"] = float(path.length)
    row["goal_moved_m"] = float(path.goal_moved_m)  # > 0: the goal was blocked and moved (goal_moving.py)
    row["points_on_true_lethal"] = int(on_grid["lethal"][cells[:, 0], cells[:, 1]].sum())
    row["poses_blocked_on_truth"] = int(blocked.sum())
    planned = true_cost_of_poses(path.positions, means, settings.cost_weight)
    # Unknown cells make the optimal (unweighted) search slow: 10x the configured budget for this one.
    budget = footprint_planner(config, heuristic_weight=1.0, max_expansions=10 * optimal_plan.settings.max_expansions)
    known_optimum = budget(grid, "true_cost_known", pose, goal)
    for key, best_path in (("cost_ratio", optimal), ("cost_ratio_known", known_optimum)):
        if best_path.ok:
            best_means, _ = footprint_means(grid, true_cost, best_path.poses, settings)
            best = true_cost_of_poses(best_path.positions, best_means, settings.cost_weight)
            row[key] = planned / best if best > 0 else None
    return row
