"""The ROS node's logic without the ROS client library: messages in, Frames to the pipeline, maps out.

`NodeCore` receives messages (any objects with the ROS fields: rospy, rclpy or rosbags), converts them
with `io.ros_messages`, attaches the LIDAR pose and the camera extrinsic, and hands Frames to `Pipeline`:

- mode `live`: the seed's asynchronous design, `LivePipeline` (mapping and segmentation on arrival,
  generation on a timer; a burst of clouds faster than the mapper drops the oldest);
- mode `replay`: each cloud is mapped and a map generated at once, each image segmented at once, in
  arrival order, so the output equals `Pipeline.process` on the same frames (the test uses it).

Robustness: an input whose stamp is not newer than the last accepted one of its stream, or older than
the newest cloud by more than `max_lag`, is dropped as stale; a missing transform is waited for
(`transform_timeout`), then the input is skipped, as is an image without (matching) camera_info, each
with a warning and counted in `stats`. The rospy shell (node.py) owns subscriptions, TF, publishers.
"""

from __future__ import annotations

import json
import logging
import threading
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from hybridtrav.io import ros_messages as rm
from hybridtrav.io.transform_buffer import TransformError
from hybridtrav.pipeline.frame import Frame
from hybridtrav.ros.outputs import Publish, publish_result
from hybridtrav.ros.params import NodeParams
from hybridtrav.ros.pose_history import PoseHistory
from hybridtrav.ros.throttled_warnings import ThrottledWarnings

log = logging.getLogger("hybridtrav.ros")

# (target, source, stamp, timeout) -> T_target_source; raises TransformError when it cannot
TransformLookup = Callable[[str, str, float, float], np.ndarray]


class NodeCore:
    """Turns ROS messages into pipeline Frames and pipeline results into output messages."""

    def __init__(
        self,
        params: NodeParams,
        pipeline: Any,
        factory: Any,
        publish: Publish,
        lookup_transform: TransformLookup,
    ) -> None:
        self.params, self.pipeline, self.factory = params, pipeline, factory
        self._publish, self._lookup = publish, lookup_transform
        self.counts: dict[str, int] = {}
        self._counts_lock = threading.Lock()  # counters are bumped from every callback thread
        self._warnings = ThrottledWarnings(log)
        self._lock = threading.Lock()  # replay mode: one pipeline step at a time, in arrival order
        self._poses = PoseHistory(params.pose_history) if params.pose_source != "tf" else None
        self._pose_body_frame = params.body_frame
        self._camera_info: Any = None
        self._lidar_frame = params.lidar_frame
        self._camera_frame = params.camera_frame
        self._last_cloud_stamp = -np.inf
        self._step: tuple[float, float] | None = None  # replay: (stamp, s of mapping + generation)
        self._last_image_stamp = -np.inf
        self._newest_cloud_stamp = -np.inf
        self._unpaired: dict[str, dict[float, Any]] = {"image": {}, "labels": {}}
        self._needs_labels = pipeline.config.segmentation.kind == "oracle"
        self.live = None
        if params.mode == "live":
            from hybridtrav.pipeline.live import LivePipeline

            self.live = LivePipeline(pipeline, self._on_map)

    # --- life cycle ------------------------------------------------------------------------------
    def start(self) -> NodeCore:
        if self.live is not None:
            self.live.start()
        return self

    def stop(self) -> None:
        if self.live is not None:
            self.live.stop()
        if self.params.whole_drive_dir:  # after the last step (pipeline/whole_drive_files.py)
            from hybridtrav.pipeline.whole_drive_files import write_pipeline_whole_drive

            with self._lock:
                write_pipeline_whole_drive(self.pipeline, self.params.whole_drive_dir, self._last_cloud_stamp)

    def stats(self) -> dict[str, float]:
        """Every counter of the node and of the live pipeline (drops by cause, maps published)."""
        with self._counts_lock:
            stats: dict[str, float] = dict(sorted(self.counts.items()))
        if self.live is not None:
            live = self.live.stats
            stats.update(dropped_clouds=live.dropped_clouds, dropped_images=live.dropped_images,
                         generations=live.generations, pipeline_errors=live.errors)
        if self._step is not None:
            stats["last_step_stamp"], stats["last_step_seconds"] = self._step
        stats["last_cloud_stamp"] = float(self._last_cloud_stamp) if np.isfinite(self._last_cloud_stamp) else -1.0
        return stats

    def publish_stats(self) -> None:
        self._publish(
            "stats", lambda: self.factory.make("std_msgs/msg/String", data=json.dumps(self.stats()))
        )

    def count(self, kind: str) -> int:
        """Add one to counter `kind`; returns its new value."""
        with self._counts_lock:
            self.counts[kind] = self.counts.get(kind, 0) + 1
            return self.counts[kind]

    def _drop(self, kind: str, message: str) -> None:
        self._warnings.warn(kind, self.count(kind), message)
        if self.live is None:  # replay: every input's fate is reported at once
            self.publish_stats()

    # --- poses -----------------------------------------------------------------------------------
    def on_pose(self, message: Any) -> None:
        """An Odometry or PoseWithCovarianceStamped: the body pose in the map, with covariance."""
        transform, covariance = rm.pose_message_to_transform(message)
        if transform.parent and transform.parent != self.params.map_frame:
            self._drop(
                "pose_frame_mismatch",
                f"pose is in frame '{transform.parent}', expected "
                f"'{self.params.map_frame}'; using it as the map frame",
            )
        if transform.child:
            self._pose_body_frame = transform.child
        self._poses.add(
            transform.stamp, transform.matrix, covariance if np.any(covariance) else None
        )

    def lidar_pose(self, lidar_frame: str, stamp: float) -> tuple[np.ndarray, np.ndarray | None]:
        """(T_map_lidar, 6x6 covariance or None) at `stamp`; TransformError when not available."""
        timeout = self.params.transform_timeout
        if self._poses is None:
            return self._lookup(self.params.map_frame, lidar_frame, stamp, timeout), None
        T_map_body, covariance = self._poses.lookup(stamp, timeout)
        T_body_lidar = NodeParams.matrix(self.params.T_body_lidar)
        if T_body_lidar is None:
            body = self._pose_body_frame
            T_body_lidar = (
                np.eye(4)
                if body == lidar_frame
                else self._lookup(body, lidar_frame, stamp, timeout)
            )
        pose = T_map_body @ T_body_lidar
        if covariance is not None:
            covariance = rm.propagate_pose_covariance(covariance, T_map_body, T_body_lidar)
        return pose, covariance

    # --- clouds ----------------------------------------------------------------------------------
    def on_cloud(self, message: Any) -> None:
        """A PointCloud2: a mapping Frame (live: queued; replay: mapped and a map generated)."""
        self.count("clouds_received")
        stamp = rm.header_stamp(message)
        if (
            stamp <= self._last_cloud_stamp
            or stamp < self._newest_cloud_stamp - self.params.max_lag
        ):
            return self._drop(
                "stale_clouds",
                f"cloud at t={stamp:.3f} s is not newer than the last "
                f"one ({self._last_cloud_stamp:.3f} s): dropped",
            )
        self._newest_cloud_stamp = max(self._newest_cloud_stamp, stamp)
        lidar_frame = self.params.lidar_frame or message.header.frame_id.lstrip("/")
        try:
            points = rm.pointcloud2_to_points(message).xyz
            pose, covariance = self.lidar_pose(lidar_frame, stamp)
            frame = Frame(T_map_lidar=pose, stamp=stamp, points=points, pose_covariance=covariance)
        except TransformError as error:
            return self._drop("clouds_without_pose", f"cloud at t={stamp:.3f} s skipped: {error}")
        except (ValueError, TypeError) as error:
            return self._drop("bad_clouds", f"cloud at t={stamp:.3f} s skipped: {error}")
        self._last_cloud_stamp, self._lidar_frame = stamp, lidar_frame
        if self.live is not None:
            self.live.submit(frame)
            return
        with self._lock:
            start = time.perf_counter()
            self.pipeline.map_step(frame)
            result = self.pipeline.generate()
            # the pipeline's share of the latency, with the stamp it belongs to
            self._step = (stamp, time.perf_counter() - start)
            self.count("clouds_mapped")
            self._on_map(result)

    def _on_map(self, result: Any) -> None:
        publish_result(
            self.factory,
            self._publish,
            result,
            self.params.cost_layer,
            self.params.map_frame,
            self._camera_frame or "camera",
        )
        self.count("maps_published")
        if self.live is None:
            self.publish_stats()

    # --- images ----------------------------------------------------------------------------------
    def on_camera_info(self, message: Any) -> None:
        """The camera calibration; the newest one is used for every following image."""
        self._camera_info = message
        if self.count("camera_infos_received") == 1 and self.live is None:
            self.publish_stats()  # replay: say at once that images can be used from now on

    def on_image(self, message: Any) -> None:
        """A sensor_msgs/Image (colour)."""
        self._image_arrived("image", message, rm.image_to_rgb)

    def on_compressed_image(self, message: Any) -> None:
        """A sensor_msgs/CompressedImage (JPEG, PNG)."""
        self._image_arrived("image", message, rm.compressed_image_to_rgb)

    def on_labels(self, message: Any) -> None:
        """A raw class-id image (mono8/mono16) for the oracle segmenter, stamped like its image."""
        self._image_arrived("labels", message, rm.image_to_numpy)

    def _image_arrived(self, kind: str, message: Any, convert: Callable[[Any], np.ndarray]) -> None:
        self.count(f"{kind}s_received" if kind == "image" else "labels_received")
        stamp = rm.header_stamp(message)
        try:
            pixels = convert(message)
        except (ValueError, TypeError) as error:
            return self._drop(f"bad_{kind}", f"{kind} at t={stamp:.3f} s skipped: {error}")
        item = (stamp, message.header.frame_id.lstrip("/"), pixels)
        if not self._needs_labels:
            if kind == "image":
                self._segment(*item, labels=None)
            return
        other = "labels" if kind == "image" else "image"
        with self._lock:
            waiting = self._unpaired[other]
            match = next((s for s in waiting if abs(s - stamp) <= self.params.sync_tolerance), None)
            if match is None:
                pending = self._unpaired[kind]
                pending[stamp] = item
                while len(pending) > 4:  # the partner never came: forget the oldest
                    del pending[min(pending)]
                    self._drop(
                        "images_without_labels", "image or label image without its partner: dropped"
                    )
                return
            partner = waiting.pop(match)
        image, labels = (item, partner) if kind == "image" else (partner, item)
        self._segment(*image, labels=labels[2])

    def _segment(
        self, stamp: float, frame_id: str, rgb: np.ndarray, labels: np.ndarray | None
    ) -> None:
        if (
            stamp <= self._last_image_stamp
            or stamp < self._newest_cloud_stamp - self.params.max_lag
        ):
            return self._drop(
                "stale_images", f"image at t={stamp:.3f} s is out of order or late: dropped"
            )
        info = self._camera_info
        if info is None:
            return self._drop(
                "images_without_camera_info", "image skipped: no camera_info received yet"
            )
        if (int(info.width), int(info.height)) != (rgb.shape[1], rgb.shape[0]):
            return self._drop(
                "camera_info_mismatch",
                f"image is {rgb.shape[1]}x{rgb.shape[0]} but "
                f"camera_info is for {info.width}x{info.height}: image skipped",
            )
        if not self._lidar_frame:
            return self._drop(
                "images_without_pose", "image skipped: no cloud yet, so the lidar frame is unknown"
            )
        camera_frame = self.params.camera_frame or frame_id or info.header.frame_id.lstrip("/")
        try:
            T_camera_lidar = NodeParams.matrix(self.params.T_camera_lidar)
            if T_camera_lidar is None:
                T_camera_lidar = self._lookup(
                    camera_frame, self._lidar_frame, stamp, self.params.transform_timeout
                )
            pose, _ = self.lidar_pose(self._lidar_frame, stamp)
            camera = rm.camera_info_to_calibration(info, T_camera_lidar)
            frame = Frame(T_map_lidar=pose, stamp=stamp, image=rgb, camera=camera, labels=labels)
        except TransformError as error:
            return self._drop("images_without_pose", f"image at t={stamp:.3f} s skipped: {error}")
        except (ValueError, TypeError) as error:
            return self._drop("bad_image", f"image at t={stamp:.3f} s skipped: {error}")
        self._last_image_stamp, self._camera_frame = stamp, camera_frame
        if self.live is not None:
            self.live.submit(frame)
            return
        with self._lock:
            self.pipeline.segment_step(frame)
            self.count("images_segmented")
            self.publish_stats()
