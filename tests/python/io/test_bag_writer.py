"""Cost-map bags (OccupancyGrid + GridMap per frame) in ROS 1, ROS 2 MCAP and ROS 2 SQLite3."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rosbags")

from hybridtrav import GridMap  # noqa: E402
from hybridtrav.io import ros_messages as rm  # noqa: E402
from hybridtrav.io.bag_reader import open_bag  # noqa: E402
from hybridtrav.io.bag_writer import CostMapBagWriter, write_cost_map_bag  # noqa: E402

STORAGES = [("maps.bag", None), ("maps_mcap", "mcap"), ("maps_db3", "sqlite3")]


def map_at(x: float) -> GridMap:
    grid = GridMap(length=(2.0, 1.0), resolution=0.25, center=(x, 1.0))
    grid.add_layer("fused_cost")
    grid.add_layer("elevation")
    cost = (np.arange(32, dtype=np.float32).reshape(4, 8) / 31).round(2)
    cost[1, 2] = np.nan
    grid["fused_cost"] = cost
    grid["elevation"] = np.arange(32, dtype=np.float32).reshape(4, 8) * 0.5 - 3.0
    return grid


def read_back(path: Path):
    out = []
    with open_bag(path) as reader:
        for connection, record_ns, raw in reader.messages():
            message = reader.deserialize(raw, connection.msgtype)
            out.append((connection.topic, connection.msgtype, record_ns, message))
    return out


@pytest.mark.parametrize("compress", [False, True])  # LZ4 chunks (ROS 1) or zstd messages (ROS 2)
@pytest.mark.parametrize("name, storage", STORAGES)
def test_cost_map_bag_roundtrip(tmp_path, name, storage, compress):
    grids = [(map_at(0.0), 100.0), (map_at(0.5), 100.1)]
    path = write_cost_map_bag(tmp_path / name, grids, storage=storage, compress=compress)
    messages = read_back(path)
    assert [(t, m) for t, m, _, _ in messages] == [
        ("/hybridtrav/cost_map", "nav_msgs/msg/OccupancyGrid"),
        ("/hybridtrav/grid_map", "grid_map_msgs/msg/GridMap"),
    ] * 2
    assert [ns for _, _, ns, _ in messages] == [100_000_000_000] * 2 + [100_100_000_000] * 2
    for (grid, stamp), (_, _, _, occupancy), (_, _, _, grid_map) in zip(
        grids, messages[0::2], messages[1::2]
    ):
        np.testing.assert_array_equal(
            occupancy.data, rm.cost_to_occupancy(grid["fused_cost"]).reshape(-1)
        )
        back, frame_id, back_stamp = rm.occupancy_grid_to_grid(occupancy)
        assert back.origin_index == grid.origin_index and (frame_id, back_stamp) == ("map", stamp)
        full, _, _ = rm.grid_map_message_to_grid(grid_map)
        assert full.layers == ["fused_cost", "elevation"]
        for layer in full.layers:
            np.testing.assert_array_equal(full[layer], grid[layer])
    assert sorted(os.listdir(tmp_path)) == [name]  # no temporary leftovers


def test_failed_bag_leaves_earlier_bag_intact(tmp_path):
    path = write_cost_map_bag(tmp_path / "maps.bag", [(map_at(0.0), 1.0)])
    before = path.read_bytes()
    with pytest.raises(KeyError, match="no layer 'fused_cost'"):
        with CostMapBagWriter(tmp_path / "maps.bag") as writer:
            writer.write(map_at(1.0), 2.0)
            bad = GridMap(length=(1.0, 1.0), resolution=0.5)
            writer.write(bad, 3.0)
    assert path.read_bytes() == before and sorted(os.listdir(tmp_path)) == ["maps.bag"]


def test_bag_writer_refusals(tmp_path):
    with pytest.raises(FileNotFoundError, match="does not exist"):
        CostMapBagWriter(tmp_path / "no" / "maps.bag")
    with pytest.raises(ValueError, match="storage must be one of"):
        CostMapBagWriter(tmp_path / "maps", storage="zip")
    with pytest.raises(ValueError, match="ends in .bag"):
        CostMapBagWriter(tmp_path / "maps.bag", storage="mcap")
    writer = CostMapBagWriter(tmp_path / "m")
    writer.close()
    with pytest.raises(ValueError, match="already closed"):
        writer.write(map_at(0.0), 0.0)


def test_missing_rosbags_names_the_extra(tmp_path, monkeypatch):
    import sys

    monkeypatch.setitem(sys.modules, "rosbags", None)  # as if the `bags` extra were not installed
    with pytest.raises(ImportError, match=r"pip install 'hybridtrav\[bags\]'"):
        CostMapBagWriter(tmp_path / "maps.bag")
