"""One definition of lethal (docs/lethal.md): the truth and the geometric filter on the same hand-made
terrain, the robot preset as the single source of limits and windows, and the seed-23 ledge."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hybridtrav import ontology
from hybridtrav.sim import RobotLimits, Terrain, World, flat_terrain, traversability_truth
from hybridtrav.sim.ground_truth import ground_slope_deg

GRASS = ontology.by_name("grass").raw_id


def _ledge_world(step: float) -> World:
    """10 m x 10 m of flat grass at 0.1 m with the ground raised by ``step`` from node column 60 on."""
    t = flat_terrain(10.0, 0.1)
    t.heights[:, 60:] = step
    return World(t)


def _map_of(heights: np.ndarray):
    from hybridtrav import GridMap

    rows, cols = heights.shape
    grid = GridMap(length=(cols * 0.1, rows * 0.1), resolution=0.1, center=(0.0, 0.0))
    grid.add_layer("elevation")
    grid["elevation"] = heights.astype(np.float32)
    return grid


def test_truth_limits_and_windows_come_from_the_robot_preset():
    warthog = RobotLimits.from_robot("warthog", 0.1)
    # critical_slope 0.5236 rad, critical_step 0.20 m; plane fit r = 0.5 m -> 9 x 9 (h = 4, 0.8 m
    # between its outer cells); first step window r = 0.1 m -> 3 x 3 (0.3 m)
    assert warthog.max_slope_deg == pytest.approx(30.0, abs=1e-3)
    assert warthog.max_step_m == pytest.approx(0.20)
    assert warthog.slope_window_m == pytest.approx(0.8)
    assert warthog.step_window_m == pytest.approx(0.3)
    default = RobotLimits()
    assert (default.max_step_m, default.slope_window_m, default.step_window_m) == (0.20, 0.8, 0.3)
    small = RobotLimits.from_robot("small_wheeled", 0.1)  # 20 deg, 6 cm, r = 0.2 m -> 3 x 3 fit (h = 1)
    assert small.max_slope_deg == pytest.approx(20.0, abs=1e-2)
    assert small.max_step_m == pytest.approx(0.06)
    assert small.slope_window_m == pytest.approx(0.2)
    with pytest.raises(FileNotFoundError, match="no_such_robot"):
        RobotLimits.from_robot("no_such_robot")
    with pytest.raises(ValueError, match="resolution"):
        RobotLimits.from_robot("warthog", 0.0)
    with pytest.raises(ValueError, match="max_slope_deg"):
        RobotLimits(max_slope_deg=90.0)


def test_a_ledge_is_lethal_on_its_edge_not_as_a_band_of_slope_beside_it():
    truth = traversability_truth(_ledge_world(0.5))
    row = truth.lethal[50]
    # the two node columns whose 3 x 3 window holds both levels: step 0.5 m > 0.2 m
    assert row[59] and row[60]
    assert truth.step_m[50, 59] == pytest.approx(0.5)
    # beside the edge the ground is flat: the old central difference over 0.6 m read
    # atan(0.5 / 0.6) = 39.8 deg there and made columns 57-62 lethal
    assert not row[:59].any() and not row[61:].any()
    np.testing.assert_allclose(truth.slope_deg[50, 50:70], 0.0)


@pytest.mark.parametrize("step, lethal", [(0.15, False), (0.19, False), (0.25, True), (0.3, True)])
def test_the_step_limit_is_the_robot_presets(step, lethal):
    truth = traversability_truth(_ledge_world(step))
    assert bool(truth.lethal.any()) is lethal
    if lethal:
        assert np.flatnonzero(truth.lethal[50]).tolist() == [59, 60]


def test_slope_is_the_gentler_one_sided_difference():
    xs = np.arange(101) * 0.1
    gx, _ = np.meshgrid(xs, xs)
    ramp = np.where(gx > 5.0, (gx - 5.0) * math.tan(math.radians(40.0)), 0.0)  # flat, then a 40 deg ramp
    slope = ground_slope_deg(ramp, 0.1, 0.8)
    assert slope[50, 49] == pytest.approx(0.0)          # flat side of the kink (x = 4.9 m)
    assert slope[50, 56] == pytest.approx(40.0, abs=1e-3)  # more than 4 nodes up the ramp: both sides agree
    crest = -np.abs(gx - 5.0)                           # a 45 deg roof: the two sides disagree at the ridge
    assert ground_slope_deg(crest, 0.1, 0.8)[50, 50] == pytest.approx(0.0)
    assert ground_slope_deg(crest, 0.1, 0.8)[50, 60] == pytest.approx(45.0, abs=1e-3)
    world = World(Terrain(ramp, np.full(ramp.shape, GRASS, np.uint8), (0.0, 0.0), 0.1))
    truth = traversability_truth(world)
    assert truth.lethal[50, 56] and not truth.lethal[50, 45]


def test_the_map_verdict_on_the_same_ledge():
    """The Warthog's geometric filter on the exact heights of the 0.5 m ledge: lethal on the two edge
    columns only, like the truth (rules 2 and 3 of docs/lethal.md). The step is the cell's own 3 x 3
    range (0 beside the edge), and the plane fit's "slope" beside it (37 deg at col 58: a plane over
    cols 54-62 straddles the drop) counts at most its limit: 0.4 + 0.3 (roughness 0.11 > 0.10, also
    capped) = 0.7, costly, not lethal. Before, the second step window and the plane fit widened the
    band to cols 56-63."""
    from hybridtrav import GeometricTraversability

    heights = np.zeros((100, 100))
    heights[:, 60:] = 0.5
    grid = _map_of(heights)
    GeometricTraversability("warthog").compute(grid)
    cost = np.array(grid["geometric_cost"])
    assert np.flatnonzero(cost[50] >= 1.0).tolist() == [59, 60]
    assert np.array(grid["step_height"])[50, 59] == pytest.approx(0.5)
    assert np.array(grid["step_height"])[50, 58] == pytest.approx(0.0)
    assert math.degrees(np.array(grid["slope"])[50, 58]) == pytest.approx(36.87, abs=0.01)  # measured, kept
    assert cost[50, 58] == pytest.approx(0.7, abs=1e-6)
    assert cost[50, 50] < 0.05 and cost[50, 70] < 0.05


def test_a_ramp_beside_the_ledge_keeps_its_slope_verdict():
    """A 40 deg ramp starting 3 cells past the ledge: its own 3 x 3 range, 2 x 0.1 x tan 40 = 0.168 m,
    is above 2 x 0.1 x tan 30 = 0.115 m (steeper than the limit under the cell), so the step in its
    plane-fit window does not cap its slope: cols 65 on are lethal by slope (34-40 deg), as in the
    truth (lethal by slope from col 66 at the latest, some cells before it; within the scoring margin)."""
    from hybridtrav import GeometricTraversability

    cols = np.arange(100)
    heights = np.zeros((100, 100))
    heights[:, 60:] = 0.5
    heights += np.where(cols >= 63, (cols - 63) * 0.1 * math.tan(math.radians(40.0)), 0.0)[None, :]
    grid = _map_of(heights)
    GeometricTraversability("warthog").compute(grid)
    cost = np.array(grid["geometric_cost"])
    assert np.array(grid["step_height"])[50, 70] == pytest.approx(0.2 * math.tan(math.radians(40.0)), abs=1e-5)
    assert (cost[50, 65:96] >= 1.0).all()
    assert (cost[50, 61:65] < 1.0).all() and (cost[50, 59:61] >= 1.0).all()
    world = World(Terrain(heights, np.full(heights.shape, GRASS, np.uint8), (0.0, 0.0), 0.1))
    truth = traversability_truth(world)
    lethal = set(np.flatnonzero(truth.lethal[50, :96]).tolist())
    assert {59, 60} | set(range(66, 96)) <= lethal and not lethal & set(range(50, 59))


def test_a_step_exactly_at_the_limit_is_not_lethal():
    """A lone 0.25 m spike with n_crit = 12: the 9 cells of its wheel window see dh = 0.25 and count
    N = 9 of 12, so 0.25 x 9 / 12 = 0.1875 < tau and they read exactly tau = h_crit = 0.2 m. At the
    limit is not over it: not lethal (before the fix 0.2f > 0.2 held in double and they were). Two
    cells away the wheel window misses the spike: 0."""
    from hybridtrav import GeometricTraversability

    heights = np.zeros((40, 40))
    heights[20, 20] = 0.25
    grid = _map_of(heights)
    # slope and roughness limits out of reach: the 3 x 3 plane fit over the spike reads up to 30.5 deg
    # and 0.096 m, and only the step verdict is under test here
    GeometricTraversability({"critical_step": 0.2, "step_critical_cells": 12, "plane_fit_radius": 0.1,
                             "step_first_radius": 0.1, "step_second_radius": 0.4, "critical_slope": 1.2,
                             "critical_roughness": 0.5}).compute(grid)
    step = np.array(grid["step_height"])
    assert step[20, 20] == pytest.approx(0.2) and step[20, 21] == pytest.approx(0.2)
    assert step[20, 22] == pytest.approx(0.0)
    assert (np.array(grid["geometric_cost"])[19:22, 19:22] < 1.0).all()


def test_seed_23_ledge_top_is_not_lethal_its_edge_is():
    """The issue's patch: on world 23 the 0.5 m ledge's flat top beside its far edge (whose foot the
    drive never sees) was truly lethal by 'slope' while the map read ~0.02. No node whose 3 x 3
    window is flat may be lethal by geometry; the edge nodes are."""
    from hybridtrav.sim import generate_world

    world = generate_world(23)
    truth = traversability_truth(world, RobotLimits.from_robot("warthog", world.terrain.resolution))
    ledge = next(f for f in world.features if f.get("name") == "ledge" and f.get("step") == 0.5)
    x0, y0 = world.terrain.origin
    i, j = round((ledge["x"] - x0) / 0.1), round((ledge["y"] - y0) / 0.1)
    box = (slice(j - 30, j + 31), slice(i - 30, i + 31))
    flat = truth.step_m[box] < 1e-3
    geometric = truth.lethal[box] & (truth.semantic_cost[box] < 1.0)
    assert flat.sum() > 500 and not (flat & geometric).any()
    assert (geometric & (truth.step_m[box] > 0.4)).sum() > 50
