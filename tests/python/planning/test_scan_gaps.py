"""Scan gaps (planning/scan_gaps.py): which unknown cells count as seen ground, worked out by hand,
and what that changes for the planner's unknown-fraction rule."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav import _core
from hybridtrav.planning.planner import PlannerConfig, plan_on_grid
from hybridtrav.planning.scan_gaps import fill_scan_gaps, scan_gap_cells

# at most 30 % unknown cells per pose: the rule scan gaps would otherwise trip (the default, 1.0, has none)
THIN = PlannerConfig(footprint_length=1.55, footprint_width=0.55, min_turning_radius=1.0, in_place_rotation=True,
                     cost_weight=0.0, heuristic_weight=1.0, goal_tolerance=0.0, max_unknown_fraction=0.3)


def test_gaps_up_to_two_cells_wide_are_filled_wider_ones_are_not():
    cost = np.zeros((7, 15), dtype=np.float32)
    cost[:, 2] = np.nan        # 1 cell wide: each of its cells has known cells on both sides
    cost[:, 5:7] = np.nan      # 2 wide: col 5 is next to col 4, col 6 to col 7; every 3 x 3 around them too
    cost[:, 9:12] = np.nan     # 3 wide: col 10 has no known cell in its 3 x 3, so 9-11 stay open
    gaps = scan_gap_cells(cost)
    assert np.flatnonzero(gaps[3]).tolist() == [2, 5, 6]
    assert (gaps == gaps[3]).all()  # the same on every row, the array's edge rows included
    filled, count = fill_scan_gaps(cost, 0.5)
    assert count == 3 * 7 and (filled[:, [2, 5, 6]] == 0.5).all() and np.isnan(filled[:, 9:12]).all()
    assert np.isnan(cost[:, 2]).all()  # the input is not changed


def test_a_shadow_stays_unknown_and_inf_is_not_a_gap():
    cost = np.zeros((10, 10), dtype=np.float32)
    cost[3:7, 3:7] = np.nan    # a 4 x 4 shadow: its inner 2 x 2 is two cells from any known cell
    cost[0, 0] = np.inf
    gaps = scan_gap_cells(cost)
    assert not gaps.any()
    with pytest.raises(ValueError, match="2-D"):
        scan_gap_cells(np.zeros(5))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        fill_scan_gaps(cost, float("nan"))


def _striped_map():
    """12 x 8 m free ground; from x = 2 m to 9.5 m every third column is unknown (1 cell wide): a
    1.55 x 0.55 m footprint there sees about a third of its cells unknown, above the 0.3 allowed."""
    grid = _core.GridMap(length=(12.0, 8.0), resolution=0.1, center=(5.0, 0.0))
    grid.add_layer("cost", 0.0)
    x = np.array([grid.position_of(0, c)[0] for c in range(grid.shape[1])])
    stripes = np.flatnonzero((x >= 2.0) & (x <= 9.5))[::3]
    layer = grid["cost"]
    layer[:, stripes] = np.nan
    return grid


def test_ring_gaps_no_longer_block_the_planner():
    grid = _striped_map()
    blocked = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN.model_copy(update={"scan_gaps": False}))
    # no pose in the stripes is allowed on the way: unseen ground, not obstacles, cuts the goal off
    assert (blocked.status, blocked.block_reason) == ("goal_enclosed", "unknown_fraction")
    outcome = plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), THIN)
    assert outcome.ok, outcome.message
    assert outcome.length == pytest.approx(8.0)  # straight through: the gaps cost unknown_cost, weight 0
    strict = THIN.model_copy(update={"unknown": "lethal"})  # every unknown cell blocks: nothing is filled
    assert plan_on_grid(grid, "cost", (0.0, 0.0, 0.0), (8.0, 0.0), strict).status in ("goal_blocked", "goal_enclosed")
    assert np.isnan(np.array(grid["cost"])).any()  # the caller's layer is untouched
