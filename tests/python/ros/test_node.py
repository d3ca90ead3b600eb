"""The ROS 1 node end to end: a real `rosmaster` on a free loopback port, the node in a subprocess,
a short synthetic drive published from this test, and the received cost maps compared cell for
cell with the offline `Pipeline.process` on the same frames.

What is checked:
- replay mode, pose from TF, oracle segmentation: after each frame (TF, camera_info, label image,
  image, then the cloud) the node's OccupancyGrid equals `cost_to_occupancy` of the offline
  pipeline's `fused_cost` for the same frames, with the same origin, size and resolution;
- live mode (generation on the timer), pose from Odometry with covariance: a cloud before any pose
  is waited for and then skipped, an out-of-order cloud is dropped, an image whose camera_info has
  another size is skipped, all counted in `~stats`; the map stamped with the last cloud equals the
  offline result; SIGINT stops the node cleanly (exit code 0, no traceback);
- the live mode and the real RELLIS-3D frame: test_node_live.py and test_node_rellis.py, with the
  helpers of this file.
Deterministic by construction: the test waits for the node's own reports (`~stats`, the map's
stamp) before the next message, never for a fixed time. Stamps are multiples of 1/4 s so that
they survive the secs/nsecs round trip exactly.
"""

from __future__ import annotations

import json
import shutil
import threading
import time

import numpy as np
import pytest

rospy = pytest.importorskip(
    "rospy", reason="ROS 1 is not installed (apt-get install python3-rospy; `make test` does)"
)
if shutil.which("rosmaster") is None:
    pytest.skip(
        "rosmaster is not installed (apt-get install python3-rosmaster; `make test` does)",
        allow_module_level=True,
    )
# Debian's rospy 1.15 still calls Condition.notifyAll (deprecated since Python 3.10)
pytestmark = pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning")

from hybridtrav.io import ros_messages as rm
from hybridtrav.io.ros_geometry import StampedTransform
from hybridtrav.pipeline.frame import CameraCalibration, Frame
from hybridtrav.ros.launcher import NodeProcess
from hybridtrav.ros.rospy_factory import RospyFactory
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import CameraInfo, Image, PointCloud2
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

F = RospyFactory()
PYTHONPATH = str(__import__("pathlib").Path(__file__).resolve().parents[3] / "python")
W, H = 64, 48
K = np.array([[40.0, 0.0, 32.0], [0.0, 40.0, 24.0], [0.0, 0.0, 1.0]])
# lidar x forward, z up -> camera optical (x right, y down, z forward), camera 0.125 m above the lidar
T_CAMERA_LIDAR = np.array([[0.0, -1, 0, 0], [0, 0, -1, 0.125], [1, 0, 0, 0], [0, 0, 0, 1]])
GRASS, SKY = 3, 7
PIPELINE_SETTINGS = {"segmentation": {"kind": "oracle", "mask_size": [W, H]}}
TIMEOUT = 20.0


# --- the synthetic drive -------------------------------------------------------------------------
def lidar_pose(x: float, yaw: float) -> np.ndarray:
    pose = np.eye(4)
    pose[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    pose[:3, 3] = [x, 0.0, 1.0]
    return pose


def scene_points(T_map_lidar: np.ndarray) -> np.ndarray:
    """Flat ground (z = 0) around the robot and a 0.8 m box at x = 4 m, in the lidar frame."""
    g = np.arange(-6.0, 6.0, 0.2)
    gx, gy = np.meshgrid(g + T_map_lidar[0, 3], g)
    ground = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    b = np.arange(0.0, 0.6, 0.05)
    bx, by = np.meshgrid(4.0 + b, -0.3 + b)
    box = np.stack([bx.ravel(), by.ravel(), np.full(bx.size, 0.8)], axis=1)
    points = np.vstack(
        [ground[~((gx.ravel() > 3.9) & (gx.ravel() < 4.7) & (np.abs(gy.ravel()) < 0.4))], box]
    )
    homogeneous = np.hstack([points, np.ones((len(points), 1))])
    return np.ascontiguousarray(
        (np.linalg.inv(T_map_lidar) @ homogeneous.T).T[:, :3], dtype=np.float32
    )


def label_image() -> np.ndarray:
    labels = np.full((H, W), GRASS, np.uint8)
    labels[: H // 2] = SKY
    return labels


DRIVE = [(100.0 + 0.25 * k, lidar_pose(0.5 * k, 0.05 * k)) for k in range(4)]


# --- ROS plumbing ----------------------------------------------------------------------------------
def wait_for(condition, what: str, node: NodeProcess | None = None, timeout: float = TIMEOUT):
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if node is not None and not node.alive():
            pytest.fail(f"the node exited while waiting for {what}:\n{node.log()[-4000:]}")
        if time.monotonic() > deadline:
            stats = getattr(getattr(node, "listener", None), "stats", None)
            pytest.fail(
                f"timed out after {timeout} s waiting for {what}"
                + (f"\nnode log:\n{node.log()[-4000:]}\nlast ~stats: {stats}" if node else "")
            )
        time.sleep(0.01)


class Listener:
    """The node's ~cost_map and ~stats, as received."""

    def __init__(self, node: NodeProcess) -> None:
        self.maps: list = []
        self.stats: dict = {}
        self._lock = threading.Lock()
        node.listener = self  # so that a failing wait can show the node's last counters
        self.subscribers = [
            rospy.Subscriber(node.topic("cost_map"), OccupancyGrid, self.maps.append),
            rospy.Subscriber(node.topic("stats"), String, self._on_stats),
        ]

    def _on_stats(self, message) -> None:
        with self._lock:
            self.stats = json.loads(message.data)

    def count(self, name: str) -> int:
        with self._lock:
            return int(self.stats.get(name, 0))

    def map_at(self, stamp: float):
        return next((m for m in reversed(self.maps) if rm.header_stamp(m) == stamp), None)

    def close(self) -> None:
        for subscriber in self.subscribers:
            subscriber.unregister()


def publishers(names_types: dict) -> dict:
    return {
        name: rospy.Publisher(topic, kind, queue_size=20)
        for name, (topic, kind) in names_types.items()
    }


def wait_connected(pubs: dict, node: NodeProcess) -> None:
    for name, publisher in pubs.items():
        wait_for(
            lambda publisher=publisher: publisher.get_num_connections() > 0,
            f"the node to subscribe to {name}",
            node,
        )


def offline_pipeline():
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.config.settings import load_pipeline_config

    return Pipeline(load_pipeline_config(None, PIPELINE_SETTINGS, use_environment=False))


def assert_same_map(received, result) -> None:
    expected = rm.grid_to_occupancy_grid(F, result.grid, "fused_cost", "map", result.stamp)
    assert (received.info.width, received.info.height) == (
        expected.info.width,
        expected.info.height,
    )
    assert np.float32(received.info.resolution) == np.float32(
        expected.info.resolution
    )  # float32 on the wire
    assert received.info.origin.position == expected.info.origin.position
    got, want = np.asarray(received.data, np.int8), np.asarray(expected.data, np.int8)
    differ = np.flatnonzero(got != want)
    assert differ.size == 0, (
        f"{differ.size} of {got.size} cells differ, e.g. cell {differ[:5]}: {got[differ[:5]]} != {want[differ[:5]]}"
    )
    assert np.count_nonzero(want != rm.UNKNOWN) > 100, (
        "the map is nearly empty: the test would prove little"
    )


# --- the tests -----------------------------------------------------------------------------------
def test_replay_node_publishes_the_offline_pipeline_map_for_every_frame(master):
    node = NodeProcess(
        master,
        "hybridtrav_replay",
        {
            "mode": "replay",
            "lidar_frame": "lidar",
            "transform_timeout": 5.0,
            "config_overrides": PIPELINE_SETTINGS,
        },
        pythonpath=PYTHONPATH,
    )
    listener = Listener(node)
    pubs = publishers(
        {
            "tf": ("/tf", TFMessage),
            "cloud": ("/points", PointCloud2),
            "image": ("/camera/image_raw", Image),
            "info": ("/camera/camera_info", CameraInfo),
            "labels": ("/camera/labels", Image),
        }
    )
    static = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
    try:
        wait_connected(pubs, node)
        static.publish(
            rm.transforms_to_tf_message(
                F, [StampedTransform("lidar", "camera", 0.0, np.linalg.inv(T_CAMERA_LIDAR))]
            )
        )
        pipeline, rgb = offline_pipeline(), np.full((H, W, 3), 90, np.uint8)
        for k, (stamp, pose) in enumerate(DRIVE):
            tf = rm.transforms_to_tf_message(F, [StampedTransform("map", "lidar", stamp, pose)])
            cloud = rm.points_to_pointcloud2(F, scene_points(pose), "lidar", stamp)
            pubs["tf"].publish(tf)
            pubs["info"].publish(rm.camera_info_message(F, K, np.zeros(5), W, H, "camera", stamp))
            wait_for(  # topics are separate connections: the image could overtake its camera_info
                lambda k=k: listener.count("camera_infos_received") > k, f"camera_info {k}", node
            )
            pubs["labels"].publish(rm.numpy_to_image(F, label_image(), "mono8", "camera", stamp))
            pubs["image"].publish(rm.numpy_to_image(F, rgb, "rgb8", "camera", stamp))
            wait_for(
                lambda k=k: listener.count("images_segmented") > k,
                f"image {k} to be segmented",
                node,
            )
            pubs["cloud"].publish(cloud)
            received = wait_for(
                lambda stamp=stamp: listener.map_at(stamp), f"the cost map of frame {k}", node
            )
            frame = Frame(
                T_map_lidar=rm.transform_to_matrix(tf.transforms[0].transform),
                stamp=stamp,
                points=rm.pointcloud2_to_points(cloud).xyz,
                image=rgb,
                labels=label_image(),
                camera=CameraCalibration(K, np.zeros(5), W, H, T_CAMERA_LIDAR),
                index=k,
            )
            result = pipeline.process(frame)
            assert_same_map(received, result)
        # the comparison covered both halves of the fusion: grass cells from the label images and the box
        assert np.count_nonzero(np.isfinite(result.grid["semantic_cost"])) > 100
        assert np.count_nonzero(np.asarray(received.data, np.int8) == rm.LETHAL) > 10
        assert listener.count("clouds_mapped") == len(DRIVE) and listener.count("stale_clouds") == 0
    finally:
        listener.close()
        assert node.interrupt() == 0, node.log()[-4000:]
