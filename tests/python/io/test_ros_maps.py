"""Cost layer <-> OccupancyGrid (nav2 values) and <-> grid_map_msgs/GridMap (grid_map order)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

pytest.importorskip("rosbags")

from hybridtrav import GridMap  # noqa: E402
from hybridtrav.io import ros_messages as rm  # noqa: E402
from hybridtrav.io.ros_types import factory_for  # noqa: E402
from ros_roundtrip import roundtrip  # noqa: E402


@pytest.fixture(params=[True, False], ids=["ros1", "ros2"])
def factory(request):
    return factory_for(request.param)


def numbered_grid() -> GridMap:
    """A 1.5 m x 1.0 m map at 0.5 m: 2 rows (y) x 3 cols (x); layer "v" = 10 * row + col."""
    grid = GridMap(length=(1.5, 1.0), resolution=0.5, center=(100.0, -50.0))
    grid.add_layer("v")
    grid["v"] = np.array([[0, 1, 2], [10, 11, 12]], np.float32)
    return grid


def test_cost_to_occupancy_values():
    cost = np.array([np.nan, 0.0, 0.004, 0.006, 0.37, 0.994, 0.996, 1.0, 1.5], np.float32)
    np.testing.assert_array_equal(rm.cost_to_occupancy(cost), [-1, 0, 1, 1, 37, 99, 99, 100, 100])
    np.testing.assert_array_equal(
        rm.occupancy_to_cost(np.array([0, 37, 100], np.int8)), np.float32([0.0, 0.37, 1.0])
    )
    assert np.isnan(rm.occupancy_to_cost(np.array([-1], np.int8)))[0]
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        rm.cost_to_occupancy(np.array([-0.1], np.float32))
    with pytest.raises(ValueError, match="-1"):
        rm.occupancy_to_cost(np.array([101], np.int16))


def test_occupancy_grid_layout_and_roundtrip(factory):
    grid = GridMap(length=(1.5, 1.0), resolution=0.5, center=(100.0, -50.0))
    grid.add_layer("fused_cost")
    grid["fused_cost"] = np.array([[0.0, 0.25, np.nan], [0.5, 0.99, 1.0]], np.float32)
    message = roundtrip(factory, rm.grid_to_occupancy_grid(factory, grid, "fused_cost", "map", 7.5))
    info = message.info
    assert (info.width, info.height, info.resolution) == (3, 2, 0.5)
    x00, y00 = grid.position_of(0, 0)
    assert (info.origin.position.x, info.origin.position.y) == (
        x00 - 0.25,
        y00 - 0.25,
    )  # corner of cell (0, 0)
    np.testing.assert_array_equal(
        message.data, [0, 25, -1, 50, 99, 100]
    )  # row-major from (0, 0), x fastest
    back, frame_id, stamp = rm.occupancy_grid_to_grid(message, "cost")
    assert (frame_id, stamp) == ("map", 7.5)
    assert back.origin_index == grid.origin_index and back.shape == grid.shape
    np.testing.assert_array_equal(back["cost"], grid["fused_cost"])


def test_grid_map_data_order_by_hand(factory):
    grid = numbered_grid()
    message = roundtrip(factory, rm.grid_to_grid_map_message(factory, grid, "odom", 2.0))
    array = message.data[0]
    # grid_map index (i, j): i along -x (3 cells), j along -y (2 cells), column-major storage:
    # flat k = i + 3 j holds our cell (row 1 - j, col 2 - i).
    np.testing.assert_array_equal(array.data, [12, 11, 10, 2, 1, 0])
    dims = array.layout.dim
    assert [(d.label, d.size, d.stride) for d in dims] == [
        ("column_index", 2, 6),
        ("row_index", 3, 3),
    ]
    assert (message.info.length_x, message.info.length_y) == (1.5, 1.0)
    assert (message.info.pose.position.x, message.info.pose.position.y) == grid.center
    header = message.info.header if factory.ros1 else message.header
    assert header.frame_id == "odom"
    back, frame_id, stamp = rm.grid_map_message_to_grid(message)
    assert (frame_id, stamp, back.layers) == ("odom", 2.0, ["v"])
    np.testing.assert_array_equal(back["v"], grid["v"])


def _dim(label, size, stride):
    return SimpleNamespace(label=label, size=size, stride=stride)


def _grid_map_message(data, dims, start=(0, 0)):
    cx, cy = numbered_grid().center
    pose = SimpleNamespace(
        position=SimpleNamespace(x=cx, y=cy, z=0.0),
        orientation=SimpleNamespace(x=0.0, y=0.0, z=0.0, w=1.0),
    )
    header = SimpleNamespace(frame_id="map", stamp=SimpleNamespace(sec=1, nanosec=0))
    info = SimpleNamespace(resolution=0.5, length_x=1.5, length_y=1.0, pose=pose)
    array = SimpleNamespace(layout=SimpleNamespace(dim=dims, data_offset=0), data=np.float32(data))
    return SimpleNamespace(
        header=header,
        info=info,
        layers=["v"],
        basic_layers=[],
        data=[array],
        outer_start_index=start[0],
        inner_start_index=start[1],
    )


def test_grid_map_row_major_and_circular_start_index():
    expected = numbered_grid()["v"]
    # Row-major storage of the same (i, j) matrix: flat k = 2 i + j.
    row_major = _grid_map_message(
        [12, 2, 11, 1, 10, 0], [_dim("row_index", 3, 6), _dim("column_index", 2, 2)]
    )
    np.testing.assert_array_equal(rm.grid_map_message_to_grid(row_major)[0]["v"], expected)
    # Buffer start (1, 0): logical i = 0 is stored at buffer row 1 (rows rotated by one).
    buffer = np.array([[12, 2], [11, 1], [10, 0]], np.float32)  # logical (i, j)
    rotated = np.roll(buffer, 1, axis=0)
    message = _grid_map_message(
        rotated.reshape(-1, order="F"),
        [_dim("column_index", 2, 6), _dim("row_index", 3, 3)],
        start=(1, 0),
    )
    np.testing.assert_array_equal(rm.grid_map_message_to_grid(message)[0]["v"], expected)


def test_off_lattice_and_rotated_maps_are_refused():
    # nav2 maps often have their corner at whole metres: their cell centres then sit half a
    # cell off our lattice.
    origin = SimpleNamespace(
        position=SimpleNamespace(x=-10.0, y=-10.0, z=0.0),
        orientation=SimpleNamespace(x=0.0, y=0.0, z=0.0, w=1.0),
    )
    info = SimpleNamespace(width=2, height=1, resolution=0.05, origin=origin)
    header = SimpleNamespace(frame_id="map", stamp=SimpleNamespace(sec=0, nanosec=0))
    message = SimpleNamespace(header=header, info=info, data=[0, 100])
    with pytest.raises(ValueError, match="not on hybridtrav's lattice"):
        rm.occupancy_grid_to_grid(message)
    origin.position.x, origin.position.y = -10.025, -10.025
    grid = rm.occupancy_grid_to_grid(message)[0]
    assert grid.position_of(0, 0) == pytest.approx((-10.0, -10.0))
    origin.orientation.z, origin.orientation.w = np.sin(0.25), np.cos(0.25)
    with pytest.raises(ValueError, match="rotated map"):
        rm.occupancy_grid_to_grid(message)
    message.data = [0]
    with pytest.raises(ValueError, match="1 values for 2 x 1"):
        rm.occupancy_grid_to_grid(message)


def test_missing_layer_is_a_key_error(factory):
    with pytest.raises(KeyError, match="no layer 'fused_cost'"):
        rm.grid_to_occupancy_grid(factory, numbered_grid(), "fused_cost", "map", 0.0)


def test_grid_map_layout_sizes_must_match_the_geometry():
    dims = [_dim("column_index", 3, 6), _dim("row_index", 2, 2)]  # swapped sizes
    with pytest.raises(ValueError, match=r"layout sizes \(3, 2\) do not match"):
        rm.grid_map_message_to_grid(_grid_map_message([12, 11, 10, 2, 1, 0], dims))


@settings(max_examples=25, deadline=None)
@given(
    rows=st.integers(1, 7),
    cols=st.integers(1, 7),
    resolution=st.sampled_from([0.05, 0.1, 0.25, 1.0]),
    cx=st.floats(-1e4, 1e4),
    cy=st.floats(-1e4, 1e4),
    ros1=st.booleans(),
)
def test_random_maps_roundtrip_exactly(rows, cols, resolution, cx, cy, ros1):
    factory = factory_for(ros1)
    grid = GridMap(
        length=(cols * resolution, rows * resolution), resolution=resolution, center=(cx, cy)
    )
    grid.add_layer("fused_cost")
    values = (np.arange(rows * cols, dtype=np.float32).reshape(rows, cols) % 101) / 100
    grid["fused_cost"] = values
    back, _, _ = rm.grid_map_message_to_grid(rm.grid_to_grid_map_message(factory, grid, "map", 1.0))
    assert back.origin_index == grid.origin_index and back.shape == grid.shape
    np.testing.assert_array_equal(back["fused_cost"], values)
    message = rm.grid_to_occupancy_grid(factory, grid, "fused_cost", "map", 1.0)
    occupancy, _, _ = rm.occupancy_grid_to_grid(message, "cost")
    assert occupancy.origin_index == grid.origin_index
    np.testing.assert_array_equal(occupancy["cost"], values)
