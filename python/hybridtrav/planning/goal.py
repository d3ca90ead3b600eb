"""A goal ahead of the robot, chosen with the planner's own footprint rules, and the plan to it.

The target is ``distance`` metres along the robot body's heading (planning/heading.py). Known cells
are tried nearest to the target first; each is handed to the planner, whose statuses decide: a goal
whose footprint is lethal at every heading (``goal_blocked``) or that no footprint-wide corridor
reaches (``goal_enclosed``) is passed over for the next candidate; a blocked start or an exhausted
budget ends the search (no other goal would help). Candidates closer than the goal tolerance to one
already tried are skipped: the planner already judged every cell within the tolerance. Cells the
planner surely cannot reach are not tried at all: lethal cells, and cells outside the start's
region of the 2-D corridor test the planner's own pre-search uses (a pose centred closer than
width / 2 - resolution / sqrt(2) to a lethal cell is blocked at any heading), so an enclosed patch
of ground ahead costs no tries.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from hybridtrav.planning.planner import PlannerConfig, PlanOutcome, explain_enclosed, plan_on_grid

_TRY_NEXT = ("goal_blocked", "goal_enclosed")


def goal_ahead(grid, pose: tuple[float, float, float], distance: float, config: PlannerConfig,
               layer: Optional[str] = None, tries: int = 100) -> tuple[Optional[tuple[float, float]], PlanOutcome]:
    """(goal (x, y) or None, the plan to it) for the known cell nearest to ``distance`` m ahead of
    ``pose`` = (x, y, yaw) that the planner can reach (see the module docstring). Without a path the
    outcome says why and the goal is the first candidate tried (None when there was none)."""
    if not (math.isfinite(distance) and distance >= 0):
        raise ValueError(f"goal distance must be a finite number of metres >= 0, got {distance}")
    if tries < 1:
        raise ValueError(f"tries must be at least 1, got {tries}")
    x, y, yaw = (float(v) for v in pose)
    if not grid.contains_position(x, y):
        return None, PlanOutcome("start_blocked", f"the robot at ({x:.2f}, {y:.2f}) is outside the map",
                                 block_reason="off_map")
    layer = layer or config.cost_layer
    cost = np.array(grid[layer])
    known = np.argwhere(np.isfinite(cost) & _maybe_reachable(grid, cost, (x, y), config))
    if not len(known):
        return None, PlanOutcome("goal_blocked", f"layer {layer} has no known cell to aim at",
                                 block_reason="unknown_cell")
    target = (x + distance * math.cos(yaw), y + distance * math.sin(yaw))
    x0, y0 = grid.position_of(0, 0)
    xs = x0 + grid.resolution * known[:, 1]
    ys = y0 + grid.resolution * known[:, 0]
    order = np.argsort((xs - target[0]) ** 2 + (ys - target[1]) ** 2, kind="stable")
    spacing = max(config.goal_tolerance, 1e-9)
    tried: list[tuple[float, float]] = []
    outcome = first = None
    for index in order:
        goal = (float(xs[index]), float(ys[index]))
        if any(math.hypot(goal[0] - gx, goal[1] - gy) < spacing for gx, gy in tried):
            continue
        tried.append(goal)
        outcome = plan_on_grid(grid, layer, (x, y, yaw), goal, config, explain=False)
        first = first or goal
        if outcome.status not in _TRY_NEXT:
            return (goal if outcome.ok else first), outcome
        if len(tried) >= tries:
            break
    if outcome is None:  # every candidate lay within the tolerance of another: cannot happen with tries >= 1
        raise AssertionError("goal_ahead tried no candidate")
    if outcome.status == "goal_enclosed":
        explain_enclosed(outcome, grid, layer, (x, y, yaw), tried[-1], config)
    outcome.message = (f"no reachable goal near {distance:g} m ahead ({target[0]:.1f}, {target[1]:.1f}): "
                       f"{len(tried)} candidate goals tried, the last one: {outcome.message}")
    return first, outcome


def _maybe_reachable(grid, cost: np.ndarray, start_xy: tuple[float, float], config: PlannerConfig) -> np.ndarray:
    """Cells that are not lethal and lie in the start's 8-connected region of cells centred at least
    width / 2 - resolution / sqrt(2) from every lethal cell (a necessary condition for the planner to
    reach them); every non-lethal cell when the start itself fails the test (the planner says why)."""
    import cv2

    lethal = cost >= config.lethal_cost
    if config.unknown == "lethal":
        lethal |= ~np.isfinite(cost)
    if not lethal.any():
        return np.ones(cost.shape, dtype=bool)
    distance = cv2.distanceTransform((~lethal).astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    corridor = distance * grid.resolution >= 0.5 * config.footprint_width - grid.resolution / math.sqrt(2) - 1e-6
    _, region = cv2.connectedComponents(corridor.astype(np.uint8), connectivity=8)
    start_region = region[grid.index_of(*start_xy)]
    if start_region == 0:
        return ~lethal
    return (region == start_region) & ~lethal
