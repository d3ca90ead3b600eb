"""hybridtrav.GridMap from Python: geometry, numpy views, moves, footprints and refusals."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav import GridMap


def numbered(center=(0.0, 0.0)) -> GridMap:
    """A 4 m x 3 m map at 1 m whose layer "v" holds 10 * row + col."""
    grid = GridMap(length=(4.0, 3.0), resolution=1.0, center=center)
    grid.add_layer("v")
    grid["v"] = (10 * np.arange(3)[:, None] + np.arange(4)[None, :]).astype(np.float32)
    return grid


def test_geometry_and_index_convention():
    grid = GridMap(length=(2.0, 1.0), resolution=0.5, center=(0.0, 0.0))
    assert grid.shape == (2, 4)  # rows along y, cols along x
    assert grid.resolution == 0.5
    assert grid.length == (2.0, 1.0)
    assert grid.center == (0.25, 0.25)  # snapped to the lattice of cell centres {k * 0.5}
    assert grid.position_of(0, 0) == (-0.5, 0.0)  # smallest x and y
    assert grid.position_of(1, 3) == (1.0, 0.5)
    assert grid.index_of(1.0, 0.5) == (1, 3)
    assert grid.index_of(-0.75, -0.25) == (0, 0)  # lower edges are inside
    with pytest.raises(ValueError, match="outside the map"):
        grid.index_of(1.25, 0.0)  # upper edge is outside
    with pytest.raises(IndexError, match="outside the map"):
        grid.position_of(2, 0)


def test_layers_are_writable_float32_views():
    grid = GridMap(length=(3.0, 2.0), resolution=0.5)
    grid.add_layer("elevation")
    grid.add_layer("cost", fill=0.5)
    assert grid.layers == ["elevation", "cost"]
    assert "cost" in grid and "nope" not in grid
    view = grid["elevation"]
    assert view.dtype == np.float32 and view.shape == (4, 6) and view.flags.c_contiguous
    assert np.isnan(view).all()
    view[1, 2] = 3.5  # writes through to the map
    assert grid["elevation"][1, 2] == 3.5
    assert (grid["cost"] == 0.5).all()
    grid["cost"] = 0.0  # a scalar fills the layer
    assert (grid["cost"] == 0.0).all()


def test_view_keeps_map_alive():
    grid = GridMap(length=(2.0, 2.0), resolution=1.0)
    grid.add_layer("a", fill=2.0)
    view = grid["a"]
    del grid
    assert (view == 2.0).all()


def test_move_keeps_overlap_and_clears_new_cells():
    grid = numbered()
    before = grid.center
    assert grid.move_to(before[0] + 1.0, before[1] - 1.0) == (-1, 1)
    v = grid["v"]
    # New (r, c) = old (r - 1, c + 1): known for r >= 1 and c <= 2.
    expected = np.full((3, 4), np.nan, dtype=np.float32)
    for r in range(1, 3):
        for c in range(3):
            expected[r, c] = 10 * (r - 1) + (c + 1)
    np.testing.assert_array_equal(v, expected)


def test_move_keeps_values_bit_identical():
    rng = np.random.default_rng(3)
    grid = GridMap(length=(20.0, 20.0), resolution=0.1, center=(5.0, -3.0))
    grid.add_layer("h")
    values = rng.normal(size=grid.shape).astype(np.float32)
    grid["h"] = values
    grid.move_to(5.0 + 3.3, -3.0 + 1.7)  # 33 columns, 17 rows
    np.testing.assert_array_equal(grid["h"][: 200 - 17, : 200 - 33], values[17:, 33:])
    assert np.isnan(grid["h"][200 - 17 :, :]).all() and np.isnan(grid["h"][:, 200 - 33 :]).all()


def test_far_from_origin_matches_origin():
    near = GridMap(length=(4.0, 4.0), resolution=0.05, center=(0.0, 0.0))
    far = GridMap(length=(4.0, 4.0), resolution=0.05, center=(10000.0, -10000.0))
    for row, col in [(0, 0), (17, 63), (79, 79)]:
        px, py = far.position_of(row, col)
        nx, ny = near.position_of(row, col)
        assert abs((px - 10000.0) - nx) < 1e-9 and abs((py + 10000.0) - ny) < 1e-9
        assert far.index_of(px, py) == (row, col)


def test_footprints():
    grid = GridMap(length=(5.0, 5.0), resolution=1.0)  # centre snaps to (0, 0); cell (2, 2)
    cells = grid.cells_in_circle((0.0, 0.0), 1.0)
    assert sorted(map(tuple, cells)) == [(1, 2), (2, 1), (2, 2), (2, 3), (3, 2)]
    from hybridtrav import rectangle_footprint

    rect = rectangle_footprint((0.0, 0.0), 0.0, 2.5, 1.5)
    assert rect.shape == (4, 2)
    assert sorted(map(tuple, grid.cells_in_polygon(rect))) == [(2, 1), (2, 2), (2, 3)]


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(length=(1.0, 1.0), resolution=0.0), "resolution"),
        (dict(length=(1.0, 1.0), resolution=-0.5), "resolution"),
        (dict(length=(1.05, 1.0), resolution=0.1), "multiple of the resolution"),
        (dict(length=(0.0, 1.0), resolution=0.1), "multiple of the resolution"),
        (dict(length=(1.0, 1.0), resolution=0.1, center=(float("nan"), 0.0)), "center"),
    ],
)
def test_refuses_bad_geometry(kwargs, message):
    with pytest.raises(ValueError, match=message):
        GridMap(**kwargs)


def test_refuses_bad_layer_access():
    grid = GridMap(length=(2.0, 1.0), resolution=0.5)
    grid.add_layer("elevation")
    with pytest.raises(KeyError, match="no layer 'slope'.*'elevation'"):
        grid["slope"]
    with pytest.raises(KeyError, match="no layer"):
        grid["slope"] = np.zeros((2, 4), np.float32)
    with pytest.raises(ValueError, match=r"shape \(2, 4\), got \(4, 2\)"):
        grid["elevation"] = np.zeros((4, 2), np.float32)
    with pytest.raises(TypeError, match="dtype float32, got float64"):
        grid["elevation"] = np.zeros((2, 4))
    with pytest.raises(TypeError, match="numpy array"):
        grid["elevation"] = [[0.0] * 4] * 2
    with pytest.raises(ValueError, match="already has a layer"):
        grid.add_layer("elevation")
    with pytest.raises(KeyError):
        grid.remove_layer("nope")
    assert np.isnan(grid["elevation"]).all()  # refused writes changed nothing
