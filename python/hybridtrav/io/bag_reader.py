"""Opening a bag, choosing its topics, and the first pass that indexes it (for datasets/rosbag.py).

Kept apart from the frame assembly so that each part stays small: `open_bag` turns every way a bag
can be wrong (missing, not a bag, damaged) into one clear error; `select_topics` checks requested
topics against the bag's and picks unambiguous ones; `BagContents.read` collects transforms,
poses, camera infos and the header stamps of clouds and images.
"""

from __future__ import annotations

import bisect
import contextlib
import os
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hybridtrav.io import ros_messages as rm
from hybridtrav.io.ros_types import require_rosbags, typestore_for
from hybridtrav.io.transform_buffer import TransformBuffer

CLOUD_TYPES = ("sensor_msgs/msg/PointCloud2",)
IMAGE_TYPES = ("sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage")
CAMERA_INFO_TYPES = ("sensor_msgs/msg/CameraInfo",)
POSE_TYPES = ("nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseWithCovarianceStamped")
TF_TYPES = ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage")


class MissingTopicError(KeyError):
    """A requested topic is not in the bag; the message lists the bag's topics, one per line."""

    def __str__(self) -> str:  # KeyError would show the repr, with the newlines escaped
        return str(self.args[0])


@contextlib.contextmanager
def open_bag(path: str | os.PathLike[str]) -> Iterator[Any]:
    """An open rosbags AnyReader for a ROS 1 .bag file or a ROS 2 bag folder (or a file in it)."""
    require_rosbags()
    from rosbags.highlevel import AnyReader

    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"no bag at {path}")
    if (
        path.is_file()
        and path.suffix in (".db3", ".mcap")
        and (path.parent / "metadata.yaml").is_file()
    ):
        path = path.parent  # a ROS 2 bag is its folder
    ros1 = path.is_file()
    try:
        reader = AnyReader([path], default_typestore=typestore_for(ros1))
        reader.open()
    except Exception as error:  # rosbags raises several error kinds for damaged or foreign files
        raise ValueError(f"cannot read bag {path}: {error}") from error
    try:
        yield reader
    except _damage_errors() as error:  # a damaged chunk or message found while reading
        raise ValueError(f"cannot read bag {path}: {error}") from error
    finally:
        reader.close()


def _damage_errors() -> tuple[type[BaseException], ...]:
    import struct

    from rosbags.highlevel import AnyReaderError
    from rosbags.rosbag1 import ReaderError as Ros1ReaderError
    from rosbags.rosbag2 import ReaderError as Ros2ReaderError

    return (
        AnyReaderError,
        Ros1ReaderError,
        Ros2ReaderError,
        struct.error,
        EOFError,
        OverflowError,
        UnicodeDecodeError,
        IndexError,
    )


def describe_topics(topics: dict[str, str]) -> str:
    """One line per topic, 'name (type)', for error messages."""
    return (
        "\n".join(f"  {name} ({msgtype})" for name, msgtype in sorted(topics.items()))
        or "  (no topics)"
    )


@dataclass
class SelectedTopics:
    """The topics a RosbagSequence reads; None where the bag has none of the kind (or it is off)."""

    cloud: str | None
    image: str | None
    camera_info: str | None
    pose: str | None
    tf: list[str]


def _select(
    path: Path, topics: dict[str, str], requested: str | None, types: tuple[str, ...], argument: str
) -> str | None:
    if requested == "":
        return None  # switched off by the caller
    if requested is not None:
        if requested not in topics:
            raise MissingTopicError(
                f"bag {path} has no topic {requested!r} ({argument}); its topics are:\n"
                f"{describe_topics(topics)}"
            )
        if topics[requested] not in types:
            raise ValueError(
                f"topic {requested!r} in bag {path} has type {topics[requested]}, expected one of "
                f"{list(types)} for {argument}"
            )
        return requested
    candidates = sorted(name for name, msgtype in topics.items() if msgtype in types)
    if len(candidates) > 1:
        raise ValueError(
            f"bag {path} has several topics for {argument} ({candidates}); choose one with "
            f"{argument}=...; its topics are:\n{describe_topics(topics)}"
        )
    return candidates[0] if candidates else None


def select_topics(
    path: Path,
    topics: dict[str, str],
    cloud: str | None,
    image: str | None,
    camera_info: str | None,
    pose: str | None,
) -> SelectedTopics:
    """Check or choose every topic; an error lists the bag's topics when one is missing or wrong."""
    selected = SelectedTopics(
        cloud=_select(path, topics, cloud, CLOUD_TYPES, "cloud_topic"),
        image=_select(path, topics, image, IMAGE_TYPES, "image_topic"),
        camera_info=_select(path, topics, camera_info, CAMERA_INFO_TYPES, "camera_info_topic"),
        pose=None if pose == "tf" else _select(path, topics, pose, POSE_TYPES, "pose_topic"),
        tf=sorted(name for name, msgtype in topics.items() if msgtype in TF_TYPES),
    )
    if selected.cloud is None and selected.image is None:
        raise ValueError(
            f"bag {path} has no PointCloud2, Image or CompressedImage topic to read; its topics "
            f"are:\n{describe_topics(topics)}"
        )
    if selected.pose is None and not selected.tf:
        raise ValueError(
            f"bag {path} has no pose: no Odometry / PoseWithCovarianceStamped topic and no /tf; "
            f"its topics are:\n{describe_topics(topics)}"
        )
    return selected


@dataclass
class BagContents:
    """What the first pass over a bag found (everything but the clouds' and images' pixels)."""

    buffer: TransformBuffer
    cloud_stamps: list[float] = field(default_factory=list)
    image_stamps: list[float] = field(default_factory=list)
    cloud_frame: str | None = None
    image_frame: str | None = None
    pose_parent: str | None = None
    pose_child: str | None = None
    covariance_stamps: list[float] = field(default_factory=list)
    covariances: list[np.ndarray] = field(default_factory=list)
    camera_stamps: list[float] = field(default_factory=list)
    cameras: list[rm.CameraIntrinsics] = field(default_factory=list)

    @classmethod
    def read(
        cls, reader: Any, selected: SelectedTopics, body_frame: str, tf_tolerance: float
    ) -> BagContents:
        """Index the bag: one pass over every selected topic, in record order."""
        contents = cls(buffer=TransformBuffer(tf_tolerance))
        wanted = [
            t for t in (selected.cloud, selected.image, selected.camera_info, selected.pose) if t
        ]
        connections = [c for c in reader.connections if c.topic in wanted + selected.tf]
        tf_entries = []
        for connection, _, raw in reader.messages(connections=connections):
            message = reader.deserialize(raw, connection.msgtype)
            topic = connection.topic
            if topic in selected.tf:
                static = topic.rstrip("/").endswith("tf_static")
                tf_entries += [(entry, static) for entry in rm.tf_message_to_transforms(message)]
            elif topic == selected.cloud:
                contents.cloud_stamps.append(rm.header_stamp(message))
                contents.cloud_frame = contents.cloud_frame or message.header.frame_id.lstrip("/")
            elif topic == selected.image:
                contents.image_stamps.append(rm.header_stamp(message))
                contents.image_frame = contents.image_frame or message.header.frame_id.lstrip("/")
            elif topic == selected.camera_info:
                contents._add_camera(
                    rm.header_stamp(message), rm.camera_info_to_intrinsics(message)
                )
            else:
                contents._add_pose(message, body_frame)
        for (
            entry,
            static,
        ) in tf_entries:  # the pose topic owns its child frame: TF for it is ignored
            if entry.child != contents.pose_child:
                contents.buffer.add(entry, static=static)
        return contents

    def _add_camera(self, stamp: float, intrinsics: rm.CameraIntrinsics) -> None:
        k = bisect.bisect_right(self.camera_stamps, stamp)
        self.camera_stamps.insert(k, stamp)
        self.cameras.insert(k, intrinsics)

    def _add_pose(self, message: Any, body_frame: str) -> None:
        transform, covariance = rm.pose_message_to_transform(message)
        child = transform.child or body_frame
        transform = rm.StampedTransform(transform.parent, child, transform.stamp, transform.matrix)
        self.pose_parent, self.pose_child = (
            self.pose_parent or transform.parent,
            self.pose_child or child,
        )
        self.buffer.add(transform)
        k = bisect.bisect_right(self.covariance_stamps, transform.stamp)
        self.covariance_stamps.insert(k, transform.stamp)
        self.covariances.insert(k, covariance)

    def camera_at(self, stamp: float) -> rm.CameraIntrinsics | None:
        """The camera info nearest in time to `stamp`, or None when the bag has none."""
        if not self.cameras:
            return None
        k = bisect.bisect_left(self.camera_stamps, stamp)
        near = [j for j in (k - 1, k) if 0 <= j < len(self.cameras)]
        return self.cameras[min(near, key=lambda j: abs(self.camera_stamps[j] - stamp))]

    def buffer_root(self, frame: str | None) -> str | None:
        """The top of the TF tree above `frame` (the fixed frame when no map frame is named)."""
        if frame is None or frame not in self.buffer.frames:
            return frame
        return self.buffer.root_of(frame)
