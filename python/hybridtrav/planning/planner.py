"""Planning with the robot's oriented footprint: the settings, and one call on a GridMap layer.

The search is the C++ state-lattice planner (``hybridtrav._core.LatticePlanner``, docs/planning.md):
states (x, y, yaw), every pose checked with the robot's exact rectangle at its heading and costed by
the cells under it, so a returned path never needs re-checking. ``PlannerConfig`` is the one
planner settings type (the ``planner`` section of the pipeline configuration); the footprint and
turning radius left as None are filled from the robot preset by ``PipelineConfig``.
``plan_on_grid`` plans and returns a ``PlanOutcome``: the poses, or the reason why there is none.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Literal, Optional

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator

UnknownPolicy = Literal["lethal", "cost", "ignore"]
_CORE_POLICY = {"lethal": "lethal", "cost": "fixed_cost", "ignore": "ignore"}
ROBOT_FIELDS = ("footprint_length", "footprint_width", "min_turning_radius", "in_place_rotation")


class PlannerConfig(BaseModel):
    """Settings of the footprint lattice planner (SI units, radians).

    ``footprint_length``/``footprint_width`` (body x/y), ``min_turning_radius`` and
    ``in_place_rotation`` None mean "from the robot preset" (the pipeline configuration fills them);
    the planner itself needs numbers. ``unknown``: unknown cells are lethal, cost ``unknown_cost``
    (``cost``), or are left out of the mean (``ignore``); any pose seeing more than
    ``max_unknown_fraction`` unknown cells is lethal (1.0, the default: none is, unseen ground is
    planned through at ``unknown_cost``, as nav2's ``allow_unknown``; docs/planning.md says why). ``heuristic_weight`` 1.5 (weighted A*) returns
    a path costing at most 1.5x the optimum, in practice 2-4 % more, with 10-2000x fewer expansions
    (docs/planning.md, Speed); 1.0 is the optimum on the lattice.
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    footprint_length: Optional[float] = Field(None, gt=0.0, allow_inf_nan=False)
    footprint_width: Optional[float] = Field(None, gt=0.0, allow_inf_nan=False)
    min_turning_radius: Optional[float] = Field(None, gt=0.0, allow_inf_nan=False)
    in_place_rotation: Optional[bool] = None
    cost_weight: float = Field(10.0, ge=0.0, allow_inf_nan=False)
    unknown: UnknownPolicy = "cost"
    unknown_cost: float = Field(0.5, ge=0.0, lt=1.0)
    max_unknown_fraction: float = Field(1.0, ge=0.0, le=1.0)
    lethal_cost: float = Field(1.0, gt=0.0, le=1.0)
    yaw_bins: int = Field(16, ge=8, le=128, description="headings, a multiple of 8")
    step_length: float = Field(0.5, gt=0.0, allow_inf_nan=False)
    reverse: bool = False
    reverse_penalty: float = Field(2.0, ge=1.0, allow_inf_nan=False)
    rotation_cost: float = Field(1.0, ge=0.0, allow_inf_nan=False, description="m per radian turned in place")
    heuristic_weight: float = Field(1.5, ge=1.0, allow_inf_nan=False)
    max_expansions: int = Field(200_000, ge=1, description="search budget: expanded states")
    goal_tolerance: float = Field(0.3, ge=0.0, allow_inf_nan=False, description="m")
    goal_relocation: Optional[float] = Field(
        None, ge=0.0, allow_inf_nan=False,
        description="m: a goal blocked at every pose within goal_tolerance is moved to a reachable pose within "
                    "this distance (planning/goal_moving.py); None = the footprint's circumscribed radius, 0 = never")
    scan_gaps: bool = Field(True, description="plan unknown cells up to two cells wide between known ones (LIDAR "
                                              "ring gaps, planning/scan_gaps.py) as known cells of unknown_cost")
    cost_layer: str = Field("fused_cost", min_length=1, description="layer planned on (risk_cost in risk mode)")

    @field_validator("yaw_bins")
    @classmethod
    def _multiple_of_eight(cls, value: int) -> int:
        if value % 8:
            raise ValueError(f"yaw_bins must be a multiple of 8 in [8, 128], got {value}")
        return value

    def missing_robot_fields(self) -> list[str]:
        return [name for name in ROBOT_FIELDS if getattr(self, name) is None]

    def to_core(self):
        """The ``_core.LatticePlannerSettings``; ValueError when a robot field was left unset."""
        from hybridtrav import _core

        missing = self.missing_robot_fields()
        if missing:
            raise ValueError(f"PlannerConfig {', '.join(missing)} not set: load it with the pipeline configuration "
                             "(which takes them from the robot preset) or give them")
        return _core.LatticePlannerSettings(
            footprint_length=self.footprint_length, footprint_width=self.footprint_width,
            min_turning_radius=self.min_turning_radius, allow_in_place_rotation=self.in_place_rotation,
            cost_weight=self.cost_weight, unknown_policy=_CORE_POLICY[self.unknown], unknown_cost=self.unknown_cost,
            max_unknown_fraction=self.max_unknown_fraction, lethal_cost=self.lethal_cost, yaw_bins=self.yaw_bins,
            step_length=self.step_length, allow_reverse=self.reverse, reverse_penalty=self.reverse_penalty,
            rotation_cost=self.rotation_cost, heuristic_weight=self.heuristic_weight,
            max_expansions=self.max_expansions, goal_tolerance_xy=self.goal_tolerance)


def robot_planner_fields(preset) -> dict:
    """The planner fields a robot preset gives: its footprint's bounding rectangle (a circle or a
    polygon is planned as the rectangle around it: conservative), turning radius, in-place turning."""
    length, width = preset.footprint.extent()
    return {"footprint_length": length, "footprint_width": width,
            "min_turning_radius": preset.min_turning_radius, "in_place_rotation": preset.turn_in_place}


@lru_cache(maxsize=8)
def lattice_planner(config: PlannerConfig):
    """The C++ planner for ``config`` (cached: it keeps its motion primitives between calls)."""
    from hybridtrav import _core

    return _core.LatticePlanner(config.to_core())


@dataclass
class PlanOutcome:
    """What planning found. ``status``: success, start_blocked, goal_blocked, goal_enclosed or
    budget_exhausted; ``block_reason`` (blocked start/goal): lethal_cell, off_map, unknown_cell or
    unknown_fraction, and for goal_enclosed unknown_fraction/unknown_cell when unseen ground, not
    obstacles, closes the way (see ``explain_enclosed``); ``message``: one sentence for people. ``poses`` (N, 3) x, y, yaw (N = 0 without
    a path), ``cells`` their (row, col), ``direction`` +1 forward, -1 reverse, 0 turning in place."""

    status: str
    message: str
    block_reason: str = "none"
    poses: np.ndarray = None
    cells: np.ndarray = None
    direction: np.ndarray = None
    length: float = 0.0
    cost: float = 0.0
    expansions: int = 0
    goal_moved_m: float = 0.0  # > 0: the goal was blocked and the path ends this far from it

    def __post_init__(self) -> None:
        if self.poses is None:
            self.poses = np.zeros((0, 3))
        if self.cells is None:
            self.cells = np.zeros((0, 2), dtype=np.int64)
        if self.direction is None:
            self.direction = np.zeros(0, dtype=np.int32)

    @property
    def ok(self) -> bool:
        return self.status == "success"

    @property
    def positions(self) -> np.ndarray:
        """(N, 2) x, y of the poses."""
        return self.poses[:, :2]

    @property
    def yaws(self) -> np.ndarray:
        return self.poses[:, 2]

    def summary(self) -> str:
        """One line: the path's length and cost, or why there is none."""
        if self.ok:
            moved = f"; {self.message}" if self.goal_moved_m > 0 else ""
            return f"planned path: {self.length:.1f} m, cost {self.cost:.1f} ({len(self.poses)} poses){moved}"
        return f"no path ({self.status.replace('_', ' ')}): {self.message}"


def plan_on_grid(grid, layer: str, start: tuple[float, float, float], goal_xy: tuple[float, float],
                 config: PlannerConfig, goal_yaw: Optional[float] = None, robot_at_start: bool = True,
                 explain: bool = True) -> PlanOutcome:
    """Plan on ``layer`` of ``grid`` from ``start`` = (x, y, yaw) to ``goal_xy`` with the robot's
    oriented footprint. Bad input raises: ValueError for a start or goal outside the map or not
    finite, infinite costs (NaN = unknown is fine), unset robot fields; KeyError for a missing layer.

    ``robot_at_start``: the robot stands at the start, so unknown cells under it (within its
    circumscribed circle) are ground it stands on, planned as known cells of ``unknown_cost``; a
    LIDAR on the robot cannot see the ground below itself (about 2.5 m around a 1 m high Ouster), and
    without this every plan from the robot's own position would be blocked by unknown ground. A
    lethal cell under the robot still blocks the start. ``explain``: for goal_enclosed, tell walls
    from unseen ground (``explain_enclosed``, one more search). ``config.scan_gaps``: unknown cells up
    to two cells wide between known ones (LIDAR ring gaps) are planned as known cells of
    ``unknown_cost`` (planning/scan_gaps.py; not under the ``lethal`` unknown policy).
    """
    if len(start) != 3:
        raise ValueError(f"start must be (x, y, yaw), got {tuple(start)!r}")
    if len(goal_xy) != 2:
        raise ValueError(f"goal must be (x, y), got {tuple(goal_xy)!r}")
    start = tuple(float(v) for v in start)
    goal = tuple(float(v) for v in goal_xy)
    for name, values in (("start", start), ("goal", goal)):
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{name} {values} is not finite")
    planner = lattice_planner(config)
    planned_on, planned_layer = _prepared(grid, layer, start, config, robot_at_start)
    outcome = outcome_of(planner.plan(planned_on, planned_layer, start, goal, goal_yaw=goal_yaw), grid)
    if explain and outcome.status == "goal_enclosed":
        explain_enclosed(outcome, planned_on, planned_layer, start, goal, config, goal_yaw)
    if outcome.status == "goal_blocked":
        from hybridtrav.planning.goal_moving import move_blocked_goal

        outcome = move_blocked_goal(outcome, planned_on, planned_layer, start, goal, config, goal_yaw)
    return outcome


def outcome_of(result, grid, **fields) -> PlanOutcome:
    """The ``PlanOutcome`` of a C++ planner result on ``grid`` (its poses and their cells); ``fields``
    replace some of its values."""
    poses = np.asarray(result.poses, dtype=np.float64)
    values = dict(status=result.status, message=result.message, block_reason=result.block_reason, poses=poses,
                  cells=_cells_of(grid, poses), direction=np.asarray(result.direction), length=float(result.length),
                  cost=float(result.cost), expansions=int(result.expansions))
    values.update(fields)
    return PlanOutcome(**values)


def explain_enclosed(outcome: PlanOutcome, grid, layer: str, start, goal, config: PlannerConfig,
                     goal_yaw: Optional[float] = None) -> PlanOutcome:
    """For a goal_enclosed ``outcome``: search again with unknown ground allowed (cost policy,
    any unknown share); when that finds a way, unseen ground closes it, not obstacles, and the
    outcome's message and block_reason say so (``outcome`` is changed and returned). Nothing to
    try when ``config`` already allows any unknown share at a cost (the default): obstacles close it."""
    if config.unknown != "lethal" and config.max_unknown_fraction >= 1.0:
        return outcome
    relaxed = config.model_copy(update={"unknown": "cost", "max_unknown_fraction": 1.0})
    retry = lattice_planner(relaxed).plan(grid, layer, tuple(start), tuple(goal), goal_yaw=goal_yaw)
    if retry.status != "goal_enclosed":
        unknown_lethal = config.unknown == "lethal"
        outcome.block_reason = "unknown_cell" if unknown_lethal else "unknown_fraction"
        rule = ("unknown cells are lethal (unknown: lethal)" if unknown_lethal else
                f"a pose may see at most {config.max_unknown_fraction:g} of its cells unknown")
        outcome.message = (f"no path: unseen ground, not obstacles, cuts the start off from the goal ({rule}); "
                           "with unknown ground allowed the planner finds a way (drive on so the LIDAR sees it)")
    return outcome


def _prepared(grid, layer: str, start, config: PlannerConfig, robot_at_start: bool):
    """(grid, layer) to plan on: ``grid`` itself when nothing changes, else a one-layer copy in which
    unknown cells under the robot's circle (``robot_at_start``) and scan gaps (``config.scan_gaps``)
    hold ``unknown_cost``."""
    from hybridtrav import _core
    from hybridtrav.planning.scan_gaps import fill_scan_gaps

    if layer not in grid:
        return grid, layer  # the planner raises the KeyError naming the layer
    values = np.array(grid[layer], dtype=np.float32)
    changed = 0
    if robot_at_start and grid.contains_position(start[0], start[1]):
        # the circle covers the footprint at the snapped start (cell centre, nearest lattice heading)
        radius = 0.5 * math.hypot(config.footprint_length, config.footprint_width) + grid.resolution
        cells = grid.cells_in_circle((start[0], start[1]), radius)
        under = values[cells[:, 0], cells[:, 1]]
        changed += int(np.isnan(under).sum())  # +-inf stays: the planner refuses it, naming the cell
        values[cells[:, 0], cells[:, 1]] = np.where(np.isnan(under), config.unknown_cost, under)
    if config.scan_gaps and config.unknown != "lethal":
        values, filled = fill_scan_gaps(values, config.unknown_cost)
        changed += filled
    if not changed:
        return grid, layer
    copy = _core.GridMap(length=grid.length, resolution=grid.resolution, center=grid.center)
    if copy.shape != grid.shape or copy.position_of(0, 0) != grid.position_of(0, 0):
        raise RuntimeError("GridMap copy does not line up with the original")  # a defect, not bad input
    copy.add_layer(layer)
    copy[layer] = values
    return copy, layer


def _cells_of(grid, poses: np.ndarray) -> np.ndarray:
    if not len(poses):
        return np.zeros((0, 2), dtype=np.int64)
    x0, y0 = grid.position_of(0, 0)
    cols = np.rint((poses[:, 0] - x0) / grid.resolution).astype(np.int64)
    rows = np.rint((poses[:, 1] - y0) / grid.resolution).astype(np.int64)
    return np.stack([rows, cols], axis=1)
