"""rosbags typestores that know every message hybridtrav reads or writes (optional `bags` extra).

rosbags ships the standard ROS message sets, but not grid_map_msgs, and its ROS 1 (Noetic) store
lacks tf2_msgs. Both are registered here from their .msg definitions. grid_map's ROS 1 message
keeps the header inside GridMapInfo; its ROS 2 message has it at the top level.
"""

from __future__ import annotations

import functools
from typing import Any

_INSTALL_HINT = "reading and writing ROS bags needs rosbags: pip install 'hybridtrav[bags]'"

_GRID_MAP_ROS1 = {
    "grid_map_msgs/msg/GridMapInfo": """
std_msgs/Header header
float64 resolution
float64 length_x
float64 length_y
geometry_msgs/Pose pose
""",
    "grid_map_msgs/msg/GridMap": """
grid_map_msgs/GridMapInfo info
string[] layers
string[] basic_layers
std_msgs/Float32MultiArray[] data
uint16 outer_start_index
uint16 inner_start_index
""",
    "tf2_msgs/msg/TFMessage": "geometry_msgs/TransformStamped[] transforms\n",
}

_GRID_MAP_ROS2 = {
    "grid_map_msgs/msg/GridMapInfo": """
float64 resolution
float64 length_x
float64 length_y
geometry_msgs/Pose pose
""",
    "grid_map_msgs/msg/GridMap": """
std_msgs/Header header
grid_map_msgs/GridMapInfo info
string[] layers
string[] basic_layers
std_msgs/Float32MultiArray[] data
uint16 outer_start_index
uint16 inner_start_index
""",
}


def require_rosbags() -> None:
    """Raise ImportError with the install command when the optional rosbags package is missing."""
    try:
        import rosbags  # noqa: F401
    except ImportError as error:
        raise ImportError(_INSTALL_HINT) from error


@functools.lru_cache(maxsize=2)
def typestore_for(ros1: bool) -> Any:
    """The rosbags typestore of ROS 1 (Noetic) or ROS 2 (latest), with grid_map_msgs added."""
    require_rosbags()
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.LATEST)
    definitions = _GRID_MAP_ROS1 if ros1 else _GRID_MAP_ROS2
    types: dict[str, Any] = {}
    for name, text in definitions.items():
        if name not in store.types:
            types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def factory_for(ros1: bool) -> Any:
    """A RosbagsFactory over `typestore_for(ros1)`."""
    from hybridtrav.io.ros_common import RosbagsFactory

    return RosbagsFactory(typestore_for(ros1))
