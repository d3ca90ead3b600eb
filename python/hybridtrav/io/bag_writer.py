"""Cost-map bags: one nav_msgs/OccupancyGrid and one grid_map_msgs/GridMap message per frame.

Formats: a path ending in `.bag` is a ROS 1 bag file; anything else is a ROS 2 bag folder, stored
as MCAP (default) or SQLite3 (`.db3`). The bag is written inside a temporary folder beside the
target and moved into place only when `close()` succeeds, so a failure (or an exception inside a
`with` block) leaves any earlier bag at that path untouched and nothing half-written.
Record times equal the header stamps (the map's time), so `rosbag play` replays at map rate.
"""

from __future__ import annotations

import contextlib
import os
from pathlib import Path
from typing import Any

from hybridtrav.io.atomic import atomic_output
from hybridtrav.io.ros_common import seconds_to_sec_nanosec
from hybridtrav.io.ros_maps import grid_to_grid_map_message, grid_to_occupancy_grid
from hybridtrav.io.ros_types import factory_for, require_rosbags
from hybridtrav.layers import FUSED_COST

STORAGES = ("ros1", "mcap", "sqlite3")
OCCUPANCY_TYPE = "nav_msgs/msg/OccupancyGrid"
GRID_MAP_TYPE = "grid_map_msgs/msg/GridMap"


class CostMapBagWriter:
    """Write cost maps frame by frame; a context manager (commits on success, discards on error).

    `cost_layer` becomes the OccupancyGrid (nav2 cost conventions); `grid_map_layers` (default: all
    layers) go into the GridMap message, in grid_map's own index convention. `compress`: LZ4 chunks for
ROS 1, zstd messages for ROS 2 (maps with unknown cells shrink several times). Messages go to disk as
they are written (the writers keep one chunk in memory), so a long run's memory does not grow.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        storage: str | None = None,
        cost_layer: str = FUSED_COST,
        occupancy_topic: str = "/hybridtrav/cost_map",
        grid_map_topic: str = "/hybridtrav/grid_map",
        frame_id: str = "map",
        grid_map_layers: list[str] | None = None,
        compress: bool = False,
    ) -> None:
        require_rosbags()
        self.compress = compress
        self.path = Path(path)
        self.storage = storage or ("ros1" if self.path.suffix == ".bag" else "mcap")
        if self.storage not in STORAGES:
            raise ValueError(f"storage must be one of {STORAGES}, got {self.storage!r}")
        if (self.storage == "ros1") != (self.path.suffix == ".bag"):
            raise ValueError(
                f"a ROS 1 bag path ends in .bag and a ROS 2 bag folder does not; got {self.path} "
                f"with storage {self.storage!r}"
            )
        self.cost_layer, self.frame_id, self.grid_map_layers = cost_layer, frame_id, grid_map_layers
        self.topics = (occupancy_topic, grid_map_topic)
        self.factory = factory_for(self.storage == "ros1")
        self.frames_written = 0
        self._stack = contextlib.ExitStack()
        temp = self._stack.enter_context(atomic_output(self.path))
        try:
            self._writer: Any = self._open(temp)
            self._stack.callback(self._writer.close)  # runs before the atomic output is published
            typestore = self.factory.typestore
            self._connections = [
                self._writer.add_connection(occupancy_topic, OCCUPANCY_TYPE, typestore=typestore),
                self._writer.add_connection(grid_map_topic, GRID_MAP_TYPE, typestore=typestore),
            ]
        except Exception as error:
            self._stack.__exit__(type(error), error, error.__traceback__)
            raise

    def _open(self, temp: Path) -> Any:
        if self.storage == "ros1":
            from rosbags.rosbag1 import Writer as Ros1Writer

            writer = Ros1Writer(temp)
            if self.compress:  # LZ4 chunks (rosbag and rosbags read them)
                writer.set_compression(Ros1Writer.CompressionFormat.LZ4)
        else:
            from rosbags.rosbag2 import StoragePlugin
            from rosbags.rosbag2 import Writer as Ros2Writer

            plugin = StoragePlugin.MCAP if self.storage == "mcap" else StoragePlugin.SQLITE3
            writer = Ros2Writer(temp, version=9, storage_plugin=plugin)
            if self.compress:  # zstd per message (ros2 bag and rosbags read it)
                from rosbags.rosbag2 import CompressionFormat, CompressionMode

                writer.set_compression(CompressionMode.MESSAGE, CompressionFormat.ZSTD)
        writer.open()
        return writer

    def write(self, grid: Any, stamp: float) -> None:
        """Append the OccupancyGrid of `cost_layer` and the GridMap of `grid` at `stamp` seconds."""
        if self._writer is None:
            raise ValueError(f"bag {self.path} is already closed")
        occupancy = grid_to_occupancy_grid(
            self.factory, grid, self.cost_layer, self.frame_id, stamp
        )
        grid_map = grid_to_grid_map_message(
            self.factory, grid, self.frame_id, stamp, self.grid_map_layers
        )
        sec, nanosec = seconds_to_sec_nanosec(stamp)
        time_ns = sec * 1_000_000_000 + nanosec
        typestore = self.factory.typestore
        serialize = typestore.serialize_ros1 if self.storage == "ros1" else typestore.serialize_cdr
        messages = ((occupancy, OCCUPANCY_TYPE), (grid_map, GRID_MAP_TYPE))
        for connection, (message, msgtype) in zip(self._connections, messages):
            self._writer.write(connection, time_ns, serialize(message, msgtype))
        self.frames_written += 1

    def close(self) -> Path:
        """Finish the bag and move it to its final path; returns that path."""
        if self._writer is not None:
            self._writer = None
            self._stack.close()
        return self.path

    def abort(self) -> None:
        """Discard everything written so far; an earlier bag at the path stays as it was."""
        if self._writer is not None:
            self._writer = None
            error = RuntimeError(f"writing bag {self.path} was aborted")
            with contextlib.suppress(
                Exception
            ):  # the bag is being thrown away: its close may fail too
                self._stack.__exit__(RuntimeError, error, None)

    def __enter__(self) -> CostMapBagWriter:
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def write_cost_map_bag(path: str | os.PathLike[str], grids: Any, **options: Any) -> Path:
    """Write (GridMap, stamp) pairs to a bag at `path`; `options` as for CostMapBagWriter."""
    with CostMapBagWriter(path, **options) as writer:
        for grid, stamp in grids:
            writer.write(grid, stamp)
    return writer.path
