"""NodeCore, the ROS node's client-free logic, fed rosbags messages and driving a fake pipeline.

No ROS master and no rospy here: these tests pin down what the node does with each message
(Frames handed to the pipeline, poses and extrinsics attached, stale/mismatched/unposed inputs
dropped and counted, bursts reported) with hand-built inputs and exact expectations.
"""

from __future__ import annotations

import json
import threading
import time

import numpy as np
import pytest

pytest.importorskip("rosbags", reason="the rosbags package (bags extra) builds the test messages")

from hybridtrav.config.settings import PipelineConfig
from hybridtrav.io import ros_messages as rm
from hybridtrav.io.ros_geometry import StampedTransform
from hybridtrav.io.ros_types import factory_for
from hybridtrav.io.transform_buffer import TransformError
from hybridtrav.pipeline.pipeline import PipelineResult
from hybridtrav.ros.core import NodeCore
from hybridtrav.ros.params import NodeParams, read_node_params
from hybridtrav.ros.pose_history import PoseHistory

F = factory_for(ros1=True)
K = np.array([[50.0, 0.0, 16.0], [0.0, 50.0, 12.0], [0.0, 0.0, 1.0]])
T_CAMERA_LIDAR = np.array([[0.0, -1, 0, 0], [0, 0, -1, 0.25], [1, 0, 0, -0.5], [0, 0, 0, 1]])


def translation(x: float, y: float = 0.0) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:2, 3] = [x, y]
    return matrix


class FakePipeline:
    """Records the Frames it is given; generate() returns a 4 x 4 map stamped with the last cloud."""

    def __init__(self, kind: str = "oracle", mode_live: dict | None = None) -> None:
        self.config = PipelineConfig(segmentation={"kind": kind}, live=mode_live or {})
        self.mapped, self.segmented = [], []
        self.entered, self.release = threading.Event(), threading.Event()
        self.release.set()

    def map_step(self, frame):
        self.entered.set()
        self.release.wait(10.0)
        self.mapped.append(frame)
        return 0.0

    def segment_step(self, frame):
        self.segmented.append(frame)

    def generate(self):
        from hybridtrav import GridMap

        grid = GridMap(length=(2.0, 2.0), resolution=0.5, center=(0.0, 0.0))
        for name in ("elevation", "fused_cost"):
            grid.add_layer(name)
        grid["elevation"] = np.full((4, 4), 0.5, np.float32)
        cost = np.array([[np.nan, 0.0, 0.25, 1.0]] * 4, np.float32)
        grid["fused_cost"] = cost
        mask = np.full((6, 8), 3, np.uint8) if self.segmented else None
        return PipelineResult(
            grid=grid,
            stamp=self.mapped[-1].stamp,
            T_map_lidar=self.mapped[-1].T_map_lidar,
            mask=mask,
        )


class FakeTf:
    """A TransformLookup over fixed edges; missing ones raise TransformError like the TF wrapper."""

    def __init__(self) -> None:
        self.edges = {("camera", "lidar"): T_CAMERA_LIDAR}
        self.poses: dict[float, np.ndarray] = {}
        self.calls: list[tuple] = []

    def __call__(self, target, source, stamp, timeout):
        self.calls.append((target, source, stamp, timeout))
        if (target, source) == ("map", "lidar") and stamp in self.poses:
            return self.poses[stamp]
        if (target, source) in self.edges:
            return self.edges[(target, source)]
        raise TransformError(f"no transform {target} <- {source} at {stamp}")


def make_core(kind="oracle", **params):
    outputs: list[tuple[str, object]] = []
    pipeline, tf = FakePipeline(kind, params.pop("live", None)), FakeTf()
    core = NodeCore(
        NodeParams(mode=params.pop("mode", "replay"), **params),
        pipeline,
        F,
        lambda name, build: outputs.append((name, build())),
        tf,
    )
    return core, pipeline, tf, outputs


def cloud(stamp: float, frame: str = "lidar"):
    xyz = np.array([[1.0, 2.0, 0.0], [3.0, 0.0, 1.0], [np.nan, 0, 0]], np.float32)
    return rm.points_to_pointcloud2(F, xyz, frame, stamp)


def image(stamp: float, width: int = 32, height: int = 24, value: int = 7):
    return rm.numpy_to_image(
        F, np.full((height, width, 3), value, np.uint8), "rgb8", "camera", stamp
    )


def labels(stamp: float, width: int = 32, height: int = 24):
    return rm.numpy_to_image(F, np.full((height, width), 3, np.uint8), "mono8", "camera", stamp)


def camera_info(width: int = 32, height: int = 24):
    return rm.camera_info_message(F, K, np.zeros(5), width, height, "camera", 0.0)


def named(outputs, name):
    return [message for n, message in outputs if n == name]


def test_cloud_becomes_a_posed_frame_and_a_published_cost_map():
    core, pipeline, tf, outputs = make_core()
    tf.poses[1.0] = translation(5.0, -2.0)
    core.on_cloud(cloud(1.0))
    (frame,) = pipeline.mapped
    np.testing.assert_array_equal(frame.points, [[1, 2, 0], [3, 0, 1]])  # the NaN point is gone
    np.testing.assert_array_equal(frame.T_map_lidar, translation(5.0, -2.0))
    assert frame.stamp == 1.0 and frame.pose_covariance is None
    assert tf.calls == [("map", "lidar", 1.0, 0.2)]
    (grid,) = named(outputs, "cost_map")
    assert list(grid.data) == [-1, 0, 25, 100] * 4  # nav2 values: unknown, free, graded, lethal
    assert grid.header.frame_id == "map" and rm.header_stamp(grid) == 1.0
    (elevation,) = named(outputs, "elevation_cloud")
    assert elevation.width == 16
    (costs,) = named(outputs, "cost_cloud")
    assert costs.width == 12  # the 4 unknown-cost cells are left out
    stats = json.loads(named(outputs, "stats")[-1].data)
    assert (
        stats["clouds_mapped"] == 1
        and stats["maps_published"] == 1
        and stats["last_cloud_stamp"] == 1.0
    )


def test_out_of_order_late_and_unposed_clouds_are_dropped_and_counted():
    core, pipeline, tf, _ = make_core(max_lag=1.0)
    tf.poses.update({2.0: np.eye(4), 5.0: np.eye(4)})
    core.on_cloud(cloud(2.0))
    core.on_cloud(cloud(2.0))  # a repeat
    core.on_cloud(cloud(1.5))  # out of order
    core.on_cloud(cloud(3.0))  # no transform at this time: waited for, then skipped
    core.on_cloud(cloud(5.0))
    assert [f.stamp for f in pipeline.mapped] == [2.0, 5.0]
    stats = core.stats()
    assert (
        stats["stale_clouds"] == 2
        and stats["clouds_without_pose"] == 1
        and stats["clouds_received"] == 5
    )


def test_image_with_labels_is_segmented_with_camera_info_and_tf_extrinsic():
    core, pipeline, tf, outputs = make_core()
    tf.poses.update({1.0: translation(1.0), 1.1: translation(2.0)})
    core.on_camera_info(camera_info())
    core.on_cloud(cloud(1.0))
    core.on_labels(labels(1.1))  # the label image may come first: held until its image arrives
    assert pipeline.segmented == []
    core.on_image(image(1.1))
    (frame,) = pipeline.segmented
    np.testing.assert_array_equal(frame.camera.K, K)
    np.testing.assert_array_equal(frame.camera.T_camera_lidar, T_CAMERA_LIDAR)
    np.testing.assert_array_equal(
        frame.T_map_lidar, translation(2.0)
    )  # the lidar pose at the image stamp
    assert frame.labels.shape == (24, 32) and (frame.labels == 3).all() and (frame.image == 7).all()
    tf.poses[1.2] = translation(3.0)
    core.on_cloud(cloud(1.2))
    assert named(outputs, "semantic_mask")[-1].encoding == "mono8"
    assert named(outputs, "semantic_mask_color")[-1].encoding == "rgb8"


def test_camera_info_of_another_size_skips_the_image():
    core, pipeline, tf, _ = make_core(kind="torchscript")
    tf.poses.update({1.0: np.eye(4), 2.0: np.eye(4), 3.0: np.eye(4)})
    core.on_image(image(0.5))  # before any camera_info
    core.on_camera_info(camera_info(width=64, height=48))
    core.on_cloud(cloud(1.0))
    core.on_image(image(2.0))
    assert pipeline.segmented == []
    core.on_camera_info(camera_info())
    core.on_image(image(3.0))
    assert [f.stamp for f in pipeline.segmented] == [3.0]
    stats = core.stats()
    assert stats["camera_info_mismatch"] == 1 and stats["images_without_camera_info"] == 1


def test_camera_extrinsic_from_a_parameter_skips_tf():
    T = np.eye(4)
    T[:3, :3] = T_CAMERA_LIDAR[:3, :3]
    core, pipeline, tf, _ = make_core(kind="torchscript", T_camera_lidar=T.reshape(-1).tolist())
    tf.poses.update({1.0: np.eye(4)})
    tf.edges.clear()
    core.on_camera_info(camera_info())
    core.on_cloud(cloud(1.0))
    core.on_image(image(1.0))
    np.testing.assert_array_equal(pipeline.segmented[0].camera.T_camera_lidar, T)


def test_odometry_pose_is_interpolated_moved_to_the_lidar_with_its_covariance():
    T_body_lidar = translation(0.0, 1.0)
    core, pipeline, tf, _ = make_core(
        pose_source="odometry", T_body_lidar=T_body_lidar.reshape(-1).tolist()
    )
    covariance = np.diag([0.1, 0.1, 0.1, 0.0, 0.0, 0.04])
    for stamp, x in ((1.0, 0.0), (2.0, 4.0)):
        transform = StampedTransform("map", "base_link", stamp, translation(x))
        core.on_pose(rm.odometry_message(F, transform, covariance))
    core.on_cloud(cloud(1.25))
    (frame,) = pipeline.mapped
    np.testing.assert_allclose(frame.T_map_lidar, translation(1.0, 1.0))
    # lever arm (0, 1, 0): a yaw error d moves the lidar to (-d, 1), so var(x) gains var(yaw) = 0.04
    # and x correlates negatively with yaw
    assert frame.pose_covariance[0, 0] == pytest.approx(0.1 + 0.04)
    assert frame.pose_covariance[0, 5] == pytest.approx(-0.04)
    assert frame.pose_covariance[1, 1] == pytest.approx(0.1)
    assert tf.calls == []


def test_a_burst_of_clouds_faster_than_the_mapper_drops_the_oldest_and_reports_it():
    core, pipeline, tf, _ = make_core(
        mode="live", live={"cloud_queue": 2, "generation_period": 0.01}
    )
    tf.poses.update({float(s): np.eye(4) for s in range(1, 7)})
    pipeline.release.clear()
    core.start()
    try:
        core.on_cloud(cloud(1.0))
        assert pipeline.entered.wait(5.0), "the mapping worker never took the first cloud"
        for stamp in range(2, 7):  # the mapper is busy with cloud 1: the queue holds 2 of these 5
            core.on_cloud(cloud(float(stamp)))
        assert core.stats()["dropped_clouds"] == 3
        pipeline.release.set()
        deadline = time.monotonic() + 10.0
        while len(pipeline.mapped) < 3 and time.monotonic() < deadline:
            time.sleep(0.01)
    finally:
        core.stop()
    assert [f.stamp for f in pipeline.mapped] == [1.0, 5.0, 6.0]  # the newest two survived


def test_pose_history_exact_interpolated_waiting_and_missing():
    history = PoseHistory(history=10.0)
    with pytest.raises(TransformError, match="no pose received"):
        history.lookup(1.0)
    history.add(1.0, translation(1.0), None)
    history.add(3.0, translation(3.0), np.eye(6))
    pose, covariance = history.lookup(1.0)
    assert pose is not None and covariance is None
    pose, covariance = history.lookup(2.5)
    np.testing.assert_allclose(pose, translation(2.5))
    np.testing.assert_array_equal(covariance, np.eye(6))  # the nearer sample's
    with pytest.raises(TransformError, match="known from 1.000000 to 3.000000"):
        history.lookup(4.0, timeout=0.01)
    threading.Timer(0.05, history.add, (5.0, translation(5.0), None)).start()
    np.testing.assert_allclose(history.lookup(4.0, timeout=5.0)[0], translation(4.0))
    history.add(20.0, translation(20.0), None)  # samples older than 10 s are forgotten
    with pytest.raises(TransformError):
        history.lookup(4.0)


def test_parameters_are_checked_by_name():
    assert read_node_params({"mode": "replay"}).mode == "replay"
    with pytest.raises(ValueError, match="cloud_topik"):
        read_node_params({"cloud_topik": "x"})
    with pytest.raises(ValueError, match="T_camera_lidar"):
        read_node_params({"T_camera_lidar": [1.0] * 16})
    with pytest.raises(ValueError, match="pose_source"):
        read_node_params({"pose_source": "gps"})

