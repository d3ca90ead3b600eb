"""Cost maps <-> nav_msgs/OccupancyGrid and grid_map_msgs/GridMap.

Cost mapping (hybridtrav cost c in [0, 1], NaN unknown <-> OccupancyGrid value v):
    NaN -> -1 (unknown), c = 0 -> 0 (free), c >= 1 -> 100 (lethal),
    0 < c < 1 -> round(100 c) clipped to 1..99, so a non-zero cost never reads as free and only a
    lethal cell reads as lethal. Back: -1 -> NaN, v -> v / 100.
nav2's StaticLayer turns 100 into LETHAL_OBSTACLE (254) and, with `trinary_costmap: false`, scales
the rest by v / 100 * 254 (99 becomes INSCRIBED, 253).

OccupancyGrid data is row-major from cell (0, 0) at the origin corner, x fastest: exactly
hybridtrav's layer order, so `data = layer.ravel()`. grid_map's own index convention is the
opposite corner (cell (0, 0) at +x, +y; its row index runs along -x, its column index along -y),
stored column-major; worked out, that makes its flat data the reverse of hybridtrav's row-major
layer: `data = layer.ravel()[::-1]`. Conversions below handle its row-major variant and circular
buffer start indices too.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from hybridtrav.io.ros_common import MessageFactory, header_stamp, make_header, stamp_to_seconds
from hybridtrav.io.ros_geometry import matrix_to_pose, pose_to_matrix

UNKNOWN, FREE, LETHAL = -1, 0, 100


def cost_to_occupancy(cost: np.ndarray) -> np.ndarray:
    """int8 OccupancyGrid values of a cost array (see the module docstring for the mapping)."""
    cost = np.asarray(cost, dtype=np.float32)
    known = ~np.isnan(cost)
    if np.any(known & ((cost < 0) | ~np.isfinite(cost))):
        raise ValueError(
            "costs must lie in [0, 1] (NaN for unknown); found negative or infinite values"
        )
    values = np.full(cost.shape, UNKNOWN, dtype=np.int8)
    scaled = np.clip(np.rint(cost[known].astype(np.float64) * 100.0), 1, 99)
    values[known] = np.where(
        cost[known] <= 0, FREE, np.where(cost[known] >= 1, LETHAL, scaled)
    ).astype(np.int8)
    return values


def occupancy_to_cost(values: np.ndarray) -> np.ndarray:
    """float32 costs of OccupancyGrid values: -1 -> NaN, v in 0..100 -> v / 100; others refused."""
    values = np.asarray(values).astype(np.int16)
    if np.any((values < -1) | (values > 100)):
        raise ValueError("OccupancyGrid values must be -1 (unknown) or 0..100")
    cost = (values / 100.0).astype(np.float32)
    cost[values == UNKNOWN] = np.nan
    return cost


def _require_layer(grid: Any, layer: str) -> np.ndarray:
    if layer not in grid:
        raise KeyError(f"GridMap has no layer '{layer}'; layers are {grid.layers}")
    return np.array(grid[layer], dtype=np.float32)  # a copy: the map may move later


def grid_to_occupancy_grid(
    factory: MessageFactory, grid: Any, layer: str, frame_id: str, stamp: float
) -> Any:
    """A nav_msgs/OccupancyGrid of one cost layer of a GridMap (origin = corner of cell (0, 0))."""
    values = cost_to_occupancy(_require_layer(grid, layer))
    rows, cols = grid.shape
    x0, y0 = grid.position_of(0, 0)
    corner = np.eye(4)
    corner[:2, 3] = [x0 - grid.resolution / 2, y0 - grid.resolution / 2]
    header = make_header(factory, frame_id, stamp)
    info = factory.make(
        "nav_msgs/msg/MapMetaData",
        map_load_time=header.stamp,
        resolution=float(grid.resolution),
        width=cols,
        height=rows,
        origin=matrix_to_pose(factory, corner),
    )
    return factory.make(
        "nav_msgs/msg/OccupancyGrid", header=header, info=info, data=values.reshape(-1).copy()
    )


def _grid_from_cell00(
    resolution: float, cols: int, rows: int, x0: float, y0: float, what: str
) -> Any:
    """A GridMap whose cell (0, 0) has centre (x0, y0); ValueError if off hybridtrav's lattice."""
    from hybridtrav import GridMap

    kx, ky = x0 / resolution, y0 / resolution
    if abs(kx - round(kx)) > 1e-3 or abs(ky - round(ky)) > 1e-3:
        raise ValueError(
            f"{what}: cell centres ({x0}, {y0}) are not on hybridtrav's lattice of multiples "
            f"of the resolution "
            f"{resolution}; shift the map by a fraction of a cell before converting"
        )
    kx, ky = round(kx), round(ky)
    center = ((kx + (cols - 1) / 2) * resolution, (ky + (rows - 1) / 2) * resolution)
    grid = GridMap(
        length=(cols * resolution, rows * resolution), resolution=resolution, center=center
    )
    if grid.origin_index != (kx, ky):
        raise ValueError(f"{what}: internal lattice mismatch {grid.origin_index} != {(kx, ky)}")
    return grid


def _check_flat_orientation(matrix: np.ndarray, what: str) -> None:
    if not np.allclose(matrix[:3, :3], np.eye(3), atol=1e-9):
        raise ValueError(
            f"{what}: a rotated map is not supported (hybridtrav maps are axis-aligned)"
        )


def occupancy_grid_to_grid(message: Any, layer: str = "cost") -> tuple[Any, str, float]:
    """(GridMap with `layer` = costs, frame_id, stamp) of a nav_msgs/OccupancyGrid."""
    info = message.info
    width, height, resolution = int(info.width), int(info.height), float(info.resolution)
    data = np.asarray(message.data, dtype=np.int8).reshape(-1)
    if data.size != width * height:
        raise ValueError(f"OccupancyGrid has {data.size} values for {width} x {height} cells")
    origin = pose_to_matrix(info.origin)
    _check_flat_orientation(origin, "OccupancyGrid")
    x0, y0 = origin[0, 3] + resolution / 2, origin[1, 3] + resolution / 2
    grid = _grid_from_cell00(resolution, width, height, x0, y0, "OccupancyGrid")
    grid.add_layer(layer)
    grid[layer] = occupancy_to_cost(data.reshape(height, width))
    return grid, message.header.frame_id.lstrip("/"), header_stamp(message)


def grid_to_grid_map_message(
    factory: MessageFactory,
    grid: Any,
    frame_id: str,
    stamp: float,
    layers: list[str] | None = None,
    basic_layers: list[str] | None = None,
) -> Any:
    """A grid_map_msgs/GridMap of `layers` (default: all), column-major, start indices 0."""
    names = list(grid.layers if layers is None else layers)
    rows, cols = grid.shape
    centre = np.eye(4)
    centre[:2, 3] = grid.center
    dims = [
        factory.make(
            "std_msgs/msg/MultiArrayDimension", label="column_index", size=rows, stride=rows * cols
        ),
        factory.make("std_msgs/msg/MultiArrayDimension", label="row_index", size=cols, stride=cols),
    ]
    data = [
        factory.make(
            "std_msgs/msg/Float32MultiArray",
            layout=factory.make("std_msgs/msg/MultiArrayLayout", dim=dims, data_offset=0),
            data=np.ascontiguousarray(_require_layer(grid, name).reshape(-1)[::-1]),
        )
        for name in names
    ]
    header = make_header(factory, frame_id, stamp)
    info_fields = dict(
        resolution=float(grid.resolution),
        length_x=float(grid.length[0]),
        length_y=float(grid.length[1]),
        pose=matrix_to_pose(factory, centre),
    )
    fields = dict(
        layers=names,
        basic_layers=list(basic_layers or []),
        data=data,
        outer_start_index=0,
        inner_start_index=0,
    )
    if factory.ros1:  # grid_map's ROS 1 message keeps the header inside GridMapInfo
        return factory.make(
            "grid_map_msgs/msg/GridMap",
            info=factory.make("grid_map_msgs/msg/GridMapInfo", header=header, **info_fields),
            **fields,
        )
    return factory.make(
        "grid_map_msgs/msg/GridMap",
        header=header,
        info=factory.make("grid_map_msgs/msg/GridMapInfo", **info_fields),
        **fields,
    )


def _grid_map_layer(array: Any, nx: int, ny: int, start: tuple[int, int], name: str) -> np.ndarray:
    """One Float32MultiArray of grid_map storage -> hybridtrav (rows = y, cols = x) layer."""
    dims = list(array.layout.dim)
    values = np.asarray(array.data, dtype=np.float32).reshape(-1)[int(array.layout.data_offset) :]
    if len(dims) != 2 or dims[0].label not in ("column_index", "row_index"):
        raise ValueError(f"grid_map layer '{name}': layout labels must be column_index/row_index")
    if values.size < nx * ny:
        raise ValueError(f"grid_map layer '{name}' has {values.size} values for {nx} x {ny} cells")
    order = "F" if dims[0].label == "column_index" else "C"
    sizes = (int(dims[0].size), int(dims[1].size))
    if sizes != ((ny, nx) if order == "F" else (nx, ny)):
        raise ValueError(
            f"grid_map layer '{name}': layout sizes {sizes} do not match the map's "
            f"{nx} x {ny} cells (length / resolution)"
        )
    buffer = values[: nx * ny].reshape((nx, ny), order=order)  # grid_map (i along -x, j along -y)
    logical = np.roll(buffer, shift=(-start[0], -start[1]), axis=(0, 1))
    return np.ascontiguousarray(logical.T[::-1, ::-1])


def grid_map_message_to_grid(message: Any) -> tuple[Any, str, float]:
    """(GridMap with every layer, frame_id, stamp) of a grid_map_msgs/GridMap (ROS 1 or ROS 2)."""
    info = message.info
    header = message.header if hasattr(message, "header") else info.header
    resolution = float(info.resolution)
    nx, ny = int(round(info.length_x / resolution)), int(round(info.length_y / resolution))
    centre = pose_to_matrix(info.pose)
    _check_flat_orientation(centre, "grid_map message")
    if len(message.layers) != len(message.data):
        raise ValueError(
            f"grid_map message has {len(message.layers)} layer names but {len(message.data)} arrays"
        )
    x0 = centre[0, 3] - nx * resolution / 2 + resolution / 2
    y0 = centre[1, 3] - ny * resolution / 2 + resolution / 2
    grid = _grid_from_cell00(resolution, nx, ny, x0, y0, "grid_map message")
    start = (int(message.outer_start_index), int(message.inner_start_index))
    for name, array in zip(message.layers, message.data):
        grid.add_layer(name)
        grid[name] = _grid_map_layer(array, nx, ny, start, name)
    return grid, header.frame_id.lstrip("/"), stamp_to_seconds(header.stamp)
