"""Terrain-aware A* on a fused cost map (8-connected, cost-weighted, footprint-aware).

The robot is planned as a disc of radius ``footprint_radius`` (its circumscribed circle: a
conservative stand-in for its rectangle at any heading): a cell is blocked when any cell under the
disc is lethal (cost >= 1) or, by the unknown policy, unknown, or when more than
``max_unknown_fraction`` of the disc is unknown; otherwise its traversal cost is the mean cost under
the disc. The
step cost between neighbouring cells is ``distance * (1 + cost_weight * mean_cost)``, so the planner
trades path length against terrain cost; the heuristic (straight-line distance) stays admissible.
After planning, every pose of the path is checked again with the exact footprint test (if given).
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import Callable, Literal, Optional

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

UnknownPolicy = Literal["lethal", "cost"]
RADIUS_STEP = 0.05  # m: the planning disc is rounded up to this

_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


class PlannerConfig(BaseModel):
    """A* settings: footprint disc radius (m), weight of terrain cost against distance, unknown cells.

    ``footprint_radius`` None means "from the robot": the pipeline's configuration fills it with
    ``planning_radius`` of the robot preset's footprint; the planner itself needs a number.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    footprint_radius: Optional[float] = Field(None, ge=0.0, allow_inf_nan=False)
    cost_weight: float = Field(10.0, ge=0.0, allow_inf_nan=False)
    unknown: UnknownPolicy = "cost"
    unknown_cost: float = Field(0.5, ge=0.0, lt=1.0)
    max_unknown_fraction: float = Field(1.0, ge=0.0, le=1.0)
    cost_layer: str = Field("fused_cost", min_length=1, description="layer planned on (risk_cost in risk mode)")

    def radius(self) -> float:
        """The footprint radius in metres; ValueError when it was left to the robot and not filled in."""
        if self.footprint_radius is None:
            raise ValueError("PlannerConfig.footprint_radius is not set (load it with the pipeline configuration, "
                             "which takes it from the robot preset, or give it in metres)")
        return self.footprint_radius


def planning_radius(footprint) -> float:
    """The disc the planner uses for a robot footprint: its circumscribed circle (covering the robot at
    any heading), rounded up to whole ``RADIUS_STEP`` metres (the Warthog's 1.52 x 1.38 m: 1.03 -> 1.05 m)."""
    if footprint.shape == "circle":
        circumscribed = footprint.radius
    elif footprint.shape == "rectangle":
        circumscribed = math.hypot(footprint.length / 2, footprint.width / 2)
    else:
        circumscribed = max(math.hypot(x, y) for x, y in footprint.vertices)
    steps = math.ceil(round(circumscribed / RADIUS_STEP, 9))
    return round(steps * RADIUS_STEP, 9)


@dataclass
class PlannedPath:
    """A planned path: cells (row, col), their centres (x, y) in metres, its length and summed cost."""

    cells: np.ndarray
    positions: np.ndarray
    length: float
    cost: float


def _disc_offsets(radius_cells: float) -> list[tuple[int, int]]:
    reach = int(math.floor(radius_cells))
    return [
        (dr, dc)
        for dr in range(-reach, reach + 1)
        for dc in range(-reach, reach + 1)
        if dr * dr + dc * dc <= radius_cells * radius_cells + 1e-9
    ]


def footprint_costs(cost: np.ndarray, resolution: float, config: PlannerConfig) -> tuple[np.ndarray, np.ndarray]:
    """Per cell: (blocked, mean cost under the footprint disc centred there). Map edges block, and
    so does a disc whose unknown share exceeds ``max_unknown_fraction``."""
    if cost.ndim != 2:
        raise ValueError(f"cost map must be 2-D, got shape {cost.shape}")
    unknown = ~np.isfinite(cost)
    filled = np.where(unknown, config.unknown_cost, np.clip(cost, 0.0, 1.0)).astype(np.float64)
    lethal = (filled >= 1.0) | (unknown if config.unknown == "lethal" else np.zeros_like(unknown))
    offsets = _disc_offsets(config.radius() / resolution)
    reach = max(max(abs(dr), abs(dc)) for dr, dc in offsets)
    rows, cols = cost.shape
    padded_cost = np.pad(filled, reach, constant_values=1.0)
    padded_lethal = np.pad(lethal, reach, constant_values=True)  # outside the map is not drivable
    padded_unknown = np.pad(unknown, reach, constant_values=True)
    total = np.zeros((rows, cols))
    unknown_count = np.zeros((rows, cols))
    blocked = np.zeros((rows, cols), dtype=bool)
    for dr, dc in offsets:
        window = (slice(reach + dr, reach + dr + rows), slice(reach + dc, reach + dc + cols))
        total += padded_cost[window]
        unknown_count += padded_unknown[window]
        blocked |= padded_lethal[window]
    blocked |= unknown_count > config.max_unknown_fraction * len(offsets)
    return blocked, total / len(offsets)


def plan_path(
    cost: np.ndarray,
    resolution: float,
    start: tuple[int, int],
    goal: tuple[int, int],
    config: PlannerConfig = PlannerConfig(),
    position_of: Optional[Callable[[int, int], tuple[float, float]]] = None,
    footprint_ok: Optional[Callable[[int, int, float], bool]] = None,
) -> Optional[PlannedPath]:
    """A* from cell ``start`` to cell ``goal`` (both (row, col)); None when no path exists.

    ``position_of`` converts cells to metres (defaults to col/row times the resolution);
    ``footprint_ok(row, col, yaw)`` is the exact footprint check applied to every pose of the result.
    """
    if not (math.isfinite(resolution) and resolution > 0):
        raise ValueError(f"resolution must be > 0, got {resolution}")
    blocked, mean_cost = footprint_costs(cost, resolution, config)
    rows, cols = cost.shape
    for name, (r, c) in (("start", start), ("goal", goal)):
        if not (0 <= r < rows and 0 <= c < cols):
            raise ValueError(f"{name} cell {(r, c)} is outside the map of shape {cost.shape}")
    if blocked[start] or blocked[goal]:
        return None
    g_score = np.full(cost.shape, np.inf)
    parent = np.full(cost.shape + (2,), -1, dtype=np.int64)
    g_score[start] = 0.0
    goal_r, goal_c = goal

    def heuristic(r: int, c: int) -> float:
        return math.hypot(r - goal_r, c - goal_c) * resolution

    frontier = [(heuristic(*start), 0.0, start)]
    closed = np.zeros(cost.shape, dtype=bool)
    while frontier:
        _, g, (r, c) = heapq.heappop(frontier)
        if closed[r, c]:
            continue
        closed[r, c] = True
        if (r, c) == goal:
            break
        for dr, dc in _NEIGHBOURS:
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or closed[nr, nc] or blocked[nr, nc]:
                continue
            step = resolution * (math.sqrt(2.0) if dr and dc else 1.0)
            candidate = g + step * (1.0 + config.cost_weight * mean_cost[nr, nc])
            if candidate < g_score[nr, nc]:
                g_score[nr, nc] = candidate
                parent[nr, nc] = (r, c)
                heapq.heappush(frontier, (candidate + heuristic(nr, nc), candidate, (nr, nc)))
    if not closed[goal]:
        return None
    cells = [goal]
    while cells[-1] != start:
        r, c = cells[-1]
        cells.append((int(parent[r, c, 0]), int(parent[r, c, 1])))
    cells.reverse()
    cells_array = np.array(cells, dtype=np.int64)
    to_position = position_of or (lambda r, c: (c * resolution, r * resolution))
    positions = np.array([to_position(int(r), int(c)) for r, c in cells_array], dtype=np.float64)
    if footprint_ok is not None:
        for i, (r, c) in enumerate(cells_array):
            nxt = positions[min(i + 1, len(positions) - 1)] - positions[max(i - 1, 0)]
            yaw = math.atan2(nxt[1], nxt[0]) if np.any(nxt) else 0.0
            if not footprint_ok(int(r), int(c), yaw):
                return None
    steps = np.diff(positions, axis=0)
    return PlannedPath(
        cells=cells_array,
        positions=positions,
        length=float(np.hypot(steps[:, 0], steps[:, 1]).sum()),
        cost=float(g_score[goal]),
    )
