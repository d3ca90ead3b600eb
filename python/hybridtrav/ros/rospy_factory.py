"""A `MessageFactory` that builds rospy (genpy) messages, for the client-free conversions.

The conversions in `hybridtrav.io.ros_messages` fill message fields with numpy arrays. genpy
serialises `uint8[]` fields only from `bytes` and other arrays only from sequences of Python
numbers, so arrays are turned into those here, once, at the boundary to the client library.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np

from hybridtrav.io.ros_common import normalize_msgtype


def _plain(value: Any) -> Any:
    """numpy values as genpy serialises them: uint8 arrays -> bytes, other arrays -> lists."""
    if isinstance(value, np.ndarray):
        if value.dtype == np.uint8:
            return value.tobytes()
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, list):
        return [_plain(item) for item in value]
    return value


class RospyFactory:
    """Builds ROS 1 messages of the rospy client library by type name ('pkg/msg/Name')."""

    ros1 = True

    def __init__(self) -> None:
        self._classes: dict[str, type] = {}

    def message_class(self, msgtype: str) -> type:
        """The genpy class of `msgtype`; KeyError naming the package when it is not installed."""
        name = normalize_msgtype(msgtype)
        cls = self._classes.get(name)
        if cls is None:
            package, _, type_name = name.split("/")
            try:
                module = importlib.import_module(f"{package}.msg")
                cls = getattr(module, type_name)
            except (ImportError, AttributeError):
                raise KeyError(
                    f"ROS 1 message type {name} is not installed (Python package {package}.msg)"
                ) from None
            self._classes[name] = cls
        return cls

    def make(self, msgtype: str, **fields: Any) -> Any:
        """A message of `msgtype` with `fields` (numpy arrays converted for genpy)."""
        return self.message_class(msgtype)(**{key: _plain(value) for key, value in fields.items()})

    def time(self, sec: int, nanosec: int) -> Any:
        """A rospy.Time stamp."""
        import rospy

        return rospy.Time(int(sec), int(nanosec))
