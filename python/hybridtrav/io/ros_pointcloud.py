"""PointCloud2 <-> numpy, through a structured dtype built from the message's fields.

Any point layout works (field offsets, types, counts, byte order, padded rows). hybridtrav keeps
xyz as float32, the intensity and the per-point time when present, and drops every point with a
non-finite coordinate (no-return points of organised clouds).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hybridtrav.io.ros_common import MessageFactory, byte_array, make_header

# sensor_msgs/PointField datatype constants -> numpy type codes
_POINT_FIELD_TYPES = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 8: "f8"}
_TIME_FIELDS = ("t", "time", "timestamp", "time_stamp", "offset_time")


@dataclass
class PointCloud:
    """A cloud as hybridtrav uses it: (N, 3) float32 xyz, optional (N,) intensity and time.

    `time` holds the values of the cloud's time field as float64 in the field's own unit (Ouster
    `t` is nanoseconds since the scan start, Velodyne `time` seconds); `time_field` names it.
    """

    xyz: np.ndarray
    intensity: np.ndarray | None = None
    time: np.ndarray | None = None
    time_field: str | None = None


def pointcloud2_to_structured(message: Any) -> np.ndarray:
    """All points of a PointCloud2 as a 1-D structured array (native byte order, no padding)."""
    height, width, step, row_step = (
        int(message.height),
        int(message.width),
        int(message.point_step),
        int(message.row_step),
    )
    order = ">" if message.is_bigendian else "<"
    names, formats, offsets = [], [], []
    for f in message.fields:
        code = _POINT_FIELD_TYPES.get(int(f.datatype))
        if code is None:
            raise ValueError(f"PointCloud2 field '{f.name}' has unknown datatype {f.datatype}")
        count = max(int(f.count), 1)
        names.append(f.name)
        formats.append((order + code, (count,)) if count > 1 else order + code)
        offsets.append(int(f.offset))
    dtype = np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": step})
    if row_step < width * step:
        raise ValueError(
            f"PointCloud2 row_step {row_step} is smaller than width * point_step = {width * step}"
        )
    data = byte_array(message.data, "PointCloud2.data")
    if data.size < height * row_step:
        raise ValueError(
            f"PointCloud2 data has {data.size} bytes, "
            f"expected height * row_step = {height * row_step}"
        )
    rows = data[: height * row_step].reshape(height, row_step)[:, : width * step]
    points = np.frombuffer(np.ascontiguousarray(rows).tobytes(), dtype=dtype)
    return points.astype(points.dtype.newbyteorder("="), copy=False) if order == ">" else points


def pointcloud2_to_points(message: Any) -> PointCloud:
    """xyz (float32), intensity and time of a PointCloud2; points with NaN/inf are dropped."""
    points = pointcloud2_to_structured(message)
    names = points.dtype.names or ()
    missing = [axis for axis in "xyz" if axis not in names]
    if missing:
        raise ValueError(f"PointCloud2 has no field(s) {missing}; its fields are {list(names)}")
    used = [n for n in names if n in ("x", "y", "z", "intensity", *_TIME_FIELDS)]
    arrays = [n for n in used if points.dtype[n].shape != ()]  # a field with count > 1 is no single value per point
    if arrays:
        raise ValueError(f"PointCloud2 field(s) {arrays} have count > 1; hybridtrav reads them as scalars")
    xyz = np.stack([points[axis].astype(np.float32) for axis in "xyz"], axis=1)
    keep = np.isfinite(xyz).all(axis=1)
    cloud = PointCloud(xyz=np.ascontiguousarray(xyz[keep]))
    if "intensity" in names:
        cloud.intensity = np.ascontiguousarray(points["intensity"][keep].astype(np.float32))
    for name in _TIME_FIELDS:
        if name in names:
            cloud.time, cloud.time_field = (
                np.ascontiguousarray(points[name][keep].astype(np.float64)),
                name,
            )
            break
    return cloud


def points_to_pointcloud2(
    factory: MessageFactory,
    xyz: np.ndarray,
    frame_id: str,
    stamp: float,
    intensity: np.ndarray | None = None,
    time: np.ndarray | None = None,
) -> Any:
    """A little-endian, unpadded PointCloud2 with float32 x, y, z [, intensity] [, float64 time]."""
    xyz = np.asarray(xyz)
    if xyz.ndim != 2 or xyz.shape[1] != 3:
        raise ValueError(f"xyz must have shape (N, 3), got {xyz.shape}")
    columns = [("x", "<f4", 7), ("y", "<f4", 7), ("z", "<f4", 7)]
    extra = {"intensity": (intensity, "<f4", 7), "time": (time, "<f8", 8)}
    columns += [
        (name, code, kind) for name, (values, code, kind) in extra.items() if values is not None
    ]
    dtype = np.dtype([(name, code) for name, code, _ in columns])
    points = np.zeros(xyz.shape[0], dtype=dtype)
    for i, axis in enumerate("xyz"):
        points[axis] = xyz[:, i]
    for name, (values, _, _) in extra.items():
        if values is not None:
            values = np.asarray(values).reshape(-1)
            if values.size != xyz.shape[0]:
                raise ValueError(f"{name} has {values.size} values for {xyz.shape[0]} points")
            points[name] = values
    fields = [
        factory.make(
            "sensor_msgs/msg/PointField",
            name=name,
            offset=dtype.fields[name][1],
            datatype=kind,
            count=1,
        )
        for name, _, kind in columns
    ]
    return factory.make(
        "sensor_msgs/msg/PointCloud2",
        header=make_header(factory, frame_id, stamp),
        height=1,
        width=xyz.shape[0],
        fields=fields,
        is_bigendian=False,
        point_step=dtype.itemsize,
        row_step=dtype.itemsize * xyz.shape[0],
        data=np.frombuffer(points.tobytes(), np.uint8).copy(),
        is_dense=bool(np.isfinite(xyz).all()),
    )
