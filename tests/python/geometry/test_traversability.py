"""GeometricTraversability from Python: known slopes, steps, noise, unknown cells, presets, refusals."""

from __future__ import annotations

import math

import hybridtrav
import numpy as np
import pytest
from hybridtrav import GeometricTraversability, GeometricTraversabilityConfig, GridMap
from hybridtrav.geometry.robots import load_robot_preset, robot_preset_names

LAYERS = ("slope", "roughness", "step_height", "geometric_cost")


def elevation_map(f, size: float = 4.0, resolution: float = 0.1) -> GridMap:
    """A size x size map at `resolution` whose elevation is f(x, y) at the cell centres."""
    grid = GridMap(length=(size, size), resolution=resolution, center=(0.0, 0.0))
    grid.add_layer("elevation")
    rows, cols = grid.shape
    x0, y0 = grid.position_of(0, 0)
    x = x0 + resolution * np.arange(cols)[None, :]
    y = y0 + resolution * np.arange(rows)[:, None]
    grid["elevation"] = np.ascontiguousarray(
        np.broadcast_to(f(x, y), (rows, cols)), dtype=np.float32
    )
    return grid


@pytest.mark.parametrize("degrees", [0.0, 10.0, 30.0, 45.0])
def test_planes_give_their_slope(degrees):
    g = math.tan(math.radians(degrees))
    grid = elevation_map(lambda x, y: 3.0 + g * (0.6 * x + 0.8 * y))
    GeometricTraversability({"critical_step": 5.0, "critical_slope": 1.5}).compute(grid)
    slope = grid["slope"]
    known = ~np.isnan(slope)
    assert known.sum() > 0.9 * slope.size  # only the corners lack a fit
    assert np.max(np.abs(np.degrees(slope[known]) - degrees)) < 0.5
    assert np.nanmax(grid["roughness"]) < 1e-3


def test_a_20cm_step_reads_20cm():
    grid = elevation_map(lambda x, y: np.where(x < 0, 0.0, 0.2) + 0 * y, resolution=0.05)
    GeometricTraversability({"critical_step": 0.3}).compute(grid)
    col = grid.index_of(0.0, 0.0)[1]  # first high column
    step = grid["step_height"]
    assert np.all(np.abs(step[:, col - 1 : col + 1] - 0.20) <= 0.01)
    assert np.all(step[:, col + 20] == 0.0)  # far from the edge: flat


def test_noise_of_known_sigma_gives_roughness_close_to_sigma():
    # 35 x 35 windows (1 m radius at 0.05 m): a sample std over 1222 dof spreads by 2 %, so the
    # median over the interior lies within 3 % of sigma.
    sigma = 0.03
    rng = np.random.default_rng(5)
    grid = elevation_map(
        lambda x, y: rng.normal(0.0, sigma, size=(120, 120)) + 0 * x * y, size=6.0, resolution=0.05
    )
    GeometricTraversability({"plane_fit_radius": 1.0, "critical_roughness": 0.5}).compute(grid)
    inner = grid["roughness"][17:-17, 17:-17]
    assert abs(np.median(inner) / sigma - 1.0) < 0.03
    assert np.all(np.abs(inner / sigma - 1.0) < 0.10)


def test_cost_is_one_exactly_past_a_critical_value_and_below_one_just_under():
    s = math.radians(30.0)
    grid = elevation_map(lambda x, y: math.tan(s) * x + 0 * y)
    weights = {
        "weight_slope": 1.0,
        "weight_roughness": 0.0,
        "weight_step": 0.0,
        "critical_step": 5.0,
    }
    GeometricTraversability(dict(critical_slope=0.99 * s, **weights)).compute(grid)
    assert grid["geometric_cost"][20, 20] == 1.0
    GeometricTraversability(dict(critical_slope=1.01 * s, **weights)).compute(grid)
    assert grid["geometric_cost"][20, 20] == pytest.approx(1 / 1.01, abs=1e-5)
    assert grid["geometric_cost"][20, 20] < 1.0


def test_unknown_cells_and_map_edges():
    grid = elevation_map(lambda x, y: 0.1 * x + 0 * y)
    elevation = grid["elevation"]
    elevation[10:13, 10:13] = np.nan
    GeometricTraversability().compute(grid)  # plane fit radius 0.3 m: 5 x 5 windows, >= 13 valid
    for name in LAYERS:
        assert np.all(np.isnan(grid[name][10:13, 10:13])), name  # unknown stays unknown
    assert not np.isnan(grid["slope"][9, 11])  # beside the hole: 19 of 25 valid
    assert np.isnan(grid["slope"][0, 0]) and np.isnan(
        grid["geometric_cost"][0, 0]
    )  # corner: 9 of 25
    assert grid["slope"][0, 20] == pytest.approx(math.atan(0.1), abs=1e-5)  # edge: 15 of 25


def test_missing_elevation_layer_is_a_key_error():
    grid = GridMap(length=(2.0, 2.0), resolution=0.1)
    with pytest.raises(KeyError, match="elevation"):
        GeometricTraversability().compute(grid)
    with pytest.raises(TypeError, match="GridMap"):
        GeometricTraversability().compute(np.zeros((4, 4), dtype=np.float32))


@pytest.mark.parametrize(
    "bad",
    [
        {"critical_slope": 0.0},
        {"critical_roughness": -0.1},
        {"critical_step": 0.0},
        {"critical_slope": 2.0},
        {"plane_fit_radius": 0.0},
        {"step_first_radius": -0.1},
        {"step_second_radius": 0.0},
        {"weight_slope": 0.5, "weight_roughness": 0.5, "weight_step": 0.5},
        {"min_valid_fraction": 0.0},
        {"not_a_field": 1.0},
    ],
)
def test_bad_configs_are_refused(bad):
    with pytest.raises(ValueError):
        GeometricTraversability(bad)


def test_core_config_validates_too():
    core = hybridtrav._core.GeometricConfig()
    core.weight_step = 0.9
    with pytest.raises(ValueError, match="sum to 1"):
        core.validate()


def test_presets_load_and_run():
    assert {"warthog", "small_wheeled"} <= set(robot_preset_names())
    warthog = load_robot_preset("warthog")
    assert warthog.footprint.length == 1.52 and warthog.footprint.width == 1.38
    assert warthog.geometric.critical_slope == pytest.approx(math.radians(30), abs=1e-4)
    small = load_robot_preset("small_wheeled")
    assert small.geometric.critical_step < warthog.geometric.critical_step
    grid = elevation_map(lambda x, y: 0.0 * x + 0.0 * y)
    GeometricTraversability("warthog").compute(grid)
    assert np.nanmax(grid["geometric_cost"]) == 0.0
    assert isinstance(GeometricTraversability(warthog).config, GeometricTraversabilityConfig)


def test_bad_preset_files(tmp_path):
    with pytest.raises(FileNotFoundError, match="warthog"):
        load_robot_preset("no_such_robot")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ngeometric:\n  critical_step: -1\n")
    with pytest.raises(ValueError, match="critical_step"):
        load_robot_preset(bad)
    bad.write_text("- 1\n- 2\n")
    with pytest.raises(TypeError, match="mapping"):
        load_robot_preset(bad)


def test_far_from_the_origin_and_after_a_move_the_layers_are_the_same():
    rng = np.random.default_rng(2)
    heights = (0.2 * rng.standard_normal((40, 40))).astype(np.float32)
    near = GridMap(length=(4.0, 4.0), resolution=0.1, center=(0.0, 0.0))
    far = GridMap(length=(4.0, 4.0), resolution=0.1, center=(10000.0, -5000.0))
    for grid in (near, far):
        grid.add_layer("elevation")
        grid["elevation"] = heights
        GeometricTraversability().compute(grid)
    for name in LAYERS:
        np.testing.assert_array_equal(near[name], far[name])
    # A moved map (circular buffer not in logical order) gives the layers of its logical content.
    near.move_to(1.0, 0.5)
    moved = np.array(near["elevation"])
    GeometricTraversability().compute(near)
    fresh = GridMap(length=(4.0, 4.0), resolution=0.1, center=near.center)
    fresh.add_layer("elevation")
    fresh["elevation"] = moved
    GeometricTraversability().compute(fresh)
    for name in LAYERS:
        np.testing.assert_array_equal(near[name], fresh[name])
