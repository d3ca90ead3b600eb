"""The node's output messages, built from one `PipelineResult` with the client-free conversions.

- `cost_map`: nav_msgs/OccupancyGrid of the cost layer (default `fused_cost`) with nav2/move_base
  values: -1 unknown, 0 free, 1..99 graded, 100 lethal (`io.ros_maps.cost_to_occupancy`).
- `elevation_cloud`, `cost_cloud`: sensor_msgs/PointCloud2, one point per known cell at
  (cell centre x, y, elevation), with `intensity` = elevation or cost, for rviz's colour maps.
- `semantic_mask` (mono8, raw RELLIS-3D class ids) and `semantic_mask_color` (rgb8, ontology
  colours) of the newest class mask, when the generation consumed one.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from hybridtrav.io.ros_messages import grid_to_occupancy_grid, numpy_to_image, points_to_pointcloud2
from hybridtrav.layers import ELEVATION

Publish = Callable[[str, Callable[[], Any]], None]
OUTPUT_NAMES = (
    "cost_map",
    "elevation_cloud",
    "cost_cloud",
    "semantic_mask",
    "semantic_mask_color",
    "stats",
)


def cell_centres(grid: Any) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) of every cell centre, each (rows, cols), in the grid's frame."""
    rows, cols = grid.shape
    x0, y0 = grid.position_of(0, 0)
    xs = x0 + grid.resolution * np.arange(cols)
    ys = y0 + grid.resolution * np.arange(rows)
    return np.meshgrid(xs, ys)


def layer_cloud(factory: Any, grid: Any, value_layer: str, frame_id: str, stamp: float) -> Any:
    """PointCloud2 of the cells where both elevation and `value_layer` are known."""
    x, y = cell_centres(grid)
    elevation = np.asarray(grid[ELEVATION], dtype=np.float32)
    values = np.asarray(grid[value_layer], dtype=np.float32)
    known = np.isfinite(elevation) & np.isfinite(values)
    xyz = np.stack([x[known], y[known], elevation[known]], axis=1).astype(np.float32)
    return points_to_pointcloud2(factory, xyz, frame_id, stamp, intensity=values[known])


def publish_result(
    factory: Any, publish: Publish, result: Any, cost_layer: str, map_frame: str, camera_frame: str
) -> None:
    """Hand every output of `result` to `publish(name, build)`; `build` makes the message lazily,
    so that outputs nobody listens to cost nothing."""
    from hybridtrav.semantics.ontology import colorize

    grid, stamp = result.grid, result.stamp
    publish("cost_map", lambda: grid_to_occupancy_grid(factory, grid, cost_layer, map_frame, stamp))
    if ELEVATION in grid:
        publish(
            "elevation_cloud", lambda: layer_cloud(factory, grid, ELEVATION, map_frame, stamp)
        )
        publish("cost_cloud", lambda: layer_cloud(factory, grid, cost_layer, map_frame, stamp))
    if result.mask is not None:
        mask = np.ascontiguousarray(result.mask, dtype=np.uint8)
        publish(
            "semantic_mask", lambda: numpy_to_image(factory, mask, "mono8", camera_frame, stamp)
        )
        publish(
            "semantic_mask_color",
            lambda: numpy_to_image(factory, colorize(mask), "rgb8", camera_frame, stamp),
        )
