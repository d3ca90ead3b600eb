"""The ROS 1 node (rospy): subscriptions, TF, publishers and shutdown around `NodeCore`.

Everything that decides what happens to a message lives in core.py, which needs no ROS client;
this file only connects it to rospy. Inputs (names from `~` parameters, see params.py): a
PointCloud2, an Image or CompressedImage with its CameraInfo, label images for the oracle
segmenter, and the robot pose from TF (map -> lidar) or from Odometry / PoseWithCovarianceStamped.
Outputs, in the node's private namespace: `~cost_map` (nav_msgs/OccupancyGrid), `~elevation_cloud`
and `~cost_cloud` (sensor_msgs/PointCloud2), `~semantic_mask` (mono8) and `~semantic_mask_color`
(rgb8), and `~stats` (std_msgs/String, JSON counters, latched).
"""

from __future__ import annotations

import logging
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from hybridtrav.io.transform_buffer import TransformError
from hybridtrav.ros.core import NodeCore
from hybridtrav.ros.outputs import OUTPUT_NAMES
from hybridtrav.ros.params import NodeParams, read_node_params
from hybridtrav.ros.rospy_factory import RospyFactory

log = logging.getLogger("hybridtrav.ros")
NODE_NAME = "hybridtrav"


def _tf_lookup(buffer: Any) -> Callable[[str, str, float, float], np.ndarray]:
    """A `TransformLookup` over a tf2_ros.Buffer (waits up to the timeout, then TransformError)."""
    import rospy
    import tf2_ros

    from hybridtrav.io.ros_messages import transform_to_matrix

    def lookup(target: str, source: str, stamp: float, timeout: float) -> np.ndarray:
        try:
            stamped = buffer.lookup_transform(
                target, source, rospy.Time.from_sec(stamp), rospy.Duration.from_sec(timeout)
            )
        except (
            tf2_ros.LookupException,
            tf2_ros.ConnectivityException,
            tf2_ros.ExtrapolationException,
            tf2_ros.TransformException,
        ) as error:
            raise TransformError(
                f"no transform {target} <- {source} at t={stamp:.3f} s after waiting "
                f"{timeout} s: {error}"
            ) from None
        return transform_to_matrix(stamped.transform)

    return lookup


def build_pipeline(params: NodeParams) -> Any:
    """The Pipeline of the project's YAML configuration (`~config`, `~config_overrides`)."""
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.config.settings import load_pipeline_config

    overrides = dict(params.config_overrides)
    if params.generation_period is not None:
        overrides.setdefault("live", {})["generation_period"] = params.generation_period
    pipeline = Pipeline(load_pipeline_config(params.config, overrides))
    from hybridtrav.segmentation.domain_warning import warn_if_out_of_domain

    warn_if_out_of_domain(pipeline.segmenter, None)  # live topics are not the simulator's
    return pipeline


class CostMapNode:
    """The running node: rospy subscribers feed `NodeCore`, its outputs go to rospy publishers."""

    def __init__(self, params: NodeParams, pipeline: Any | None = None) -> None:
        import rospy
        import tf2_ros
        from geometry_msgs.msg import PoseWithCovarianceStamped
        from nav_msgs.msg import OccupancyGrid, Odometry
        from sensor_msgs.msg import CameraInfo, CompressedImage, Image, PointCloud2
        from std_msgs.msg import String

        self.params = params
        self.factory = RospyFactory()
        self.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(max(10.0, params.pose_history)))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        types = {
            "cost_map": OccupancyGrid,
            "elevation_cloud": PointCloud2,
            "cost_cloud": PointCloud2,
            "semantic_mask": Image,
            "semantic_mask_color": Image,
            "stats": String,
        }
        self.publishers = {
            name: rospy.Publisher(
                f"~{name}", types[name], queue_size=2, latch=name in ("stats", "cost_map")
            )
            for name in OUTPUT_NAMES
        }
        pipeline = pipeline if pipeline is not None else build_pipeline(params)
        self.core = NodeCore(
            params, pipeline, self.factory, self._publish, _tf_lookup(self.tf_buffer)
        ).start()
        kind = pipeline.config.segmentation.kind
        big = 1 << 24  # rospy reads a whole cloud per callback; a small buffer adds latency
        q = params.queue_size
        self.subscribers = [
            rospy.Subscriber(
                params.cloud_topic,
                PointCloud2,
                self._guard(self.core.on_cloud),
                queue_size=q,
                buff_size=big,
                tcp_nodelay=True,
            )
        ]
        if kind != "none":
            image_type, on_image = (
                (CompressedImage, self.core.on_compressed_image)
                if params.image_compressed
                else (Image, self.core.on_image)
            )
            self.subscribers += [
                rospy.Subscriber(
                    params.image_topic,
                    image_type,
                    self._guard(on_image),
                    queue_size=q,
                    buff_size=big,
                ),
                rospy.Subscriber(
                    params.camera_info_topic,
                    CameraInfo,
                    self._guard(self.core.on_camera_info),
                    queue_size=q,
                ),
            ]
            if kind == "oracle":
                self.subscribers.append(
                    rospy.Subscriber(
                        params.labels_topic,
                        Image,
                        self._guard(self.core.on_labels),
                        queue_size=q,
                        buff_size=big,
                    )
                )
        if params.pose_source != "tf":
            pose_type = Odometry if params.pose_source == "odometry" else PoseWithCovarianceStamped
            self.subscribers.append(
                rospy.Subscriber(
                    params.pose_topic, pose_type, self._guard(self.core.on_pose), queue_size=100
                )
            )
        self.stats_timer = rospy.Timer(
            rospy.Duration.from_sec(params.stats_period), lambda _: self.core.publish_stats()
        )
        self.core.publish_stats()
        log.info(
            "hybridtrav node up (mode %s, pose from %s, segmentation %s): clouds on %s",
            params.mode,
            params.pose_source,
            kind,
            rospy.resolve_name(params.cloud_topic),
        )

    def _publish(self, name: str, build: Callable[[], Any]) -> None:
        publisher = self.publishers[name]
        if publisher.get_num_connections() > 0 or name in ("stats", "cost_map"):
            publisher.publish(build())

    def _guard(self, callback: Callable[[Any], None]) -> Callable[[Any], None]:
        """A callback that logs, counts and survives any error: one bad message must not stop the node."""

        def guarded(message: Any) -> None:
            try:
                callback(message)
            except Exception:
                self.core.count("callback_errors")
                log.exception(
                    "hybridtrav node: a %s message could not be handled", type(message).__name__
                )

        return guarded

    def shutdown(self) -> None:
        """Stop the timer and the pipeline workers, and log the counters."""
        self.stats_timer.shutdown()
        for subscriber in self.subscribers:
            subscriber.unregister()
        self.core.stop()
        log.info("hybridtrav node stopped; counters: %s", self.core.stats())


def run_node(argv: list[str] | None = None) -> int:
    """Start the node, spin until shutdown (SIGINT, rosnode kill), stop cleanly; returns 0."""
    import rospy

    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("[%(levelname)s] [%(name)s] %(message)s"))
    logging.getLogger("hybridtrav").addHandler(handler)
    logging.getLogger("hybridtrav").setLevel(logging.INFO)
    rospy.init_node(NODE_NAME, argv=argv)
    try:
        params = read_node_params(rospy.get_param("~", {}))
        node = CostMapNode(params)
    except Exception as error:  # noqa: BLE001  (a bad parameter or config: say what, exit 2)
        log.error("hybridtrav node cannot start: %s", error)
        return 2
    rospy.on_shutdown(node.shutdown)
    rospy.spin()
    return 0
