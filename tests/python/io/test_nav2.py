"""Atomic outputs, nav2 map_server files and .npz archives: exact round trips and safe failures."""

from __future__ import annotations

import os

import cv2
import numpy as np
import pytest
import yaml
from hybridtrav import GridMap
from hybridtrav.io import atomic
from hybridtrav.io.atomic import atomic_output, atomic_write
from hybridtrav.io.nav2 import read_nav2_map, write_nav2_map
from hybridtrav.io.npz import load_grid_npz, save_grid_npz
from hybridtrav.io.ros_maps import cost_to_occupancy


def cost_grid() -> GridMap:
    """3 rows (y) x 4 cols (x) at 0.5 m; costs k/100 for a spread of k, one unknown cell."""
    grid = GridMap(length=(2.0, 1.5), resolution=0.5, center=(5.0, -2.0))
    grid.add_layer("fused_cost")
    grid.add_layer("elevation")
    cost = np.array([[0, 10, 19, 20], [37, 50, 64, 65], [80, 99, 100, -1]], np.float32) / 100
    cost[2, 3] = np.nan
    grid["fused_cost"] = cost
    grid["elevation"] = np.arange(12, dtype=np.float32).reshape(3, 4) * 0.1
    return grid


def listing(folder):
    return sorted(os.listdir(folder))


def test_atomic_write_replaces_only_on_success(tmp_path):
    target = tmp_path / "out.txt"
    with atomic_write(target, "w") as handle:
        handle.write("first")
    with pytest.raises(RuntimeError), atomic_write(target, "w") as handle:
        handle.write("partial")
        raise RuntimeError("disk on fire")
    assert target.read_text() == "first" and listing(tmp_path) == ["out.txt"]


def test_atomic_output_replaces_a_folder(tmp_path):
    target = tmp_path / "bag"
    for content in ("old", "new"):
        with atomic_output(target) as temp:
            temp.mkdir()
            (temp / "data").write_text(content)
    assert (target / "data").read_text() == "new" and listing(tmp_path) == ["bag"]


def test_unusable_output_folders_are_named(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        with atomic_write(tmp_path / "missing" / "x.txt"):
            pass
    (tmp_path / "file").write_text("")
    with pytest.raises(NotADirectoryError, match="is not a folder"):
        with atomic_write(tmp_path / "file" / "x.txt"):
            pass

    # As root a chmod'ed folder stays writable, so make the OS refuse the temporary folder instead.
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(atomic.tempfile, "mkdtemp", refuse)
    with pytest.raises(PermissionError, match="cannot write into output folder"):
        with atomic_write(tmp_path / "x.txt"):
            pass


def test_nav2_trinary_pixels_and_yaml(tmp_path):
    yaml_path, image_path = write_nav2_map(tmp_path / "map.yaml", cost_grid(), mode="trinary")
    assert image_path.name == "map.pgm"
    document = yaml.safe_load(yaml_path.read_text())
    x00, y00 = cost_grid().position_of(0, 0)
    assert document == {
        "image": "map.pgm",
        "mode": "trinary",
        "resolution": 0.5,
        "origin": [x00 - 0.25, y00 - 0.25, 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    pixels = cv2.imread(str(image_path), cv2.IMREAD_UNCHANGED)
    # Image row 0 is the top of the map (grid row 2); free <= 19, occupied >= 65, else 205.
    np.testing.assert_array_equal(
        pixels, [[0, 0, 0, 205], [205, 205, 205, 0], [254, 254, 254, 205]]
    )
    loaded = read_nav2_map(yaml_path)
    np.testing.assert_array_equal(
        loaded.occupancy, [[0, 0, 0, -1], [-1, -1, -1, 100], [100, 100, 100, -1]]
    )
    assert loaded.resolution == 0.5 and loaded.origin == (x00 - 0.25, y00 - 0.25, 0.0)


@pytest.mark.parametrize("negate", [False, True])
def test_nav2_scale_mode_is_exact_for_every_value(tmp_path, negate):
    grid = GridMap(
        length=(10.1, 1.0), resolution=0.1, center=(0.0, 0.0)
    )  # 101 columns: every value 0..100
    grid.add_layer("fused_cost")
    cost = np.tile(np.arange(101, dtype=np.float32) / 100, (10, 1))
    cost[3, 7] = np.nan
    grid["fused_cost"] = cost
    yaml_path, image_path = write_nav2_map(tmp_path / "m.yaml", grid, mode="scale", negate=negate)
    assert image_path.suffix == ".png"
    np.testing.assert_array_equal(read_nav2_map(yaml_path).occupancy, cost_to_occupancy(cost))


def test_nav2_refusals_and_earlier_map_intact(tmp_path, monkeypatch):
    grid = cost_grid()
    with pytest.raises(ValueError, match="free_thresh < occupied_thresh"):
        write_nav2_map(tmp_path / "m.yaml", grid, occupied_thresh=0.2, free_thresh=0.5)
    with pytest.raises(ValueError, match="mode must be one of"):
        write_nav2_map(tmp_path / "m.yaml", grid, mode="raw")
    with pytest.raises(KeyError, match="no layer 'cost'"):
        write_nav2_map(tmp_path / "m.yaml", grid, layer="cost")
    yaml_path, image_path = write_nav2_map(tmp_path / "m.yaml", grid)
    before = (yaml_path.read_bytes(), image_path.read_bytes())
    grid["fused_cost"] = 0.0

    def fail(
        *args, **kwargs
    ):  # the YAML dump fails after the image was written to its temporary file
        raise OSError("disk full")

    monkeypatch.setattr(yaml, "safe_dump", fail)
    with pytest.raises(OSError, match="disk full"):
        write_nav2_map(tmp_path / "m.yaml", grid)
    assert (yaml_path.read_bytes(), image_path.read_bytes()) == before
    assert listing(tmp_path) == ["m.pgm", "m.yaml"]
    with pytest.raises(FileNotFoundError, match="no map YAML"):
        read_nav2_map(tmp_path / "nope.yaml")
    image_path.unlink()
    with pytest.raises(FileNotFoundError, match="m.pgm"):
        read_nav2_map(yaml_path)


def test_npz_roundtrip_is_exact(tmp_path):
    grid = cost_grid()
    save_grid_npz(tmp_path / "g.npz", grid, frame_id="odom", stamp=12.25)
    loaded = load_grid_npz(tmp_path / "g.npz")
    assert (loaded.frame_id, loaded.stamp) == ("odom", 12.25)
    back = loaded.grid
    assert (
        back.layers == grid.layers
        and back.origin_index == grid.origin_index
        and back.center == grid.center
    )
    for name in grid.layers:
        np.testing.assert_array_equal(back[name], grid[name])
    with np.load(
        tmp_path / "g.npz", allow_pickle=False
    ) as archive:  # plain arrays, readable without hybridtrav
        assert archive["layers"].shape == (2, 3, 4) and list(archive["layer_names"]) == [
            "fused_cost",
            "elevation",
        ]


def test_npz_bad_files_are_refused(tmp_path):
    (tmp_path / "junk.npz").write_bytes(b"PK\x03\x04 not really a zip")
    with pytest.raises(ValueError, match="cannot read grid archive"):
        load_grid_npz(tmp_path / "junk.npz")
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ValueError, match="missing"):
        load_grid_npz(tmp_path / "other.npz")
    with pytest.raises(FileNotFoundError):
        load_grid_npz(tmp_path / "absent.npz")
    save_grid_npz(tmp_path / "g.npz", cost_grid())
    data = (tmp_path / "g.npz").read_bytes()
    (tmp_path / "cut.npz").write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="cannot read grid archive"):
        load_grid_npz(tmp_path / "cut.npz")
    with pytest.raises(KeyError, match="no layer 'slope'"):
        save_grid_npz(tmp_path / "g.npz", cost_grid(), layers=["slope"])
