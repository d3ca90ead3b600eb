"""goal_ahead: the goal is chosen with the planner's footprint rules, and failures say why."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav import _core
from hybridtrav.planning.goal import goal_ahead
from hybridtrav.planning.planner import PlannerConfig

from hand_made_maps import paint_box

# at most 30 % unknown cells per pose (the rule the blocked-goal test is about; the default is 1.0)
ROBOT = PlannerConfig(footprint_length=1.5, footprint_width=1.0, min_turning_radius=1.0, in_place_rotation=True,
                      cost_weight=0.0, max_unknown_fraction=0.3)


def _map(fill=0.0):
    grid = _core.GridMap(length=(30.0, 20.0), resolution=0.1, center=(10.0, 0.0))
    grid.add_layer("fused_cost", fill)
    return grid


def test_free_ground_goal_is_the_point_ahead():
    grid = _map()
    goal, outcome = goal_ahead(grid, (0.0, 0.0, math.radians(30)), 10.0, ROBOT)
    assert outcome.ok, outcome.message
    expected = (10.0 * math.cos(math.radians(30)), 10.0 * math.sin(math.radians(30)))
    assert math.dist(goal, expected) <= 0.1  # the nearest cell centre
    assert math.dist(outcome.positions[-1], goal) <= ROBOT.goal_tolerance + 1e-9


def test_goal_on_a_boulder_moves_to_where_the_footprint_fits():
    grid = _map()
    paint_box(grid, "fused_cost", 9.0, 11.0, -1.0, 1.0)  # a 2 x 2 m boulder on the target
    goal, outcome = goal_ahead(grid, (0.0, 0.0, 0.0), 10.0, ROBOT)
    assert outcome.ok, outcome.message
    # the path ends where the footprint fits: its inscribed half-width (0.5 m) from the boulder
    end_x, end_y = outcome.positions[-1]
    dx = max(9.0 - end_x, end_x - 11.0, 0.0)
    dy = max(-1.0 - end_y, end_y - 1.0, 0.0)
    assert math.hypot(dx, dy) >= 0.5 - 1e-9
    assert math.dist((end_x, end_y), goal) <= ROBOT.goal_tolerance + 1e-9
    assert math.dist(goal, (10.0, 0.0)) < 2.0  # and it stays near the target


def test_goal_inside_an_enclosure_is_moved_out_of_it():
    grid = _map()
    for x0, x1, y0, y1 in ((8.0, 12.0, -2.0, -1.8), (8.0, 12.0, 1.8, 2.0), (8.0, 8.2, -2.0, 2.0), (11.8, 12.0, -2.0, 2.0)):
        paint_box(grid, "fused_cost", x0, x1, y0, y1)
    goal, outcome = goal_ahead(grid, (0.0, 0.0, 0.0), 10.0, ROBOT)
    assert outcome.ok, outcome.message
    inside = 8.0 < goal[0] < 12.0 and -2.0 < goal[1] < 2.0
    assert not inside
    assert math.dist(goal, (10.0, 0.0)) < 3.0  # the nearest reachable ground beside the enclosure


def test_blocked_start_ends_the_search_with_its_reason():
    grid = _map()
    paint_box(grid, "fused_cost", -0.3, 0.3, -0.3, 0.3)
    goal, outcome = goal_ahead(grid, (0.0, 0.0, 0.0), 10.0, ROBOT)
    assert (outcome.status, outcome.block_reason) == ("start_blocked", "lethal_cell")
    assert goal == pytest.approx((10.0, 0.0), abs=0.1)  # the goal that was aimed at, for the picture


def test_robot_outside_the_map_and_no_known_cell():
    grid = _map()
    goal, outcome = goal_ahead(grid, (50.0, 0.0, 0.0), 10.0, ROBOT)
    assert goal is None and (outcome.status, outcome.block_reason) == ("start_blocked", "off_map")
    unknown = _map(fill=np.nan)
    goal, outcome = goal_ahead(unknown, (0.0, 0.0, 0.0), 10.0, ROBOT)
    assert goal is None and outcome.status == "goal_blocked" and "no known cell" in outcome.message
    with pytest.raises(ValueError, match="goal distance"):
        goal_ahead(grid, (0.0, 0.0, 0.0), float("nan"), ROBOT)


def test_a_wall_across_the_map_keeps_the_goal_on_the_robot_side():
    grid = _map()
    paint_box(grid, "fused_cost", 3.0, 3.4, -10.0, 10.0)  # a wall across the whole map
    goal, outcome = goal_ahead(grid, (0.0, 0.0, 0.0), 10.0, ROBOT)
    assert outcome.ok, outcome.message
    assert 2.0 < goal[0] < 3.0 and abs(goal[1]) < 0.2  # just in front of it


def test_no_candidate_the_footprint_fits_reports_why_after_the_tries():
    # known ground only on every fourth cell of every fourth row: every pose sees ~94 % unknown, and
    # the 3-cell gaps are wider than scan gaps (planning/scan_gaps.py), so they stay unknown
    grid = _map(fill=np.nan)
    layer = grid["fused_cost"]
    layer[::4, ::4] = 0.0
    goal, outcome = goal_ahead(grid, (0.0, 0.0, 0.0), 10.0, ROBOT, tries=5)
    assert (outcome.status, outcome.block_reason) == ("goal_blocked", "unknown_fraction")
    assert "5 candidate goals tried" in outcome.message
    assert math.dist(goal, (10.0, 0.0)) < 0.3  # the first goal tried, nearest to the target
