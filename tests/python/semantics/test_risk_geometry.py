"""The geometric lethal probability under docs/lethal.md's definition (the core's LethalEvent.definition,
as RiskFusion runs it) and the slope-conditioned class prior and the segmenter's confusion (the core's
compute_risk), against values worked out by hand. Each geometric case runs on the core and on the
Python reference (risk_reference.py, the model the pipeline used to run in Python).

Warthog: h_crit 0.20 m over the 3 x 3 wheel window, s_crit 30 deg over one-sided differences of 4 cells
(0.4 m) at 0.1 m; bounds = elevation -/+ 2 sigma."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav import GridMap
from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.geometry.traversability import GeometricTraversability
from hybridtrav.layers import (GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST, RISK_COST,
                               TRAVERSABLE_PROBABILITY, semantic_count_layer)
from hybridtrav.semantics.risk import STEP_GROUND_SHARE, RiskFusion, load_slope_prior
from risk_reference import exceed_probability, lethal_probability

GEOMETRY = load_pipeline_config(None, {"robot": "warthog"}, use_environment=False).robot_preset().geometric


def map_of(elevation: np.ndarray, sigma: float) -> GridMap:
    rows, cols = elevation.shape
    grid = GridMap(length=(cols * 0.1, rows * 0.1), resolution=0.1, center=(0.0, 0.0))
    assert grid.shape == elevation.shape
    for name, values in (("elevation", elevation), ("variance", np.full(elevation.shape, sigma**2)),
                         ("upper_bound", elevation + 2 * sigma), ("lower_bound", elevation - 2 * sigma)):
        grid.add_layer(name)
        grid[name] = values.astype(np.float32)
    GeometricTraversability(GEOMETRY).compute(grid)
    return grid


def on_core(grid, share):
    return GeometricTraversability(GEOMETRY).compute_uncertainty(grid, 2.0, lethal_event="definition",
                                                                 step_ground_share=share)


def on_reference(grid, share):
    GeometricTraversability(GEOMETRY).compute_uncertainty(grid, 2.0)
    return lethal_probability(grid, GEOMETRY, 2.0, step_ground_share=share)


definition = pytest.mark.parametrize("lethal", [on_core, on_reference], ids=["core", "reference"])


def layer(grid, name):
    return np.array(grid[name], dtype=np.float64)


def q(z: float) -> float:
    """P(X > z), X standard normal."""
    return 0.5 * math.erfc(z / math.sqrt(2.0))


@definition
def test_a_ledge_is_lethal_only_where_the_wheel_window_holds_both_levels(lethal):
    elevation = np.zeros((20, 30))
    elevation[:, 15:] = 0.5  # a 0.5 m ledge between columns 14 and 15
    grid = lethal(map_of(elevation, 0.001), 1.0)
    step, p = layer(grid, "step_exceed_probability")[10], layer(grid, GEOMETRIC_LETHAL_PROBABILITY)[10]
    np.testing.assert_array_equal(step[12:18], [0, 0, 1, 1, 0, 0])  # t_g's 7 x 7 window would flag 11-18
    # slope: at column 14 the backward difference is 0, the forward one 1.25 -> they disagree -> 0
    np.testing.assert_array_equal(layer(grid, "slope_exceed_probability")[10, 8:22], 0)
    np.testing.assert_array_equal(p[12:18], [0, 0, 1, 1, 0, 0])
    # by default a step is the ground's with the measured share g: the probability is g, not 1
    shared = lethal(map_of(elevation, 0.001), STEP_GROUND_SHARE)
    np.testing.assert_allclose(layer(shared, GEOMETRIC_LETHAL_PROBABILITY)[10, 12:18],
                               np.array([0, 0, 1, 1, 0, 0]) * STEP_GROUND_SHARE, atol=1e-7)
    assert STEP_GROUND_SHARE == 0.52


@definition
def test_a_step_below_the_limit_whose_upper_bound_is_above_it(lethal):
    elevation = np.zeros((9, 9))
    elevation[:, 5:] = 0.15  # 0.15 m step, sigma 5 cm: upper bound 0.25 - (-0.10) = 0.35 m
    grid = lethal(map_of(elevation, 0.05), 1.0)
    sd = (0.35 - 0.15) / (2 * math.sqrt(2))  # 0.0707 m
    expected = q((0.2 - 0.15) / sd)  # 1 - Phi(0.707) = 0.2398
    assert layer(grid, "step_exceed_probability")[4, 4] == pytest.approx(expected, abs=1e-6)
    assert expected == pytest.approx(0.2398, abs=1e-4)
    # one level in the window: the raw step is 0, its upper bound 0.2 m: P(step > 0.2) = 1 - Phi(2.83)
    assert layer(grid, "step_exceed_probability")[4, 1] == pytest.approx(q(0.2 / sd), abs=1e-6)


@definition
def test_the_step_reads_the_centre_heights_as_the_cost_layer_does(lethal):
    # The elevations across a step's edge are means over both levels: they rise 0.1 m (under h_crit) where
    # the centre heights rise 0.25 m (docs/lethal.md fix 6). sigma 2 cm. Column 14's wheel window holds
    # both levels: the cost layer's step is 0.25 m, and so is the risk's; its spread is the elevations'
    # range under the bounds, u1 - e1 = 4 sigma: sd = 0.08 / (2 sqrt 2) = 0.028284 m.
    elevation = np.zeros((20, 30))
    elevation[:, 15:] = 0.1
    centre = np.where(np.arange(30) >= 15, 0.25, 0.0) * np.ones((20, 1))
    grids = {}
    unknown_15 = np.where(np.arange(30) == 15, np.nan, centre)
    for name, values in (("plain", None), ("centred", centre), ("fallback", unknown_15)):
        grid = map_of(elevation, 0.02)
        if values is not None:
            grid.add_layer("centre_height")
            grid["centre_height"] = values.astype(np.float32)
            GeometricTraversability(GEOMETRY).compute(grid)  # eq. 5's step reads the centre heights
        grids[name] = lethal(grid, 1.0)
    sd = 4 * 0.02 / (2 * math.sqrt(2))
    assert q((0.2 - 0.25) / sd) == pytest.approx(0.96145, abs=1e-5)
    assert layer(grids["centred"], "step_height")[10, 14] == pytest.approx(0.25, abs=1e-7)
    p_step = layer(grids["centred"], "step_exceed_probability")
    assert p_step[10, 14] == pytest.approx(q((0.2 - 0.25) / sd), abs=1e-5)
    p_lethal = layer(grids["centred"], GEOMETRIC_LETHAL_PROBABILITY)
    assert p_lethal[10, 14] == pytest.approx(p_step[10, 14], abs=1e-6)  # level: P_slope = 0
    assert p_step[10, 12] == pytest.approx(0.0, abs=1e-9)  # one level in the window
    plain = layer(grids["plain"], "step_exceed_probability")
    assert plain[10, 14] == pytest.approx(q(0.1 / sd), abs=1e-6)  # 2.0e-4
    # an unknown centre height stands for its elevation: column 14 sees 0, 0, 0.1; column 16 0.1, 0.25, 0.25
    fallback = layer(grids["fallback"], "step_exceed_probability")
    assert fallback[10, 14] == pytest.approx(q(0.1 / sd), abs=1e-6)
    assert fallback[10, 16] == pytest.approx(q((0.2 - 0.15) / sd), abs=1e-5)


@pytest.mark.parametrize("degrees, expected", [(40.0, 1.0), (20.0, 0.0)])
@definition
def test_an_incline_past_the_limit_is_lethal_by_slope(lethal, degrees, expected):
    rows, cols = 20, 20
    elevation = np.tile(np.arange(cols) * 0.1 * math.tan(math.radians(degrees)), (rows, 1))
    grid = lethal(map_of(elevation, 0.001), STEP_GROUND_SHARE)
    # the wheel window spans 0.2 m: a 40 deg incline rises 0.168 m over it (< h_crit), so the slope decides
    assert layer(grid, "slope_exceed_probability")[10, 10] == expected
    assert layer(grid, GEOMETRIC_LETHAL_PROBABILITY)[10, 10] == pytest.approx(expected, abs=1e-7)


@definition
def test_a_noisy_incline_near_the_limit_combines_slope_and_step(lethal):
    """25 deg, sigma 5 cm. Slope: each one-sided difference over 0.4 m has variance 2 * 0.0025 / 0.16 =
    0.03125 (both axes), |g| = tan 25 = 0.46631, sd 0.17678: P_s = Q((tan s_crit - tan 25) / 0.17678) =
    Q(0.62814) = 0.2649 (the Warthog's s_crit is 0.5236 rad, 30.0001 deg). Step: the wheel window (3 x 3) rises 0.2 tan 25 = 0.09326 m, its bounds 0.2 m
    more (4 sigma), sd = 0.2 / (2 sqrt 2) = 0.07071: P = Q(1.5096) = 0.06557, times g 0.52 = 0.03410.
    Roughness (0 here) is not a lethal event: P_lethal = 1 - (1 - 0.2649)(1 - 0.0341) = 0.2899."""
    elevation = np.tile(np.arange(20) * 0.1 * math.tan(math.radians(25.0)), (20, 1))
    grid = lethal(map_of(elevation, 0.05), STEP_GROUND_SHARE)
    t25, t30 = math.tan(math.radians(25.0)), math.tan(GEOMETRY.critical_slope)
    p_slope = q((t30 - t25) / math.sqrt(2 * 0.05**2 / 0.4**2))
    p_step = STEP_GROUND_SHARE * q((0.2 - 0.2 * t25) / (0.2 / (2 * math.sqrt(2))))
    assert (p_slope, p_step) == pytest.approx((0.2649, 0.03410), abs=1e-4)
    assert layer(grid, "slope_exceed_probability")[10, 10] == pytest.approx(p_slope, abs=1e-6)
    assert layer(grid, "step_exceed_probability")[10, 10] == pytest.approx(p_step, abs=1e-6)
    assert layer(grid, GEOMETRIC_LETHAL_PROBABILITY)[10, 10] == pytest.approx(1 - (1 - p_slope) * (1 - p_step), abs=1e-6)
    assert layer(grid, "roughness_exceed_probability")[10, 10] == 0.0


@definition
def test_unknown_elevation_stays_unknown(lethal):
    elevation = np.zeros((15, 15))
    elevation[7, 7] = np.nan
    grid = lethal(map_of(elevation, 0.01), STEP_GROUND_SHARE)
    assert np.isnan(layer(grid, GEOMETRIC_LETHAL_PROBABILITY)[7, 7])
    assert layer(grid, GEOMETRIC_LETHAL_PROBABILITY)[7, 8] == 0.0


def test_the_definition_mode_refuses_bad_settings():
    grid = map_of(np.zeros((9, 9)), 0.01)
    traversability = GeometricTraversability(GEOMETRY)
    with pytest.raises(ValueError, match="lethal_event"):
        traversability.compute_uncertainty(grid, 2.0, lethal_event="sometimes")
    for share in (0.0, 1.5, float("nan")):
        with pytest.raises(ValueError, match="step_ground_share"):
            traversability.compute_uncertainty(grid, 2.0, lethal_event="definition", step_ground_share=share)
        with pytest.raises(ValueError, match="step_ground_share"):
            RiskFusion(step_ground_share=share)


def test_exceed_probability_hard_threshold_and_tails():
    np.testing.assert_array_equal(exceed_probability(np.array([0.1, 0.3]), 0.0, 0.2), [0.0, 1.0])
    assert exceed_probability(np.array([0.2]), np.array([0.05]), 0.2)[0] == pytest.approx(0.5)
    assert exceed_probability(np.array([0.0]), np.array([0.01]), 0.2)[0] == 0.0  # 20 sd below
    assert np.isnan(exceed_probability(np.array([np.nan]), 0.1, 0.2)[0])


SLOPE_PRIOR = """frequencies: {grass: 0.8, water: 0.2}
by_slope:
  - below_deg: 1.0
    frequencies: {grass: 0.5, water: 0.5}
  - below_deg: 90.0
    frequencies: {grass: 1.0}
"""


def test_the_prior_follows_the_ground_slope(tmp_path):
    path = tmp_path / "prior.yaml"
    path.write_text(SLOPE_PRIOR)
    fusion = RiskFusion(prior=path, cvar_alpha=0.9)
    edges, table = load_slope_prior(path, fusion.cost_table)
    assert edges == pytest.approx((math.radians(1.0),)) and table.shape == (2, len(fusion.class_ids))
    grid = GridMap(length=(3.0, 1.0), resolution=1.0, center=(0.0, 0.0))
    for name, value in (("elevation", 0.0), (GEOMETRIC_LETHAL_PROBABILITY, 0.0), (GEOMETRIC_SAFE_COST, 0.0)):
        grid.add_layer(name, value)
    grid.add_layer(semantic_count_layer(3), 0.0)  # no class evidence anywhere: LIDAR-only cells
    grid.add_layer("slope")
    grid["slope"] = np.array([[0.0, math.radians(5.0), np.nan]], np.float32)  # level, 5 deg, unknown
    fusion.compute(grid)
    # level: half water; 5 deg: grass only (hazards absent: the cell may read free of class risk,
    # a grass atom 0.5 * 0.1); unknown slope: the pooled table, 20 % water >= 1 - alpha -> lethal
    np.testing.assert_allclose(layer(grid, TRAVERSABLE_PROBABILITY)[0], [0.5, 1.0, 0.8], atol=1e-6)
    np.testing.assert_allclose(layer(grid, RISK_COST)[0], [1.0, 0.05, 1.0], atol=1e-6)


def test_bad_slope_bins_are_refused(tmp_path):
    path = tmp_path / "prior.yaml"
    path.write_text(SLOPE_PRIOR.replace("below_deg: 1.0", "below_deg: 95.0"))
    with pytest.raises(ValueError, match="below_deg"):
        RiskFusion(prior=path)
    path.write_text(SLOPE_PRIOR.replace("{grass: 1.0}", "{grass: 0.7}"))
    with pytest.raises(ValueError, match=r"by_slope\[1\].*sum to 1"):
        RiskFusion(prior=path)


def test_the_segmenters_confusion_maps_its_counts_to_the_true_classes():
    from hybridtrav.semantics.risk import counted_class_ids

    fusion = RiskFusion(prior={"grass": 1.0}, cvar_alpha=0.9)
    ids = counted_class_ids(fusion.cost_table)
    confusion = np.eye(len(ids))
    grass, water = ids.index(3), ids.index(6)
    confusion[grass] = 0.0
    confusion[grass, grass] = confusion[grass, water] = 0.5  # "grass" is water half of the time
    confused = RiskFusion(prior={"grass": 1.0}, cvar_alpha=0.9, confusion=confusion)
    evidence = GridMap(length=(1.0, 1.0), resolution=1.0, center=(0.5, 0.5))
    evidence.add_layer(semantic_count_layer(3), 1.0)  # seen once as grass
    out = []
    for f in (fusion, confused):
        grid = GridMap(length=(1.0, 1.0), resolution=1.0, center=(0.5, 0.5))
        for name in ("elevation", GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST):
            grid.add_layer(name, 0.0)
        f.compute(grid, evidence)
        out.append(float(layer(grid, TRAVERSABLE_PROBABILITY)[0, 0]))
        assert semantic_count_layer(3) not in grid.layers  # the mapped counts do not stay in the map
    # p = (c M + s0 pi) / (1 + s0): water (0.5 + 0) / 2 = 0.25
    assert out == pytest.approx([1.0, 0.75], abs=1e-6)
    bad = confusion.copy()
    bad[grass, water] = 0.9
    with pytest.raises(ValueError, match="sum to 1"):
        RiskFusion(confusion=bad)


def test_the_core_refuses_bad_slope_priors_and_confusions_naming_the_problem():
    from hybridtrav import _core

    grid = GridMap(length=(1.0, 1.0), resolution=1.0, center=(0.5, 0.5))
    for name in ("elevation", GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST, "slope"):
        grid.add_layer(name, 0.0)

    def risk(**settings):
        _core.compute_risk(grid, grid, [3, 6], [0.1, 1.0], [0.8, 0.2], **settings)

    with pytest.raises(ValueError, match="1 slope_bin_edges make 2 bins, but there are 1 slope_priors"):
        risk(slope_bin_edges=[0.1], slope_priors=[[1.0, 0.0]])
    with pytest.raises(ValueError, match=r"slope_priors\[1\] must sum to 1"):
        risk(slope_bin_edges=[0.1], slope_priors=[[1.0, 0.0], [0.5, 0.0]])
    with pytest.raises(ValueError, match="confusion must be 2 x 2"):
        risk(confusion=[[1.0, 0.0]])
    with pytest.raises(ValueError, match=r"confusion row 1 \(class 6\) must sum to 1"):
        risk(confusion=[[1.0, 0.0], [0.3, 0.3]])
    with pytest.raises(ValueError, match="finite and >= 0"):
        risk(confusion=[[float("nan"), 1.0], [0.0, 1.0]])
    risk(slope_bin_edges=[0.1], slope_priors=[[1.0, 0.0], [0.5, 0.5]], confusion=[[1.0, 0.0], [0.0, 1.0]])
