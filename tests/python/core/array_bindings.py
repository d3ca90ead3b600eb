"""The array-taking bindings of hybridtrav._core, each as one call on one argument (test_array_inputs.py).

Each entry of BINDINGS holds an argument in its plain C-contiguous form and the call that consumes
it, returning something comparable bit for bit.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hybridtrav import _core

RNG = np.random.default_rng(17)
POINTS = np.column_stack([RNG.uniform(-1.5, 1.5, (60, 2)), RNG.uniform(-2.2, -1.6, 60)]).astype(
    np.float32
)
SENSOR_AT = np.array(
    [[1, 0, 0, 0.05], [0, 1, 0, 0.05], [0, 0, 1, 2.0], [0, 0, 0, 1]], dtype=np.float64
)
COVARIANCE = np.diag([0.01, 0.01, 0.0, 0.001, 0.001, 0.002]).astype(np.float64)
K = np.array([[100.0, 0.0, 50.0], [0.0, 100.0, 40.0], [0.0, 0.0, 1.0]])


def mapper_config() -> _core.MapperConfig:
    config = _core.MapperConfig()
    config.length_x = config.length_y = 4.0
    config.resolution = 0.5
    config.sensor.type = "laser"
    config.sensor.range_sigma = 0.1
    config.preprocessing.min_range = 0.0
    config.fusion.slope_prior = 0.0
    config.cleanup.enabled = False
    return config


def layers_of(grid) -> dict[str, np.ndarray]:
    return {name: np.array(grid[name]) for name in grid.layers}


def integrate_points(points):
    mapper = _core.ElevationMapper(mapper_config())
    stats = mapper.integrate(points, SENSOR_AT, None, 0.0)
    return stats, layers_of(mapper.snapshot(None))


def integrate_pose(T):
    mapper = _core.ElevationMapper(mapper_config())
    stats = mapper.integrate(POINTS, T, None, 0.0)
    return stats, layers_of(mapper.snapshot(None))


def integrate_covariance(covariance):
    mapper = _core.ElevationMapper(mapper_config())
    mapper.integrate(POINTS, SENSOR_AT, COVARIANCE * 0.5, 0.0)
    mapper.integrate(POINTS, SENSOR_AT, covariance, 1.0)
    return layers_of(mapper.snapshot(None))


def predict(covariance):
    mapper = _core.ElevationMapper(mapper_config())
    mapper.integrate(POINTS, SENSOR_AT, np.zeros((6, 6)), 0.0)
    mapper.predict(covariance, 1.0)
    return layers_of(mapper.snapshot(None))


def set_layer(values):
    grid = _core.GridMap((3.0, 2.0), 0.5, (0.0, 0.0))
    grid.add_layer("elevation")
    grid["elevation"] = values
    return np.array(grid["elevation"])


def cells_in_polygon(vertices):
    return _core.GridMap((4.0, 4.0), 0.5, (0.0, 0.0)).cells_in_polygon(vertices)


def camera_from(K_array):
    c = _core.PinholeCamera(K_array, 100, 80, np.array([-0.1, 0.02, 0.001, 0.0005]))
    return c.K, c.distortion, c.project(POINTS[:, [0, 1, 2]] * [1, 1, -1])


def camera_distortion(distortion):
    return _core.PinholeCamera(K, 100, 80, distortion).project(np.abs(POINTS) + [0, 0, 1])


def project(points):
    return _core.PinholeCamera(K, 100, 80).project(points)


def cost_table(skip: np.ndarray) -> np.ndarray:
    """Costs 0..1 by class id; NaN for the no-update classes (a class is one or the other)."""
    return np.where(skip, np.nan, np.linspace(0.0, 1.0, 256)).astype(np.float32)


def projector(cost_by_class=None, no_update=None):
    skip = (np.arange(256) == 7) if no_update is None else no_update
    costs = cost_table(np.asarray(skip)) if cost_by_class is None else cost_by_class
    return _core.SemanticProjectorCore(
        _core.PinholeCamera(K, 100, 80), costs, skip, occlusion=False
    )


def looking_along_x() -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
    T[:3, 3] = -T[:3, :3] @ [-3.0, 0.0, 1.0]
    return T


MASK = (np.arange(80 * 100).reshape(80, 100) % 11 + 3).astype(np.uint8)


def project_cells(p, mask=MASK, T=None):
    grid = _core.GridMap((4.0, 4.0), 0.5, (0.0, 0.0))
    grid.add_layer("elevation", 0.0)
    stats = p.update(grid, mask, looking_along_x() if T is None else T)
    return (stats.updated, stats.in_view), layers_of(grid)


def upd(points):
    result = _core.compute_upd(points, _core.UpdConfig())
    return result.points, result.normals, result.zeta, result.theta


def roughness(cells):
    grid = _core.GridMap((4.0, 4.0), 0.5, (0.0, 0.0))
    grid.add_layer("elevation")
    grid["elevation"] = np.arange(64, dtype=np.float32).reshape(8, 8) ** 1.5
    return _core.roughness_index(grid, cells, "elevation")


def footprint_check(vertices):
    grid = _core.GridMap((4.0, 4.0), 0.5, (0.0, 0.0))
    grid.add_layer("cost")
    grid["cost"] = (np.arange(64, dtype=np.float32).reshape(8, 8) % 7) / 7
    config = _core.FootprintCheckConfig()
    config.unknown_policy = "ignore"
    result = _core.check_footprint(
        grid, "cost", (0.1, -0.2, 0.3), _core.Footprint.polygon(vertices), config
    )
    return result.cells, result.mean_cost, result.max_cost, result.lethal


def viewpoint(v):
    config = _core.UpdConfig()
    config.viewpoint = v
    return config.viewpoint


SQUARE = np.array([[-1.2, -1.0], [1.3, -0.9], [1.1, 1.4], [-0.8, 1.2]])

# name -> (the argument in its plain form, the call that consumes it)
BINDINGS: dict[str, tuple[np.ndarray, Callable]] = {
    "ElevationMapper.integrate points": (POINTS, integrate_points),
    "ElevationMapper.integrate T_map_sensor": (SENSOR_AT, integrate_pose),
    "ElevationMapper.integrate pose_covariance": (COVARIANCE, integrate_covariance),
    "ElevationMapper.predict pose_covariance": (COVARIANCE * 2.0, predict),
    "GridMap.__setitem__": (np.arange(24, dtype=np.float32).reshape(4, 6) * 0.5, set_layer),
    "GridMap.cells_in_polygon": (SQUARE, cells_in_polygon),
    "PinholeCamera K": (K, camera_from),
    "PinholeCamera distortion": (np.array([-0.1, 0.02, 0.001, 0.0005, 0.003]), camera_distortion),
    "PinholeCamera.project float32": (np.abs(POINTS) + np.float32(1.0), project),
    "PinholeCamera.project float64": ((np.abs(POINTS) + 1.0).astype(np.float64), project),
    "SemanticProjectorCore cost_by_class": (
        cost_table(np.arange(256) == 7),
        lambda a: project_cells(projector(a)),
    ),
    "SemanticProjectorCore no_update": (
        np.arange(256) % 5 == 0,
        lambda a: project_cells(projector(no_update=a)),
    ),
    "SemanticProjectorCore.update class_mask": (MASK, lambda a: project_cells(projector(), mask=a)),
    "SemanticProjectorCore.update T_camera_map": (
        looking_along_x(),
        lambda a: project_cells(projector(), T=a),
    ),
    "compute_upd": (POINTS * 0.2, upd),
    "Footprint.polygon": (SQUARE, footprint_check),
    "roughness_index cells": (
        np.array([[1, 1], [2, 3], [5, 6], [7, 7]], dtype=np.int32),
        roughness,
    ),
    "cost_from_traversability": (
        np.array([[0.0, 0.3], [np.nan, 1.2]]),
        _core.cost_from_traversability,
    ),
    "UpdConfig.viewpoint": (np.array([0.5, -1.0, 2.0]), viewpoint),
}
