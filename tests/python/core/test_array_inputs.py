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
from array_bindings import (
    BINDINGS,
    MASK,
    POINTS,
    integrate_points,
    project,
    project_cells,
    projector,
    set_layer,
    upd,
)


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
