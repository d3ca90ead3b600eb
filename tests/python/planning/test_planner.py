"""A* on hand-made cost maps: shortest paths, detours around cost, lethal cells, footprint gaps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav.planning.planner import PlannerConfig, footprint_costs, plan_path

POINT = PlannerConfig(footprint_radius=0.0, cost_weight=10.0)


def test_straight_line_on_free_ground():
    cost = np.zeros((5, 9), dtype=np.float32)
    path = plan_path(cost, 1.0, (2, 0), (2, 8), POINT)
    assert path is not None
    assert [tuple(c) for c in path.cells] == [(2, c) for c in range(9)]
    assert path.length == pytest.approx(8.0)
    assert path.cost == pytest.approx(8.0)


def test_diagonal_length():
    path = plan_path(np.zeros((4, 4), np.float32), 0.5, (0, 0), (3, 3), POINT)
    assert path.length == pytest.approx(3 * 0.5 * math.sqrt(2))


def test_detours_around_expensive_patch_when_cheaper():
    # Row 2 is the straight line; its middle cells cost 0.8 (bush). Going around via row 0 costs
    # 2 diagonal-ish steps more but no terrain cost: 10 * 0.8 per cell makes the detour cheaper.
    cost = np.zeros((5, 9), dtype=np.float32)
    cost[1:4, 3:6] = 0.8
    path = plan_path(cost, 1.0, (2, 0), (2, 8), POINT)
    visited = {tuple(c) for c in path.cells}
    assert not visited & {(r, c) for r in range(1, 4) for c in range(3, 6)}
    # With no cost weight the straight line (length 8) wins again.
    straight = plan_path(cost, 1.0, (2, 0), (2, 8), PlannerConfig(footprint_radius=0.0, cost_weight=0.0))
    assert straight.length == pytest.approx(8.0)


def test_never_crosses_lethal_and_reports_no_path():
    cost = np.zeros((5, 5), dtype=np.float32)
    cost[:, 2] = 1.0  # a wall
    assert plan_path(cost, 1.0, (2, 0), (2, 4), POINT) is None
    cost[4, 2] = 0.0  # a gap at the bottom
    path = plan_path(cost, 1.0, (2, 0), (2, 4), POINT)
    assert all(cost[r, c] < 1.0 for r, c in path.cells)
    assert (4, 2) in {tuple(c) for c in path.cells}


def test_footprint_does_not_fit_through_narrow_gap():
    cost = np.zeros((9, 9), dtype=np.float32)
    cost[:, 4] = 1.0
    cost[4, 4] = 0.0  # a one-cell gap
    assert plan_path(cost, 1.0, (4, 0), (4, 8), POINT) is not None
    assert plan_path(cost, 1.0, (4, 0), (4, 8), PlannerConfig(footprint_radius=1.0)) is None


def test_footprint_costs_by_hand():
    cost = np.zeros((3, 3), dtype=np.float32)
    cost[1, 2] = 0.5
    blocked, mean = footprint_costs(cost, 1.0, PlannerConfig(footprint_radius=1.0))
    # Disc of radius 1 cell = centre + 4 neighbours; the centre cell sees 0.5 once: mean 0.1.
    assert mean[1, 1] == pytest.approx(0.1)
    assert not blocked[1, 1] and blocked[0, 0]  # corners reach outside the map


def test_unknown_policy():
    cost = np.zeros((3, 5), dtype=np.float32)
    cost[:, 2] = np.nan
    assert plan_path(cost, 1.0, (1, 0), (1, 4), PlannerConfig(footprint_radius=0.0, unknown="lethal")) is None
    assert plan_path(cost, 1.0, (1, 0), (1, 4), PlannerConfig(footprint_radius=0.0)) is not None


def test_exact_footprint_check_is_applied():
    cost = np.zeros((3, 5), dtype=np.float32)
    assert plan_path(cost, 1.0, (1, 0), (1, 4), POINT, footprint_ok=lambda r, c, yaw: c != 2) is None


@pytest.mark.parametrize(
    "kwargs", [dict(footprint_radius=-1.0), dict(cost_weight=-1.0), dict(unknown="maybe"), dict(unknown_cost=1.0)]
)
def test_refuses_bad_config(kwargs):
    with pytest.raises(ValueError):
        PlannerConfig(**kwargs)


def test_refuses_start_outside():
    with pytest.raises(ValueError, match="outside the map"):
        plan_path(np.zeros((3, 3), np.float32), 1.0, (5, 0), (1, 1), POINT)
