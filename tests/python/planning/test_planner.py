"""plan_on_grid and PlannerConfig: hand-made maps with known answers, statuses that say why, bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from hybridtrav import _core
from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.geometry.robots import load_robot_preset
from hybridtrav.planning.goal_moving import relocation_radius
from hybridtrav.planning.planner import PlannerConfig, plan_on_grid

from hand_made_maps import paint_box

# a long thin robot: passes a 0.9 m gap lengthwise only; a pose may see at most 30 % unknown cells
# and a blocked goal is not moved (the rules several tests here are about; the defaults plan through
# unseen ground and move a blocked goal, tested on their own below)
THIN = PlannerConfig(footprint_length=1.55, footprint_width=0.55, min_turning_radius=1.0, in_place_rotation=True,
                     cost_weight=0.0, heuristic_weight=1.0, max_unknown_fraction=0.3, goal_relocation=0.0)


def _map(length_x=12.0, length_y=8.0, center=(5.0, 0.0), fill=0.0):
    grid = _core.GridMap(length=(length_x, length_y), resolution=0.1, center=center)
    grid.add_layer("cost", fill)
    return grid


def test_free_straight_line_is_exactly_the_distance():
    grid = _map()
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (10.0, 0.0), THIN.model_copy(update={"goal_tolerance": 0.0}))
    assert outcome.ok and outcome.status == "success"
    assert outcome.length == pytest.approx(10.0, abs=1e-9)
    assert outcome.cost == pytest.approx(10.0, abs=1e-9)  # cost_weight 0: cost = length
    assert outcome.poses.shape == (101, 3) and outcome.positions.shape == (101, 2)
    np.testing.assert_allclose(outcome.yaws, 0.0, atol=1e-12)
    # cells are the (row, col) of every pose, along the row of y = 0
    assert outcome.cells.shape == (101, 2)
    assert len(set(outcome.cells[:, 0].tolist())) == 1
    assert outcome.cells[-1, 1] - outcome.cells[0, 1] == 100
    assert "planned path: 10.0 m" in outcome.summary()


def test_uniform_cost_multiplies_the_length():
    grid = _map(fill=0.2)
    config = THIN.model_copy(update={"cost_weight": 5.0, "goal_tolerance": 0.0})
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), config)
    assert outcome.cost == pytest.approx(8.0 * (1 + 5.0 * 0.2), rel=1e-6)


def test_corridor_passable_only_lengthwise():
    # a 0.9 m gap in a 2 m thick wall across y: 1.55 x 0.55 fits through lengthwise, not sideways
    grid = _map()
    paint_box(grid, "cost", 5.0, 7.0, -4.0, -0.45)
    paint_box(grid, "cost", 5.0, 7.0, 0.45, 4.0)
    outcome = plan_on_grid(grid, "cost", (2.0, 2.0, 0.0), (10.0, -2.0), THIN)
    assert outcome.ok, outcome.message
    inside = np.abs(outcome.poses[:, 0] - 6.0) <= 0.4
    assert inside.sum() >= 5
    assert np.all(np.abs(outcome.yaws[inside]) < 0.15)  # driven along x through the gap
    fused = np.array(grid["cost"])
    assert not np.any(fused[outcome.cells[:, 0], outcome.cells[:, 1]] >= 1.0)
    # sideways it would not fit: a robot as wide as it is long (1.55 x 1.55) finds the goal walled off
    square = THIN.model_copy(update={"footprint_width": 1.55})
    assert plan_on_grid(grid, "cost", (2.0, 2.0, 0.0), (10.0, -2.0), square).status == "goal_enclosed"
    # and a gap narrower than the width (cell centres -0.1 .. 0.1) closes it at every heading
    paint_box(grid, "cost", 5.0, 7.0, -0.4, 0.4)
    paint_box(grid, "cost", 5.0, 7.0, -0.1, 0.1, 0.0)
    closed = plan_on_grid(grid, "cost", (2.0, 2.0, 0.0), (10.0, -2.0), THIN)
    assert closed.status == "goal_enclosed" and not closed.ok
    assert "walled off" in closed.message and closed.poses.shape == (0, 3)
    assert closed.summary().startswith("no path (goal enclosed)")


def test_u_trap_is_left_and_driven_around():
    # the robot starts inside a U open towards -x, facing +x (into the closed end); the goal lies beyond
    grid = _map(length_x=16.0, length_y=12.0, center=(4.0, 0.0))
    paint_box(grid, "cost", 3.0, 3.4, -3.0, 3.0)      # the closed end
    paint_box(grid, "cost", -2.0, 3.4, 2.6, 3.0)      # the arms
    paint_box(grid, "cost", -2.0, 3.4, -3.0, -2.6)
    outcome = plan_on_grid(grid, "cost", (1.0, 0.0, 0.0), (8.0, 0.0), THIN)
    assert outcome.ok, outcome.message
    # it must leave through the open side: some pose lies left of the U's open end
    assert outcome.positions[:, 0].min() < -2.0
    # and it is longer than the straight 7 m: out (>= 3 m), around an arm (>= 3 m), and back (>= 8 m)
    assert outcome.length > 14.0
    cost = np.array(grid["cost"])
    assert not np.any(cost[outcome.cells[:, 0], outcome.cells[:, 1]] >= 1.0)


def test_goal_behind_a_wall_is_enclosed_and_said_so():
    grid = _map()
    # a closed box of wall around the goal
    paint_box(grid, "cost", 7.0, 10.0, -2.0, -1.8)
    paint_box(grid, "cost", 7.0, 10.0, 1.8, 2.0)
    paint_box(grid, "cost", 7.0, 7.2, -2.0, 2.0)
    paint_box(grid, "cost", 9.8, 10.0, -2.0, 2.0)
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.5, 0.0), THIN)
    assert outcome.status == "goal_enclosed"
    assert "walled off" in outcome.message
    assert outcome.length == 0.0 and len(outcome.poses) == 0


@pytest.mark.parametrize("value, reason", [(1.0, "lethal_cell"), (np.nan, "unknown_fraction")])
def test_start_and_goal_blocked_say_why(value, reason):
    grid = _map()
    paint_box(grid, "cost", -0.5, 0.5, -0.5, 0.5, value)
    start = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN, robot_at_start=False)
    assert (start.status, start.block_reason) == ("start_blocked", reason)
    assert "start pose" in start.message and "blocked" in start.message
    goal = plan_on_grid(grid, "cost", (8.0, 0.0, math.pi), (0.0, 0.0), THIN)
    assert (goal.status, goal.block_reason) == ("goal_blocked", reason)
    # unknown as lethal: a single unknown cell under the footprint blocks it
    grid["cost"][:, :] = 0.0
    grid["cost"][grid.index_of(0.0, 0.0)] = np.nan
    lethal = THIN.model_copy(update={"unknown": "lethal"})
    blocked = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), lethal, robot_at_start=False)
    assert blocked.block_reason == "unknown_cell"
    assert plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN).ok  # 1 cell < 30 % unknown


def test_the_ground_under_the_robot_is_not_unknown_to_it():
    # the ground the robot stands on, unseen by its LIDAR (the first frame of a drive), the rest free
    grid = _map()
    cells = grid.cells_in_circle((0.0, 0.0), 0.85)
    layer = grid["cost"]
    layer[cells[:, 0], cells[:, 1]] = np.nan
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN)
    assert outcome.ok, outcome.message
    assert np.isnan(np.array(grid["cost"])[grid.index_of(0.0, 0.0)])  # the caller's map is left alone
    blind = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN, robot_at_start=False)
    assert (blind.status, blind.block_reason) == ("start_blocked", "unknown_fraction")
    # a lethal cell under the robot still blocks, and says so
    layer[grid.index_of(0.3, 0.0)] = 1.0
    lethal = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN)
    assert (lethal.status, lethal.block_reason) == ("start_blocked", "lethal_cell")


def test_small_budget_is_exhausted_and_said_so():
    grid = _map()
    paint_box(grid, "cost", 4.0, 4.4, -3.0, 1.0)
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (9.0, 0.0), THIN.model_copy(update={"max_expansions": 3}))
    assert outcome.status == "budget_exhausted" and outcome.expansions == 3
    assert "max_expansions" in outcome.message


def test_bad_input_gives_clear_errors():
    grid = _map()
    with pytest.raises(ValueError, match="outside the map"):
        plan_on_grid(grid, "cost", (-5.0, 0.0, 0.0), (8.0, 0.0), THIN)
    with pytest.raises(ValueError, match="goal .* lies outside"):
        plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 30.0), THIN)
    with pytest.raises(ValueError, match="not finite"):
        plan_on_grid(grid, "cost", (0.0, np.nan, 0.0), (8.0, 0.0), THIN)
    with pytest.raises(ValueError, match="start must be"):
        plan_on_grid(grid, "cost", (0.0, 0.0), (8.0, 0.0), THIN)
    with pytest.raises(KeyError, match="no layer 'fused_cost'"):
        plan_on_grid(grid, "fused_cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN)
    grid["cost"][3, 4] = np.inf
    with pytest.raises(ValueError, match="1 infinite cell"):
        plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN)
    grid["cost"][3, 4] = np.nan  # NaN = unknown is fine
    assert plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN).ok
    with pytest.raises(ValueError, match="min_turning_radius not set"):
        plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), PlannerConfig(footprint_length=1.0,
                                                                               footprint_width=1.0,
                                                                               in_place_rotation=True))


@pytest.mark.parametrize("field, value", [("max_expansions", 0), ("footprint_width", 0.0), ("footprint_length", -1.0),
                                          ("min_turning_radius", 0.0), ("yaw_bins", 12), ("unknown", "maybe"),
                                          ("heuristic_weight", 0.5), ("cost_weight", float("inf")), ("typo", 1)])
def test_bad_settings_are_refused(field, value):
    with pytest.raises(ValidationError, match=field):
        PlannerConfig(**{field: value})


def test_robot_preset_with_zero_or_negative_footprint_is_refused(tmp_path):
    preset = load_robot_preset("small_wheeled").model_dump()
    for length in (0.0, -0.5):
        preset["footprint"]["length"] = length
        path = tmp_path / "broken.yaml"
        import yaml

        path.write_text(yaml.safe_dump(preset))
        with pytest.raises(ValueError, match="footprint.length"):
            load_robot_preset(path)
        with pytest.raises(ValueError, match="footprint.length: input should be greater than 0"):
            load_pipeline_config(overrides={"robot": str(path)}, use_environment=False)
    preset["footprint"]["length"] = 0.51
    preset["min_turning_radius"] = 0.0
    path.write_text(yaml.safe_dump(preset))
    with pytest.raises(ValueError, match="min_turning_radius"):
        load_robot_preset(path)


def test_planner_settings_come_from_the_robot_preset():
    warthog = load_pipeline_config(use_environment=False).planner
    assert (warthog.footprint_length, warthog.footprint_width, warthog.min_turning_radius) == (1.52, 1.38, 1.0)
    small = load_pipeline_config(overrides={"robot": "small_wheeled"}, use_environment=False).planner
    assert (small.footprint_length, small.footprint_width, small.min_turning_radius) == (0.51, 0.43, 0.5)
    assert small.heuristic_weight == 1.5 and small.unknown == "cost"
    core = small.to_core()
    assert core.unknown_policy == "fixed_cost" and core.heuristic_weight == 1.5
    given = load_pipeline_config(overrides={"robot": "small_wheeled", "planner": {"footprint_length": 0.8}},
                                 use_environment=False).planner
    assert (given.footprint_length, given.footprint_width) == (0.8, 0.43)  # a given value wins


def test_small_wheeled_plans_with_its_own_footprint():
    # a 0.7 m gap: the small robot (0.51 x 0.43) passes, the Warthog (1.52 x 1.38) does not
    grid = _map()
    paint_box(grid, "cost", 5.0, 5.4, -4.0, -0.35)
    paint_box(grid, "cost", 5.0, 5.4, 0.35, 4.0)
    small = load_pipeline_config(overrides={"robot": "small_wheeled"}, use_environment=False).planner
    warthog = load_pipeline_config(use_environment=False).planner
    through = plan_on_grid(grid, "cost", (1.0, 0.0, 0.0), (9.0, 0.0), small)
    assert through.ok, through.message
    assert through.length == pytest.approx(8.0, abs=0.31)  # straight through (goal tolerance 0.3 m)
    assert plan_on_grid(grid, "cost", (1.0, 0.0, 0.0), (9.0, 0.0), warthog).status == "goal_enclosed"


def test_by_default_unseen_ground_is_planned_through_at_its_cost():
    """A 2 m strip of unseen ground across the whole map between start and goal. With the default (any
    unknown share, each unknown cell at unknown_cost 0.5) the robot crosses it on the straight line,
    paying for it; under the 30 % rule every pose on the strip is blocked, so the goal is cut off and
    the outcome says that unseen ground, not obstacles, does it."""
    grid = _map()
    paint_box(grid, "cost", 3.0, 5.0, -4.0, 4.0, np.nan)
    default = PlannerConfig(footprint_length=1.55, footprint_width=0.55, min_turning_radius=1.0,
                            in_place_rotation=True, cost_weight=10.0, heuristic_weight=1.0, goal_tolerance=0.0)
    assert default.max_unknown_fraction == 1.0
    through = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), default)
    assert through.ok and through.length == pytest.approx(8.0, abs=1e-6)
    # 8 m, plus 10 x 0.5 per metre while unknown cells lie under the footprint (on the strip, and
    # entering / leaving it over one footprint length)
    assert 8.0 + 5.0 * 2.0 < through.cost < 8.0 + 5.0 * (2.0 + 1.55 + 0.5)
    strict = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0),
                          default.model_copy(update={"max_unknown_fraction": 0.3}))
    assert (strict.status, strict.block_reason) == ("goal_enclosed", "unknown_fraction")
    assert "unseen ground" in strict.message


def test_a_goal_blocked_at_every_heading_moves_to_a_reachable_pose_and_says_how_far():
    """A 1.2 m boulder of lethal cells centred on the goal: every pose within 0.3 m of it is blocked.
    The footprint's circumscribed radius (THIN: 0.5 * hypot(1.55, 0.55) = 0.822 m) does not reach past
    the boulder's edge plus half the robot's width; a 2 m relocation does, and the path ends beside the
    boulder, its distance to the goal reported; with relocation 0 the goal stays blocked."""
    grid = _map()
    paint_box(grid, "cost", 7.4, 8.6, -0.6, 0.6)
    default = THIN.model_copy(update={"goal_relocation": None})
    assert relocation_radius(default) == pytest.approx(0.5 * math.hypot(1.55, 0.55))
    blocked = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), default)
    assert (blocked.status, blocked.goal_moved_m) == ("goal_blocked", 0.0)  # 0.82 m is not enough
    moved = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN.model_copy(update={"goal_relocation": 2.0}))
    assert moved.ok and 0.3 < moved.goal_moved_m <= 2.0
    assert moved.goal_moved_m == pytest.approx(math.dist(moved.poses[-1, :2], (8.0, 0.0)))
    assert "goal moved" in moved.message and "goal moved" in moved.summary()
    # the end pose's footprint is clear of the boulder: the path never enters it
    assert not (np.array(grid["cost"])[moved.cells[:, 0], moved.cells[:, 1]] >= 1.0).any()
