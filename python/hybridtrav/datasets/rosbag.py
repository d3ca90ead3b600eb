"""Frames from ROS bags: ROS 1 `.bag`, ROS 2 bag folders (`.db3`, `.mcap`), via rosbags' AnyReader.

A first pass reads the small messages (TF, /tf_static once, odometry, camera info) and the header
stamps of clouds and images; each cloud is paired with the nearest image within `sync_tolerance`
seconds (each image used once), and left-over images become image-only frames. A second pass
decodes clouds and images and yields `Frame`s in stamp order. Every time is a message header stamp,
never the bag's record time. Topics are chosen by argument, or automatically when a bag has
exactly one topic of the needed type; a missing or ambiguous topic is an error that lists the
bag's topics with their types. The pose comes from an Odometry / PoseWithCovarianceStamped topic
(with covariance, propagated to the LIDAR) or from TF alone (`pose_topic="tf"`).
"""

from __future__ import annotations

import bisect
import logging
import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from hybridtrav.io import ros_messages as rm
from hybridtrav.io.bag_reader import BagContents, open_bag, select_topics
from hybridtrav.io.transform_buffer import TransformError
from hybridtrav.pipeline.frame import CameraCalibration, Frame

log = logging.getLogger(__name__)


@dataclass
class _Planned:
    stamp: float
    cloud: int | None  # ordinal of the cloud message on its topic
    image: int | None


def pair_by_stamp(
    cloud_stamps: list[float], image_stamps: list[float], tolerance: float
) -> list[_Planned]:
    """Pair each cloud with its nearest image within `tolerance` s; the plan is sorted by stamp."""
    order = sorted(range(len(image_stamps)), key=image_stamps.__getitem__)
    sorted_images = [image_stamps[i] for i in order]
    candidates = []
    for c, stamp in enumerate(cloud_stamps):
        k = bisect.bisect_left(sorted_images, stamp)
        near = [j for j in (k - 1, k) if 0 <= j < len(sorted_images)]
        if near:
            j = min(near, key=lambda j: abs(sorted_images[j] - stamp))
            if abs(sorted_images[j] - stamp) <= tolerance:
                candidates.append((abs(sorted_images[j] - stamp), c, order[j]))
    cloud_image: dict[int, int] = {}
    used: set[int] = set()
    for _, c, i in sorted(candidates):
        if i not in used:
            cloud_image[c] = i
            used.add(i)
    plan = [_Planned(s, c, cloud_image.get(c)) for c, s in enumerate(cloud_stamps)]
    plan += [_Planned(s, None, i) for i, s in enumerate(image_stamps) if i not in used]
    return sorted(plan, key=lambda p: (p.stamp, p.cloud is None))


class RosbagSequence:
    """A bag as a sequence of `Frame`s (iterate it); see the module docstring for the rules.

    `map_frame` defaults to the pose topic's parent frame, or the root of the TF tree above the
    LIDAR; `body_frame` names the child of a PoseWithCovarianceStamped (Odometry names its own).
    Frames whose pose cannot be looked up (before the first pose message, say) are skipped with a
    warning and counted in `skipped`. `T_map_lidar` is the pose of the clouds' frame; when no cloud
    topic is read, of the body frame (so image-only bags give T_map_body and T_camera_body).
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        cloud_topic: str | None = None,
        image_topic: str | None = None,
        camera_info_topic: str | None = None,
        pose_topic: str | None = None,
        map_frame: str | None = None,
        body_frame: str = "base_link",
        sync_tolerance: float = 0.05,
        tf_tolerance: float = 0.1,
    ) -> None:
        if not sync_tolerance >= 0:
            raise ValueError(f"sync_tolerance must be >= 0 seconds, got {sync_tolerance}")
        self.path = Path(path)
        self.sync_tolerance = sync_tolerance
        self.skipped = 0
        with open_bag(self.path) as reader:
            self.topic_types: dict[str, str] = {
                name: info.msgtype for name, info in reader.topics.items()
            }
            self.selected = select_topics(
                self.path, self.topic_types, cloud_topic, image_topic, camera_info_topic, pose_topic
            )
            self._contents = BagContents.read(reader, self.selected, body_frame, tf_tolerance)
        c = self._contents
        self.lidar_frame = c.cloud_frame or c.pose_child or c.image_frame
        self.map_frame = map_frame or c.pose_parent or c.buffer_root(self.lidar_frame)
        self._plan = pair_by_stamp(c.cloud_stamps, c.image_stamps, sync_tolerance)
        given = dict(cloud=cloud_topic, image=image_topic, camera_info=camera_info_topic, pose=pose_topic)
        self._report_topics(given)

    def _report_topics(self, given: dict[str, str | None]) -> None:
        """Say which topics are read (the chosen ones marked), and which frames lack a cloud or image."""
        chosen = []
        for kind, topic in (("cloud", self.selected.cloud), ("image", self.selected.image),
                            ("camera_info", self.selected.camera_info), ("pose", self.selected.pose or "tf")):
            how = "given" if given[kind] else "chosen"
            chosen.append(f"--{kind.replace('_', '-')}-topic {topic or '(none)'} ({how})")
        log.info("%s: reading %s", self.path, ", ".join(chosen))
        from hybridtrav.datasets.sources import warn_missing_parts

        warn_missing_parts(self.path, len(self._plan), sum(p.cloud is None for p in self._plan),
                           sum(p.image is None for p in self._plan),
                           f"topic {self.selected.cloud}" if self.selected.cloud else "no PointCloud2 topic",
                           f"topic {self.selected.image}" if self.selected.image else "no image topic")

    def __len__(self) -> int:
        """Number of frames planned (frames without a pose are skipped when iterating)."""
        return len(self._plan)

    def __iter__(self) -> Iterator[Frame]:
        wanted = {p.cloud: i for i, p in enumerate(self._plan) if p.cloud is not None}
        wanted_images = {p.image: i for i, p in enumerate(self._plan) if p.image is not None}
        self.skipped = 0
        parts: dict[int, dict[str, Any]] = {}
        next_index, emitted = 0, 0
        topics = [t for t in (self.selected.cloud, self.selected.image) if t]
        with open_bag(self.path) as reader:
            connections = [conn for conn in reader.connections if conn.topic in topics]
            ordinals = {topic: 0 for topic in topics}
            for connection, _, raw in reader.messages(connections=connections):
                ordinal = ordinals[connection.topic]
                ordinals[connection.topic] += 1
                message = reader.deserialize(raw, connection.msgtype)
                if connection.topic == self.selected.cloud:
                    index, key = wanted[ordinal], "cloud"
                else:
                    index, key = wanted_images[ordinal], "image"
                parts.setdefault(index, {})[key] = message
                while next_index < len(self._plan) and self._complete(
                    self._plan[next_index], parts.get(next_index)
                ):
                    frame = self._build(self._plan[next_index], parts.pop(next_index), emitted)
                    next_index += 1
                    if frame is not None:
                        emitted += 1
                        yield frame

    @staticmethod
    def _complete(plan: _Planned, got: dict[str, Any] | None) -> bool:
        got = got or {}
        return (plan.cloud is None or "cloud" in got) and (plan.image is None or "image" in got)

    def _build(self, plan: _Planned, got: dict[str, Any], index: int) -> Frame | None:
        c = self._contents
        try:
            T_map_lidar = c.buffer.lookup(self.map_frame, self.lidar_frame, plan.stamp)
        except TransformError as error:
            self.skipped += 1
            log.warning("skipping the frame at t=%.6f s of %s: %s", plan.stamp, self.path, error)
            return None
        points = rm.pointcloud2_to_points(got["cloud"]).xyz if "cloud" in got else None
        image = camera = None
        if "image" in got:
            message = got["image"]
            image = (
                rm.compressed_image_to_rgb(message)
                if hasattr(message, "format")
                else rm.image_to_rgb(message)
            )
            camera = self._camera(message, c.image_stamps[plan.image])
        return Frame(
            T_map_lidar=T_map_lidar,
            stamp=plan.stamp,
            points=points,
            image=image,
            pose_covariance=self._covariance(plan.stamp),
            camera=camera,
            index=index,
            T_body_lidar=self._body_lidar(plan.stamp),
        )

    def _body_lidar(self, stamp: float) -> np.ndarray | None:
        """T_body_lidar when the pose names a body frame other than the LIDAR's (the robot's heading
        then follows the body, planning/heading.py); None otherwise (the camera's direction is used)."""
        c = self._contents
        if not c.pose_child or c.pose_child == self.lidar_frame:
            return None
        try:
            return c.buffer.lookup(c.pose_child, self.lidar_frame, stamp)
        except TransformError:
            return None

    def _camera(self, image_message: Any, stamp: float) -> CameraCalibration | None:
        intrinsics = self._contents.camera_at(stamp)
        if intrinsics is None:
            return None
        camera_frame = image_message.header.frame_id.lstrip("/") or intrinsics.frame_id
        try:
            T_camera_lidar = self._contents.buffer.lookup(camera_frame, self.lidar_frame, stamp)
        except TransformError as error:
            log.warning("image at t=%.6f s has no camera -> lidar transform: %s", stamp, error)
            return None
        return CameraCalibration(
            K=intrinsics.K,
            distortion=intrinsics.distortion,
            width=intrinsics.width,
            height=intrinsics.height,
            T_camera_lidar=T_camera_lidar,
        )

    def _covariance(self, stamp: float) -> np.ndarray | None:
        c = self._contents
        if not c.covariances:
            return None
        k = bisect.bisect_left(c.covariance_stamps, stamp)
        near = [j for j in (k - 1, k) if 0 <= j < len(c.covariances)]
        covariance = c.covariances[min(near, key=lambda j: abs(c.covariance_stamps[j] - stamp))]
        buffer = c.buffer
        T_parent_body = buffer.lookup(c.pose_parent, c.pose_child, stamp)
        T_body_lidar = buffer.lookup(c.pose_child, self.lidar_frame, stamp)
        covariance = rm.propagate_pose_covariance(covariance, T_parent_body, T_body_lidar)
        rotation = np.kron(np.eye(2), buffer.lookup(self.map_frame, c.pose_parent, stamp)[:3, :3])
        return rotation @ covariance @ rotation.T  # expressed along the map axes


def rosbag_frames(path: str | os.PathLike[str], **options: Any) -> Iterator[Frame]:
    """Iterate the frames of a bag; `options` as for RosbagSequence."""
    yield from RosbagSequence(path, **options)
