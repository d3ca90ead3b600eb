"""The ROS 1 node in live mode (generation on the timer), pose from Odometry with covariance: a cloud before
any pose is waited for and then skipped, an out-of-order cloud is dropped, an image whose camera_info has
another size is skipped, all counted in `~stats`; the map stamped with the last cloud equals the offline
result; SIGINT stops the node cleanly. The set-up and helpers are those of test_node.py.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rospy", reason="ROS 1 is not installed (apt-get install python3-rospy; `make test` does)")
from test_node import (  # noqa: E402 (skipped above without ROS)
    DRIVE,
    PIPELINE_SETTINGS,
    PYTHONPATH,
    H,
    K,
    W,
    F,
    Listener,
    NodeProcess,
    StampedTransform,
    assert_same_map,
    offline_pipeline,
    publishers,
    rm,
    scene_points,
    wait_connected,
    wait_for,
)

from hybridtrav.pipeline.frame import Frame  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import CameraInfo, Image, PointCloud2  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning")


def test_live_node_with_odometry_drops_bad_inputs_counts_them_and_stops_on_sigint(master):
    T_body_lidar = np.eye(4)
    T_body_lidar[2, 3] = 1.0
    node = NodeProcess(
        master,
        "hybridtrav_live",
        {
            "mode": "live",
            "pose_source": "odometry",
            "pose_topic": "/odom",
            "lidar_frame": "lidar",
            "T_body_lidar": T_body_lidar.reshape(-1).tolist(),
            "transform_timeout": 1.0,
            "stats_period": 0.1,
            "generation_period": 0.05,
            "config_overrides": PIPELINE_SETTINGS,
        },
        pythonpath=PYTHONPATH,
        via_cli=True,
    )  # started as `hybridtrav ros-node`
    listener = Listener(node)
    pubs = publishers(
        {
            "odom": ("/odom", Odometry),
            "cloud": ("/points", PointCloud2),
            "image": ("/camera/image_raw", Image),
            "info": ("/camera/camera_info", CameraInfo),
            "labels": ("/camera/labels", Image),
        }
    )
    covariance = np.diag([0.01, 0.01, 0.0025, 0.0004, 0.0004, 0.0009])
    try:
        wait_connected(pubs, node)
        (t0, _), (t1, pose1), (t2, pose2) = DRIVE[0], DRIVE[1], DRIVE[2]
        pubs["cloud"].publish(
            rm.points_to_pointcloud2(F, scene_points(pose1), "lidar", t0)
        )  # no pose yet
        wait_for(
            lambda: listener.count("clouds_without_pose") == 1,
            "the unposed cloud to be skipped",
            node,
        )
        frames = []
        for stamp, pose in ((t1, pose1), (t2, pose2)):
            T_map_body = pose @ np.linalg.inv(T_body_lidar)
            odometry = rm.odometry_message(
                F, StampedTransform("map", "base_link", stamp, T_map_body), covariance
            )
            pubs["odom"].publish(odometry)
            cloud = rm.points_to_pointcloud2(F, scene_points(pose), "lidar", stamp)
            pubs["cloud"].publish(cloud)
            received_pose, received_covariance = rm.pose_message_to_transform(odometry)
            frames.append(
                Frame(
                    T_map_lidar=received_pose.matrix @ T_body_lidar,
                    stamp=stamp,
                    points=rm.pointcloud2_to_points(cloud).xyz,
                    pose_covariance=rm.propagate_pose_covariance(
                        received_covariance, received_pose.matrix, T_body_lidar
                    ),
                )
            )
            wait_for(
                lambda: listener.count("clouds_received") == len(frames) + 1,
                f"cloud at {stamp}",
                node,
            )
        pubs["cloud"].publish(
            rm.points_to_pointcloud2(F, scene_points(pose1), "lidar", (t1 + t2) / 2)
        )  # out of order
        wait_for(
            lambda: listener.count("stale_clouds") == 1,
            "the out-of-order cloud to be dropped",
            node,
        )
        pubs["info"].publish(rm.camera_info_message(F, K, np.zeros(5), W, H, "camera", t2))
        wait_for(lambda: listener.count("camera_infos_received") == 1, "the camera_info", node)
        small = np.zeros((H // 2, W // 2), np.uint8)
        pubs["labels"].publish(rm.numpy_to_image(F, small, "mono8", "camera", t2))
        pubs["image"].publish(
            rm.numpy_to_image(F, np.zeros((H // 2, W // 2, 3), np.uint8), "rgb8", "camera", t2)
        )
        wait_for(
            lambda: listener.count("camera_info_mismatch") == 1,
            "the mismatched image to be skipped",
            node,
        )
        received = wait_for(
            lambda: listener.map_at(t2), "a cost map stamped with the last cloud", node
        )
        pipeline = offline_pipeline()
        results = [pipeline.process(frame) for frame in frames]
        assert_same_map(received, results[-1])
    finally:
        listener.close()
        code = node.interrupt()
    log = node.log()
    assert code == 0, f"the node did not stop cleanly on SIGINT (exit code {code}):\n{log[-4000:]}"
    assert "node stopped" in log and "Traceback" not in log, log[-4000:]
