"""The C++ lattice planner from Python (hybridtrav._core): hand-made maps, statuses, bad input."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest

from hybridtrav import _core

from hand_made_maps import paint_box


def _map(length_x=12.0, length_y=6.0, center=(5.0, 0.0), fill=0.0) -> _core.GridMap:
    grid = _core.GridMap(length=(length_x, length_y), resolution=0.1, center=center)
    grid.add_layer("cost", fill)
    return grid


def _settings(**changes) -> _core.LatticePlannerSettings:
    base = dict(
        footprint_length=1.55, footprint_width=0.55, min_turning_radius=1.0, cost_weight=0.0
    )
    base.update(changes)
    return _core.LatticePlannerSettings(**base)


def test_straight_line_has_exactly_the_distance_as_length():
    grid = _map()
    planner = _core.LatticePlanner(_settings(goal_tolerance_xy=0.0))
    result = planner.plan(grid, "cost", (0.0, 0.0, 0.0), (10.0, 0.0))
    assert result.ok and result.status == "success"
    assert result.length == pytest.approx(10.0, abs=1e-9)
    assert result.cost == pytest.approx(10.0, abs=1e-9)
    poses = result.poses
    assert poses.dtype == np.float64
    assert poses.shape == (101, 3)  # the start, then one pose per cell
    np.testing.assert_allclose(poses[:, 1:], 0.0, atol=1e-12)
    np.testing.assert_allclose(poses[-1], (10.0, 0.0, 0.0), atol=1e-9)
    assert result.direction.tolist() == [0] + [1] * 100


def test_corridor_narrower_than_the_length_is_driven_lengthwise():
    grid = _map(center=(6.0, 0.0), length_y=8.0)
    paint_box(grid, "cost", 5.0, 7.0, -4.0, -0.45)
    paint_box(grid, "cost", 5.0, 7.0, 0.45, 4.0)
    planner = _core.LatticePlanner(_settings())
    result = planner.plan(grid, "cost", (2.0, 2.0, 0.0), (10.0, -2.0))
    assert result.ok, result.message
    inside = np.abs(result.poses[:, 0] - 6.0) <= 0.4
    assert inside.sum() >= 5
    assert np.all(np.abs(result.poses[inside, 2]) < 0.15)
    # The same robot cannot pass a gap narrower than its width, at any heading.
    paint_box(grid, "cost", 5.0, 7.0, -0.4, 0.4)
    paint_box(grid, "cost", 5.0, 7.0, -0.1, 0.1, 0.0)
    blocked = planner.plan(grid, "cost", (2.0, 2.0, 0.0), (10.0, -2.0))
    assert blocked.status == "goal_enclosed"
    assert "walled off" in blocked.message
    assert blocked.poses.shape == (0, 3)


def test_statuses_say_why():
    grid = _map()
    paint_box(grid, "cost", 0.3, 0.5, -0.1, 0.1)
    planner = _core.LatticePlanner(_settings())
    start_blocked = planner.plan(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0))
    assert (start_blocked.status, start_blocked.block_reason) == ("start_blocked", "lethal_cell")
    small_budget = _core.LatticePlanner(_settings(max_expansions=3))
    budget = small_budget.plan(grid, "cost", (2.0, 0.0, 0.0), (9.0, 0.0))
    assert budget.status == "budget_exhausted" and budget.expansions == 3
    rotated = _core.LatticePlanner(
        _settings(goal_tolerance_xy=0.0, goal_tolerance_yaw=0.1, rotation_cost=0.5)
    )
    turn = rotated.plan(grid, "cost", (2.0, 0.0, 0.0), (2.0, 0.0), goal_yaw=math.pi)
    assert turn.ok and turn.cost == pytest.approx(0.5 * math.pi) and turn.length == 0.0


def test_bad_input_raises_clear_errors():
    grid = _map()
    planner = _core.LatticePlanner(_settings())
    with pytest.raises(ValueError, match="outside the map"):
        planner.plan(grid, "cost", (-5.0, 0.0, 0.0), (8.0, 0.0))
    with pytest.raises(ValueError, match="goal .* lies outside"):
        planner.plan(grid, "cost", (0.0, 0.0, 0.0), (8.0, 30.0))
    with pytest.raises(KeyError, match="no layer 'fused'"):
        planner.plan(grid, "fused", (0.0, 0.0, 0.0), (8.0, 0.0))
    grid["cost"][3, 4] = np.inf
    with pytest.raises(ValueError, match="1 infinite cell"):
        planner.plan(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0))
    grid["cost"][3, 4] = np.nan  # unknown is fine
    assert planner.plan(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0)).ok
    with pytest.raises(ValueError, match="footprint_width"):
        _core.LatticePlanner(_settings(footprint_width=0.0))
    with pytest.raises(ValueError, match="max_expansions"):
        _core.LatticePlanner(_settings(max_expansions=0))
    with pytest.raises(TypeError, match="no field 'radius'"):
        _core.LatticePlannerSettings(radius=1.0)
    with pytest.raises(ValueError, match="unknown cell policy"):
        _settings(unknown_policy="cost")


def test_plans_in_parallel_threads_agree():
    # The search releases the GIL and the planner may be shared between threads.
    grid = _map(fill=0.2)
    paint_box(grid, "cost", 4.0, 4.4, -3.0, 1.0)
    planner = _core.LatticePlanner(_settings(cost_weight=5.0, unknown_policy="fixed_cost"))
    results = [None] * 4

    def run(i):
        results[i] = planner.plan(grid, "cost", (0.0, 0.0, 0.0), (9.0, 0.0))

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(r.ok for r in results)
    for r in results[1:]:
        np.testing.assert_array_equal(r.poses, results[0].poses)
