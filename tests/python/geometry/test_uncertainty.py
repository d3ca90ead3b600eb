"""Geometric exceedance probabilities (C++ geometric_uncertainty.hpp) against hand-computed Gaussians."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav import GeometricTraversability, GridMap, _core
from hybridtrav.layers import (GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST, STEP_EXCEED_PROBABILITY,
                               SLOPE_EXCEED_PROBABILITY)


def phi(z: float) -> float:
    return 0.5 * math.erfc(-z / math.sqrt(2.0))


def step_map(height: float, sigma: float, s: float = 2.0) -> GridMap:
    """4 m x 4 m at 0.1 m, a straight step of `height` at x = 0, every cell with std `sigma` and the
    mapper's bounds elevation -/+ s sigma."""
    grid = GridMap(length=(4.0, 4.0), resolution=0.1, center=(0.0, 0.0))
    x = grid.position_of(0, 0)[0] + 0.1 * np.arange(grid.shape[1])
    elevation = np.where(x[None, :] > 0, height, 0.0).repeat(grid.shape[0], 0).astype(np.float32)
    for name, value in (("elevation", elevation), ("variance", np.full_like(elevation, sigma**2)),
                        ("lower_bound", elevation - s * sigma), ("upper_bound", elevation + s * sigma)):
        grid.add_layer(name)
        grid[name] = value
    return grid


def test_step_below_the_limit_whose_upper_bound_is_above_it():
    grid = step_map(0.15, 0.05)  # warthog: h_crit 0.2 m; upper bound of the step 0.25 - (-0.1) = 0.35 m
    geometry = GeometricTraversability("warthog")
    geometry.compute(grid)
    geometry.compute_uncertainty(grid, 2.0)
    row, col = grid.index_of(0.05, 0.0)
    step = float(np.array(grid["step_height"])[row, col])
    assert step == pytest.approx(0.15, abs=1e-6)
    assert float(np.array(grid["geometric_cost"])[row, col]) < 1.0  # the mean is traversable
    sd = (0.35 - 0.15) / (2.0 * math.sqrt(2.0))  # = sqrt(2) * 0.05: difference of two cells of sd 0.05
    expected = 1.0 - phi((0.2 - 0.15) / sd)  # 0.2398
    assert float(np.array(grid[STEP_EXCEED_PROBABILITY])[row, col]) == pytest.approx(expected, abs=1e-4)
    assert float(np.array(grid[GEOMETRIC_LETHAL_PROBABILITY])[row, col]) >= expected - 1e-6
    far = grid.index_of(-1.5, 0.0)  # flat ground, but the max - min of two cells of sd 0.05 may reach 0.2 m
    assert float(np.array(grid[STEP_EXCEED_PROBABILITY])[far]) == pytest.approx(1.0 - phi(0.2 / sd), abs=1e-4)
    assert float(np.array(grid[GEOMETRIC_SAFE_COST])[far]) == pytest.approx(0.0, abs=1e-6)


def test_certain_heights_give_the_hard_threshold():
    grid = step_map(0.15, 0.0)
    geometry = GeometricTraversability("warthog")
    geometry.compute(grid)
    geometry.compute_uncertainty(grid)
    assert np.nanmax(np.array(grid[STEP_EXCEED_PROBABILITY])) == 0.0
    high = step_map(0.3, 0.0)
    geometry.compute(high)
    geometry.compute_uncertainty(high)
    # step and slope become hard thresholds; roughness keeps the sampling spread of its few cells
    step = np.array(high["step_height"])
    known = np.isfinite(step)
    np.testing.assert_array_equal(np.array(high[STEP_EXCEED_PROBABILITY])[known], (step[known] > 0.2).astype(np.float32))
    assert (np.array(high[GEOMETRIC_LETHAL_PROBABILITY])[known & (step > 0.2)] == 1.0).all()


def test_slope_spread_from_the_plane_fit():
    """A 20 deg ramp (warthog limit 30 deg) with sigma 0.2 m: sd of the gradient sqrt(v / Sxx)."""
    grid = step_map(0.0, 0.2)
    x = grid.position_of(0, 0)[0] + 0.1 * np.arange(grid.shape[1])
    grid["elevation"] = np.tile((math.tan(math.radians(20)) * x).astype(np.float32), (grid.shape[0], 1))
    geometry = GeometricTraversability("warthog")
    geometry.compute(grid)
    geometry.compute_uncertainty(grid)
    h = max(1, round((math.sqrt(math.pi) * geometry.config.plane_fit_radius / 0.1 - 1) / 2))  # 0.5 m -> 4 (9 x 9)
    side = 2 * h + 1
    sxx = 0.01 * side * h * (h + 1) * side / 3.0
    sd = math.sqrt(0.04 / sxx)
    expected = 1.0 - phi((math.tan(math.radians(30)) - math.tan(math.radians(20))) / sd)
    centre = grid.index_of(0.0, 0.0)
    assert float(np.array(grid[SLOPE_EXCEED_PROBABILITY])[centre]) == pytest.approx(expected, abs=2e-3)


def test_missing_mapper_layers_are_named():
    grid = GridMap(length=(2.0, 2.0), resolution=0.1, center=(0.0, 0.0))
    grid.add_layer("elevation", 0.0)
    geometry = GeometricTraversability()
    geometry.compute(grid)
    with pytest.raises(KeyError, match="variance"):
        geometry.compute_uncertainty(grid)


def test_exceed_probability_is_a_gaussian_tail():
    assert _core.exceed_probability(0.15, 0.05, 0.2) == pytest.approx(1 - phi(1.0), abs=1e-6)
    assert _core.exceed_probability(0.25, 0.0, 0.2) == 1.0
    assert math.isnan(_core.exceed_probability(float("nan"), 0.1, 0.2))
