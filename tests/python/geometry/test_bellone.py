"""Bellone's functions, the UPD on point clouds and the footprint check from Python."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hybridtrav import (
    BelloneTraversability,
    FootprintChecker,
    GridMap,
    cost_from_traversability,
    unevenness_point_descriptor,
)
from hybridtrav.geometry.robots import (
    BelloneSettings,
    FootprintCheckSettings,
    FootprintConfig,
    RobotPreset,
    UpdSettings,
)


def flat_map(
    size: float = 2.1, resolution: float = 0.1, value: float = 0.0, layer: str = "elevation"
) -> GridMap:
    grid = GridMap(length=(size, size), resolution=resolution, center=(0.0, 0.0))
    grid.add_layer(layer, value)
    return grid


def surface(f, half: float = 1.0, step: float = 0.05) -> np.ndarray:
    """(N, 3) float32 points on z = f(x, y) over a regular grid."""
    axis = np.arange(-half, half + step / 2, step)
    x, y = np.meshgrid(axis, axis)
    return np.ascontiguousarray(
        np.stack([x.ravel(), y.ravel(), f(x, y).ravel()], axis=1), dtype=np.float32
    )


def preset(**bellone) -> RobotPreset:
    return RobotPreset(
        name="test",
        bellone=BelloneSettings(**bellone),
        footprint=FootprintConfig(length=0.3, width=0.3),
        upd=UpdSettings(voxel_size=0.0, normal_radius=0.15, descriptor_radius=0.3),
    )


def test_cost_from_traversability_is_one_minus_t():
    np.testing.assert_allclose(
        cost_from_traversability([1.0, 0.25, 0.0, 1.5]), [0.0, 0.75, 1.0, 0.0]
    )
    assert np.isnan(cost_from_traversability(np.nan))


def test_binary_and_elevation_on_a_hand_computed_map():
    grid = flat_map()
    grid["elevation"][:, 11:] = 0.15  # x > 0: 0.15 m above the reference
    grid["elevation"][:, :5] = -0.45
    bellone = BelloneTraversability(preset(z_max=0.3))
    bellone.compute(grid, "binary")
    bellone.compute(grid, "elevation")
    assert grid["binary_cost"][5, 8] == 0.0 and grid["binary_cost"][5, 15] == 0.0
    assert grid["binary_cost"][5, 2] == 1.0  # |z| = 0.45 > z_max
    assert grid["elevation_cost"][5, 15] == pytest.approx(0.5, abs=1e-5)  # 1 - (1 - 0.15 / 0.3)
    assert grid["elevation_cost"][5, 2] == 1.0


def test_roughness_index_over_the_footprint():
    # 3 x 3 footprint over {0 x 6, 0.3 x 3}: B = sqrt(0.03 - 0.01) = 0.1414; B_max 0.2 -> cost 0.7071.
    grid = flat_map()
    grid["elevation"][11:, :] = 0.3
    BelloneTraversability(preset(b_max=0.2)).compute(grid, "roughness_index")
    assert grid["roughness_index"][10, 10] == pytest.approx(math.sqrt(0.02), abs=1e-5)
    assert grid["roughness_index_cost"][10, 10] == pytest.approx(math.sqrt(0.02) / 0.2, abs=1e-4)
    assert grid["roughness_index_cost"][3, 3] == 0.0


def test_ramp_is_traversable_under_upd_but_uneven_under_the_roughness_index():
    """Bellone's Fig. 8: a regular 15 deg ramp."""
    g = math.tan(math.radians(15))
    grid = flat_map(size=4.1)
    grid["elevation"] = (g * (np.arange(41, dtype=np.float32) * 0.1 - 2.0))[None, :].repeat(41, 0)
    ramp = RobotPreset(
        name="ramp",
        bellone=BelloneSettings(b_max=0.05, theta_max=math.radians(30)),
        footprint=FootprintConfig(length=1.5, width=1.5),
        upd=UpdSettings(voxel_size=0.05, normal_radius=0.15, descriptor_radius=0.3),
    )
    bellone = BelloneTraversability(ramp)
    upd = bellone.rasterize_upd(grid, surface(lambda x, y: g * x, half=2.0))
    bellone.compute(grid, "roughness_index")
    assert len(upd) > 1000
    assert grid["upd_zeta"][20, 20] == pytest.approx(1.0, abs=1e-3)
    assert grid["upd_theta"][20, 20] == pytest.approx(math.radians(15), abs=math.radians(0.5))
    assert grid["upd_cost"][20, 20] == pytest.approx(0.0, abs=1e-3)  # UPD: even, traversable
    assert grid["roughness_index_cost"][20, 20] == 1.0  # B = 0.116 m > B_max: "uneven"


def test_upd_of_a_ridge_is_uneven_and_normals_point_up():
    g = math.tan(math.radians(30))
    upd = unevenness_point_descriptor(
        surface(lambda x, y: -g * np.abs(x)),
        UpdSettings(voxel_size=0.0, normal_radius=0.15, descriptor_radius=0.3),
    )
    ridge = np.argmin(np.hypot(upd.points[:, 0], upd.points[:, 1]))
    face = np.argmin(np.hypot(upd.points[:, 0] - 0.7, upd.points[:, 1]))
    assert 0.86 < upd.zeta[ridge] < 0.95  # tends to cos(30 deg) = 0.866
    assert upd.zeta[face] == pytest.approx(1.0, abs=1e-4)
    assert np.all(upd.normals[~np.isnan(upd.normals[:, 2]), 2] >= 0)


@pytest.mark.parametrize(
    "points, error, match",
    [
        (np.zeros((10, 3), dtype=np.float64), TypeError, "float32"),
        (np.zeros((10, 2), dtype=np.float32), ValueError, "shape"),
        (np.array([[0, 0, 0], [np.nan, 0, 0]], dtype=np.float32), ValueError, r"points\[1\]"),
        (np.zeros((0, 3), dtype=np.float32), ValueError, "empty"),
        ([[0.0, 0.0, 0.0]], TypeError, "numpy array"),
    ],
)
def test_upd_refuses_bad_points(points, error, match):
    with pytest.raises(error, match=match):
        unevenness_point_descriptor(points)


def test_bellone_refusals():
    grid = GridMap(length=(1.0, 1.0), resolution=0.1)
    with pytest.raises(KeyError, match="elevation"):
        BelloneTraversability().compute(grid, "elevation")
    with pytest.raises(KeyError, match="upd_zeta"):
        BelloneTraversability().compute(grid, "upd")
    with pytest.raises(ValueError, match="method"):
        BelloneTraversability().compute(grid, "fuzzy")
    with pytest.raises(ValueError):
        BelloneSettings(z_max=0.0)
    with pytest.raises(ValueError):
        UpdSettings(descriptor_radius=-1.0)


def test_footprint_check_lethal_mean_max_and_unknown_policies():
    grid = flat_map(value=0.2, layer="cost")  # 21 x 21 cells, (10, 10) at the origin
    grid["cost"][10, 10] = 0.8
    square = FootprintConfig(length=0.3, width=0.3)
    result = FootprintChecker(square).check(grid, (0.0, 0.0, 0.0), "cost")
    assert not result.lethal and result.cells == 9
    assert result.mean_cost == pytest.approx((8 * 0.2 + 0.8) / 9, abs=1e-6)
    assert result.max_cost == pytest.approx(0.8, abs=1e-6)
    grid["cost"][12, 10] = 1.0  # 0.2 m to the left of the origin
    bar = FootprintChecker(FootprintConfig(length=0.5, width=0.1))
    assert not bar.check(grid, (0.0, 0.0, 0.0), "cost").lethal
    assert bar.check(grid, (0.0, 0.0, math.pi / 2), "cost").lethal  # turned onto the lethal cell
    circle = FootprintChecker(FootprintConfig(shape="circle", radius=0.1))
    assert circle.check(grid, (0.0, 0.0, 0.0), "cost").cells == 5
    grid["cost"][9, 9:11] = np.nan  # 2 of the 9 cells unknown
    ignore = FootprintChecker(square, FootprintCheckSettings(unknown_policy="ignore")).check(
        grid, (0.0, 0.0, 0.0), "cost"
    )
    assert ignore.unknown_cells == 2 and not ignore.lethal
    fixed = FootprintChecker(
        square, FootprintCheckSettings(unknown_policy="fixed_cost", unknown_cost=0.65)
    )
    assert fixed.check(grid, (0.0, 0.0, 0.0), "cost").mean_cost == pytest.approx(
        (6 * 0.2 + 0.8 + 2 * 0.65) / 9, abs=1e-6
    )
    lethal = FootprintChecker(square, FootprintCheckSettings(unknown_policy="lethal"))
    assert lethal.check(grid, (0.0, 0.0, 0.0), "cost").lethal
    outside = FootprintChecker(square).check(grid, (5.0, 5.0, 0.0), "cost")
    assert outside.lethal and outside.unknown_fraction == 1.0


def test_footprint_check_refusals():
    grid = flat_map(layer="cost")
    checker = FootprintChecker("warthog")
    with pytest.raises(KeyError, match="geometric_cost"):
        checker.check(grid, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="finite"):
        checker.check(grid, (math.nan, 0.0, 0.0), "cost")
    with pytest.raises(ValueError):
        FootprintConfig(shape="polygon", vertices=[(0, 0), (1, 0)])
    with pytest.raises(ValueError):
        FootprintCheckSettings(max_unknown_fraction=1.5)
