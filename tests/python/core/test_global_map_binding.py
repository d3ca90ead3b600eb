"""hybridtrav._core.GlobalMap from Python: the whole drive in tiles, exact, bounded, persistent."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav import _core


def numbered_grid(center, length=(6.0, 4.0), resolution=0.5, layers=("elevation", "variance")):
    """A grid whose cells hold a value computed from their world lattice index (and the layer)."""
    grid = _core.GridMap(length, resolution, center)
    kx, ky = grid.origin_index
    rows, cols = grid.shape
    iy, ix = np.mgrid[ky : ky + rows, kx : kx + cols]
    for k, name in enumerate(layers):
        grid.add_layer(name)
        grid[name] = ((ix % 1000) * 1024 + (iy % 1000) + 0.25 * k).astype(np.float32)
    return grid


def test_cells_that_leave_the_window_come_back_identical():
    grid = numbered_grid((1.3, -0.4))
    expected = {name: np.array(grid[name]) for name in grid.layers}
    whole = _core.GlobalMap(0.5, tile_size_cells=5)
    whole.absorb(grid)
    grid.move_to(100.0, 0.0)  # every cell leaves; the window forgets them
    whole.absorb(grid)
    back = whole.extract((1.3, -0.4), (6.0, 4.0))
    assert (
        isinstance(back, _core.GridMap)
        and back.origin_index == numbered_grid((1.3, -0.4)).origin_index
    )
    for name, values in expected.items():
        np.testing.assert_array_equal(back[name], values)
    assert whole.layers == ["elevation", "variance"]
    assert whole.tile_count == len(whole.tiles) == 3 * 2  # cells x -3..8, y -4..3; tiles of 5


def test_ten_kilometres_from_the_origin_is_exact():
    far = (10000.013, -9999.962)
    grid = numbered_grid(far, resolution=0.05)
    whole = _core.GlobalMap(0.05, tile_size_cells=64)
    whole.absorb(grid, ["elevation"])
    back = whole.extract(far, (6.0, 4.0), ["elevation"])
    assert back.origin_index == (
        199941,
        -200039,
    )  # floor(200000.26 - 59.5 + 0.5), floor(-199999.24 - 39.5 + 0.5)
    np.testing.assert_array_equal(back["elevation"], grid["elevation"])
    (x0, y0), (x1, y1) = whole.bounds
    assert x0 == pytest.approx((199941 - 0.5) * 0.05, abs=1e-9)
    assert x1 - x0 == pytest.approx(6.0) and y1 - y0 == pytest.approx(4.0)
    assert whole.known_cells == ((199941, -200039), (199941 + 119, -200039 + 79))


def test_unknown_never_overwrites_and_the_latest_known_wins():
    grid = _core.GridMap((2.0, 1.0), 1.0, (0.5, 0.0))
    grid.add_layer("elevation", 1.0)
    whole = _core.GlobalMap(1.0, tile_size_cells=4)
    whole.absorb(grid)
    grid["elevation"] = np.array([[np.nan, 2.0]], np.float32)
    whole.absorb(grid)
    np.testing.assert_array_equal(whole.extract((0.5, 0.0), (2.0, 1.0))["elevation"], [[1.0, 2.0]])


def test_ram_is_bounded_and_spilled_tiles_come_back(tmp_path):
    bounded = _core.GlobalMap(0.1, tile_size_cells=16, max_ram_bytes=20_000, spill_dir=tmp_path)
    reference = _core.GlobalMap(0.1, tile_size_cells=16)
    assert bounded.spill_folder is None
    for step in range(40):
        grid = numbered_grid((0.5 * step, 0.0), length=(3.2, 3.2), resolution=0.1)
        bounded.absorb(grid)
        reference.absorb(grid)
        assert bounded.ram_bytes <= 20_000 + 16 * 16 * 4 * 2 + 200
    assert bounded.spill_writes > 0 and bounded.ram_tile_count < bounded.tile_count
    assert bounded.spill_folder.startswith(str(tmp_path))
    a, b = bounded.extract_known(), reference.extract_known()
    assert a.origin_index == b.origin_index
    for name in a.layers:
        np.testing.assert_array_equal(a[name], b[name])
    assert bounded.disk_reads > 0


def test_save_and_load_round_trip(tmp_path):
    whole = _core.GlobalMap(0.2, tile_size_cells=8)
    for step in range(6):
        whole.absorb(numbered_grid((-50.0 + step, 20.0 - 0.5 * step), resolution=0.2))
    whole.save(tmp_path / "drive")
    assert (tmp_path / "drive" / "global_map.txt").is_file()
    assert len(list((tmp_path / "drive").glob("tile_*.htt"))) == whole.tile_count
    loaded = _core.GlobalMap.load(str(tmp_path / "drive"), max_ram_bytes=1 << 20)
    assert (loaded.resolution, loaded.tile_size, loaded.layers) == (0.2, 8, whole.layers)
    assert loaded.tiles == whole.tiles and loaded.known_cells == whole.known_cells
    assert loaded.ram_tile_count == 0  # read lazily
    a, b = loaded.extract_known(), whole.extract_known()
    for name in whole.layers:
        np.testing.assert_array_equal(a[name], b[name])


def test_bad_input_gives_value_errors_naming_the_problem(tmp_path):
    with pytest.raises(ValueError, match="resolution must be a positive"):
        _core.GlobalMap(0.0)
    with pytest.raises(ValueError, match="tile_size must be 1..4096"):
        _core.GlobalMap(0.1, tile_size_cells=0)
    whole = _core.GlobalMap(0.1)
    with pytest.raises(ValueError, match="resolution 0.1 m, got 0.5 m"):
        whole.absorb(numbered_grid((0.0, 0.0)))
    with pytest.raises(ValueError, match="no layer 'slope'"):
        whole.absorb(numbered_grid((0.0, 0.0), resolution=0.1), ["slope"])
    with pytest.raises(ValueError, match="no cell is known"):
        whole.extract_known()
    assert whole.bounds is None and whole.known_cells is None
    with pytest.raises(ValueError, match="does not exist"):
        _core.GlobalMap.load(tmp_path / "nowhere")
    whole.absorb(numbered_grid((0.0, 0.0), resolution=0.1))
    whole.save(tmp_path / "m")
    tile = next((tmp_path / "m").glob("tile_*.htt"))
    tile.write_bytes(tile.read_bytes()[:100])
    with pytest.raises(ValueError, match=f"tile file '.*{tile.name}': truncated"):
        _core.GlobalMap.load(tmp_path / "m")
