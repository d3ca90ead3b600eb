"""What every ROS message conversion shares: stamps, headers, byte buffers and a message factory.

Conversions never import a ROS client library. Reading works on any object with the message's
attributes (rosbags dataclasses, rospy or rclpy messages): stamps may be `sec/nanosec` (ROS 2,
rosbags) or `secs/nsecs` (rospy), byte fields may be numpy arrays, `bytes` or lists. Writing goes
through a `MessageFactory`, which builds a message of a named type from keyword fields; a ROS 1
node supplies one that makes rospy messages, the bag code uses `RosbagsFactory`.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np


class MessageFactory(Protocol):
    """Builds messages by type name ('pkg/msg/Name'), so conversions stay client-library free.

    `ros1` tells conversions to use ROS 1 field names (Header.seq, CameraInfo.K/D/R/P) and
    layouts (grid_map's header inside GridMapInfo).
    """

    ros1: bool

    def make(self, msgtype: str, **fields: Any) -> Any:
        """Return a message of `msgtype` with the given fields (all fields are given)."""

    def time(self, sec: int, nanosec: int) -> Any:
        """Return a stamp value for a header (a Time message, or rospy.Time for rospy)."""


def normalize_msgtype(msgtype: str) -> str:
    """'sensor_msgs/Image' or 'sensor_msgs/msg/Image' -> 'sensor_msgs/msg/Image'."""
    parts = msgtype.split("/")
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3:
        return msgtype
    raise ValueError(f"message type must look like 'pkg/msg/Name', got {msgtype!r}")


class RosbagsFactory:
    """A `MessageFactory` over a rosbags typestore (ROS 1 when its Header has a `seq` field)."""

    def __init__(self, typestore: Any) -> None:
        self.typestore = typestore
        header = typestore.types["std_msgs/msg/Header"]
        self.ros1 = "seq" in header.__dataclass_fields__

    def make(self, msgtype: str, **fields: Any) -> Any:
        name = normalize_msgtype(msgtype)
        try:
            cls = self.typestore.types[name]
        except KeyError:
            raise KeyError(f"message type {name} is not registered in the typestore") from None
        return cls(**fields)

    def time(self, sec: int, nanosec: int) -> Any:
        return self.make("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)


def seconds_to_sec_nanosec(stamp: float) -> tuple[int, int]:
    """Split seconds into whole seconds and nanoseconds (rounded to the nearest nanosecond)."""
    if not np.isfinite(stamp) or stamp < 0:
        raise ValueError(f"stamp must be finite, non-negative seconds, got {stamp!r}")
    # Split off the whole seconds first: stamp * 1e9 of a Unix-time stamp exceeds float64's exact
    # integers and would be off by ~100 ns.
    seconds = int(np.floor(stamp))
    nanoseconds = int(round((float(stamp) - seconds) * 1e9))
    if nanoseconds == 1_000_000_000:
        seconds, nanoseconds = seconds + 1, 0
    return seconds, nanoseconds


def stamp_to_seconds(stamp: Any) -> float:
    """Seconds of a stamp object: `sec`/`nanosec` (ROS 2, rosbags) or `secs`/`nsecs` (rospy)."""
    if hasattr(stamp, "nanosec"):
        return int(stamp.sec) + int(stamp.nanosec) * 1e-9
    if hasattr(stamp, "nsecs"):
        return int(stamp.secs) + int(stamp.nsecs) * 1e-9
    raise TypeError(
        f"not a ROS time stamp: {type(stamp).__name__} has neither sec/nanosec nor secs/nsecs"
    )


def header_stamp(message: Any) -> float:
    """Seconds of `message.header.stamp` (the time the data was taken, not when it was recorded)."""
    return stamp_to_seconds(message.header.stamp)


def make_header(factory: MessageFactory, frame_id: str, stamp: float) -> Any:
    """A std_msgs/Header with `frame_id` and `stamp` seconds (seq = 0 under ROS 1)."""
    sec, nanosec = seconds_to_sec_nanosec(stamp)
    fields: dict[str, Any] = {"stamp": factory.time(sec, nanosec), "frame_id": frame_id}
    if factory.ros1:
        fields["seq"] = 0
    return factory.make("std_msgs/msg/Header", **fields)


def byte_array(data: Any, what: str) -> np.ndarray:
    """A 1-D uint8 view of a message byte field given as a numpy array, bytes-like, or list."""
    if isinstance(data, np.ndarray):
        return np.ascontiguousarray(data).view(np.uint8).reshape(-1)
    if isinstance(data, (bytes, bytearray, memoryview)):
        return np.frombuffer(data, dtype=np.uint8)
    try:
        return np.asarray(data, dtype=np.uint8).reshape(-1)
    except (TypeError, ValueError) as error:
        raise TypeError(f"{what}: expected bytes, got {type(data).__name__}") from error


def field(message: Any, *names: str) -> Any:
    """The first of `names` that `message` has (ROS 1 'K' vs ROS 2 'k'); AttributeError if none."""
    for name in names:
        if hasattr(message, name):
            return getattr(message, name)
    raise AttributeError(f"{type(message).__name__} has none of the fields {names}")
