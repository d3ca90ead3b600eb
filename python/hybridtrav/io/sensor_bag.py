"""Write `Frame`s as a sensor bag (clouds, images, camera info, TF, odometry): the reader's inverse.

Used to turn any sequence (RELLIS-3D, the simulator) into a bag for `rosbag play` or a ROS node,
and by the tests, which build their small bags with it instead of committing binary files. The
frame tree written is map -> body (Odometry with covariance, or /tf) -> lidar -> camera (both
/tf_static, from `T_body_lidar` and the first frame's camera calibration). Written atomically.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hybridtrav.io import ros_messages as rm
from hybridtrav.io.atomic import atomic_output
from hybridtrav.io.ros_types import factory_for, require_rosbags
from hybridtrav.pipeline.frame import Frame, check_rigid_transform


@dataclass
class SensorBagLayout:
    """Topic and frame names of a sensor bag, and how pose and images are stored."""

    cloud_topic: str = "/os1_cloud_node/points"
    image_topic: str = "/pylon_camera_node/image_raw"
    camera_info_topic: str = "/pylon_camera_node/camera_info"
    odometry_topic: str = "/odometry"
    map_frame: str = "map"
    body_frame: str = "base_link"
    lidar_frame: str = "os1_lidar"
    camera_frame: str = "camera"
    pose_as: str = "odometry"  # or "tf": the body pose on /tf, without covariance
    image_format: str = "raw"  # or "png" / "jpeg": CompressedImage on image_topic + "/compressed"


def write_sensor_bag(
    path: str | os.PathLike[str],
    frames: Iterable[Frame],
    layout: SensorBagLayout | None = None,
    T_body_lidar: np.ndarray | None = None,
    storage: str | None = None,
) -> Path:
    """Write `frames` to a ROS 1 `.bag` file, or a ROS 2 folder (storage 'mcap' or 'sqlite3')."""
    require_rosbags()
    layout = layout or SensorBagLayout()
    if layout.pose_as not in ("odometry", "tf") or layout.image_format not in (
        "raw",
        "png",
        "jpeg",
    ):
        raise ValueError(f"pose_as must be odometry/tf and image_format raw/png/jpeg, got {layout}")
    path = Path(path)
    ros1 = path.suffix == ".bag"
    storage = storage or ("ros1" if ros1 else "mcap")
    if ros1 != (storage == "ros1"):
        raise ValueError(
            f"a ROS 1 bag path ends in .bag and a ROS 2 bag folder does not; got {path} "
            f"with storage {storage!r}"
        )
    T_body_lidar = check_rigid_transform(
        np.eye(4) if T_body_lidar is None else T_body_lidar, "T_body_lidar"
    )
    factory = factory_for(ros1)
    store = factory.typestore
    serialize = store.serialize_ros1 if ros1 else store.serialize_cdr
    with atomic_output(path) as temp:
        writer = _open_writer(temp, ros1, storage)
        connections: dict[str, object] = {}

        def put(topic: str, message: object, stamp: float) -> None:
            msgtype = message.__msgtype__
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=store)
            sec, nanosec = rm.seconds_to_sec_nanosec(stamp)
            writer.write(
                connections[topic], sec * 1_000_000_000 + nanosec, serialize(message, msgtype)
            )

        try:
            static_written = False
            for frame in frames:
                if not static_written:
                    put("/tf_static", _static_tf(factory, layout, T_body_lidar, frame), frame.stamp)
                    static_written = True
                _write_frame(factory, layout, T_body_lidar, frame, put)
        finally:
            writer.close()
    return path


def _open_writer(temp: Path, ros1: bool, storage: str) -> object:
    if ros1:
        from rosbags.rosbag1 import Writer

        writer = Writer(temp)
    else:
        from rosbags.rosbag2 import StoragePlugin
        from rosbags.rosbag2 import Writer as Writer2

        if storage not in ("mcap", "sqlite3"):
            raise ValueError(f"a ROS 2 bag is stored as 'mcap' or 'sqlite3', got {storage!r}")
        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        writer = Writer2(temp, version=9, storage_plugin=plugin)
    writer.open()
    return writer


def _static_tf(
    factory: object, layout: SensorBagLayout, T_body_lidar: np.ndarray, frame: Frame
) -> object:
    transforms = [
        rm.StampedTransform(layout.body_frame, layout.lidar_frame, frame.stamp, T_body_lidar)
    ]
    if frame.camera is not None:
        T_lidar_camera = np.linalg.inv(frame.camera.T_camera_lidar)
        transforms.append(
            rm.StampedTransform(
                layout.lidar_frame, layout.camera_frame, frame.stamp, T_lidar_camera
            )
        )
    return rm.transforms_to_tf_message(factory, transforms)


def _write_frame(
    factory: object, layout: SensorBagLayout, T_body_lidar: np.ndarray, frame: Frame, put
) -> None:
    stamp = frame.stamp
    T_map_body = frame.T_map_lidar @ np.linalg.inv(T_body_lidar)
    body = rm.StampedTransform(layout.map_frame, layout.body_frame, stamp, T_map_body)
    if layout.pose_as == "odometry":
        covariance = None
        if frame.pose_covariance is not None:  # inverse of the reader's body -> lidar propagation
            covariance = rm.propagate_pose_covariance(
                frame.pose_covariance, frame.T_map_lidar, np.linalg.inv(T_body_lidar)
            )
        put(layout.odometry_topic, rm.odometry_message(factory, body, covariance), stamp)
    else:
        put("/tf", rm.transforms_to_tf_message(factory, [body]), stamp)
    if frame.points is not None:
        put(
            layout.cloud_topic,
            rm.points_to_pointcloud2(factory, frame.points, layout.lidar_frame, stamp),
            stamp,
        )
    if frame.image is not None:
        if layout.image_format == "raw":
            image = rm.numpy_to_image(factory, frame.image, "rgb8", layout.camera_frame, stamp)
            put(layout.image_topic, image, stamp)
        else:
            image = rm.rgb_to_compressed_image(
                factory, frame.image, layout.camera_frame, stamp, layout.image_format
            )
            put(layout.image_topic + "/compressed", image, stamp)
        if frame.camera is not None:
            cam = frame.camera
            info = rm.camera_info_message(
                factory, cam.K, cam.distortion, cam.width, cam.height, layout.camera_frame, stamp
            )
            put(layout.camera_info_topic, info, stamp)
