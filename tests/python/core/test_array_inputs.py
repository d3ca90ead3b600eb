"""Every array-taking binding of hybridtrav._core accepts the arrays real programs hand it.

An array that crossed a process boundary (pickle: a process pool, Ray, a DataLoader worker), a
read-only buffer (numpy.frombuffer), a memory map (numpy.memmap, numpy.load(mmap_mode="r")), a
strided slice, a Fortran-order array and the other byte order of the right dtype must each give
results identical to the plain C-contiguous array's. A wrong dtype is refused with a TypeError that
names the argument and the conversion to make (never converted silently: float64 -> float32 rounds).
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


def strided(a: np.ndarray) -> np.ndarray:
    wide = np.zeros(a.shape[:-1] + (2 * a.shape[-1],), dtype=a.dtype)
    wide[..., ::2] = a
    view = wide[..., ::2]
    assert not view.flags.c_contiguous
    return view


def memmap(a: np.ndarray, folder: Path) -> np.ndarray:
    path = folder / "array.bin"
    a.tofile(path)
    return np.memmap(path, dtype=a.dtype, mode="r", shape=a.shape)


def npy_mmap(a: np.ndarray, folder: Path) -> np.ndarray:
    np.save(folder / "array.npy", a)
    return np.load(folder / "array.npy", mmap_mode="r")


def other_byte_order(a: np.ndarray) -> np.ndarray:
    swapped = a.astype(a.dtype.newbyteorder("S"))
    assert a.dtype.itemsize == 1 or not swapped.dtype.isnative
    return swapped


INPUT_KINDS: dict[str, Callable[[np.ndarray, Path], np.ndarray]] = {
    "pickled": lambda a, _: pickle.loads(pickle.dumps(a)),
    "frombuffer (read-only)": lambda a, _: np.frombuffer(a.tobytes(), dtype=a.dtype).reshape(
        a.shape
    ),
    "numpy.memmap": memmap,
    "numpy.load mmap_mode=r": npy_mmap,
    "strided slice": lambda a, _: strided(a),
    "Fortran order": lambda a, _: np.asfortranarray(a) if a.ndim > 1 else a[::-1][::-1],
    "other byte order": lambda a, _: other_byte_order(a),
}


def assert_identical(got, expected, where: str = "") -> None:
    if isinstance(expected, dict):
        assert set(got) == set(expected), where
        for key in expected:
            assert_identical(got[key], expected[key], f"{where}[{key!r}]")
    elif isinstance(expected, (tuple, list)):
        assert len(got) == len(expected), where
        for i, (g, e) in enumerate(zip(got, expected)):
            assert_identical(g, e, f"{where}[{i}]")
    elif isinstance(expected, np.ndarray):
        got = np.asarray(got)
        assert got.dtype == expected.dtype and got.shape == expected.shape, where
        assert np.array_equal(got, expected, equal_nan=got.dtype.kind == "f"), (
            where
        )  # bit-for-bit values
    else:
        assert got == expected, where


@pytest.mark.parametrize("kind", INPUT_KINDS)
@pytest.mark.parametrize("binding", BINDINGS)
def test_every_input_kind_gives_the_plain_arrays_result(binding, kind, tmp_path):
    plain, call = BINDINGS[binding]
    variant = INPUT_KINDS[kind](plain, tmp_path)
    assert np.array_equal(variant, plain, equal_nan=True)
    assert variant.dtype.newbyteorder("=") == plain.dtype  # the same values, byte order aside
    assert_identical(call(variant), call(plain), binding)


def test_a_pickled_array_has_an_equal_but_distinct_dtype():
    # The situation of the defect: equality holds, identity does not (except for cached builtins).
    clone = pickle.loads(pickle.dumps(POINTS))
    assert clone.dtype == np.float32
    assert (
        integrate_points(clone)[0]["accepted_points"]
        == integrate_points(POINTS)[0]["accepted_points"]
        > 0
    )


def test_a_read_only_input_is_not_written():
    points = np.frombuffer(POINTS.tobytes(), dtype=np.float32).reshape(POINTS.shape)
    assert not points.flags.writeable
    integrate_points(points)
    assert np.array_equal(points, POINTS)


@pytest.mark.parametrize(
    "call, array, match",
    [
        (
            integrate_points,
            POINTS.astype(np.float64),
            r"points must have dtype float32, got float64 \(convert it with \.astype\(numpy\.float32\)",
        ),
        (
            integrate_points,
            POINTS.astype(np.float16),
            "points must have dtype float32, got float16",
        ),
        (integrate_points, POINTS.astype(np.int32), "points must have dtype float32, got int32"),
        (upd, POINTS.astype(np.float64), "points must have dtype float32, got float64"),
        (set_layer, np.zeros((4, 6)), "layer 'elevation' must have dtype float32, got float64"),
        (
            set_layer,
            np.zeros((4, 6), np.int64),
            "layer 'elevation' must have dtype float32, got int64",
        ),
        (
            lambda a: project_cells(projector(), mask=a),
            MASK.astype(np.int64),
            "class_mask must have dtype uint8, got int64",
        ),
        (
            lambda a: projector(cost_by_class=a),
            np.zeros(256),
            "cost_by_class must have dtype float32, got float64",
        ),
        (
            lambda a: projector(no_update=a),
            np.zeros(256, np.uint8),
            "no_update must have dtype bool, got uint8",
        ),
        (
            project,
            np.ones((4, 3), np.int32),
            "points_camera must have dtype float32 or float64, got int32",
        ),
        (
            project,
            np.ones((4, 3), np.float16),
            "points_camera must have dtype float32 or float64, got float16",
        ),
    ],
)
def test_a_wrong_dtype_is_refused_naming_the_argument_and_the_fix(call, array, match):
    with pytest.raises(TypeError, match=match):
        call(array)


def test_a_structured_dtype_of_the_right_size_is_refused():
    record = np.zeros((5, 3), dtype=np.dtype([("v", "<f4")]))
    with pytest.raises(TypeError, match="points must have dtype float32"):
        integrate_points(record)


def test_a_big_endian_array_is_converted_not_misread():
    big = POINTS.astype(">f4")
    misread = big.view("<f4")  # what reading the bytes as native would give
    assert not np.array_equal(misread, POINTS)
    assert_identical(integrate_points(big), integrate_points(POINTS))
