"""The ROS 1 node end to end on the real RELLIS-3D sample frame (the set-up and helpers of test_node.py)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rospy", reason="ROS 1 is not installed (apt-get install python3-rospy; `make test` does)")
from test_node import (  # noqa: E402 (skipped above without ROS)
    PYTHONPATH,
    F,
    Listener,
    NodeProcess,
    StampedTransform,
    assert_same_map,
    lidar_pose,
    publishers,
    rm,
    wait_connected,
    wait_for,
)

from hybridtrav.pipeline.frame import CameraCalibration, Frame  # noqa: E402
from nav_msgs.msg import OccupancyGrid  # noqa: E402,F401
from sensor_msgs.msg import CameraInfo, Image, PointCloud2  # noqa: E402
from tf2_msgs.msg import TFMessage  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:notifyAll:DeprecationWarning")


def test_real_rellis_frame_through_the_node_equals_the_offline_pipeline(master, rellis_sample_dir):
    """The RELLIS-3D sample frame as a driver would publish it: the Ouster scan with NaN for
    no-returns, the camera's JPEG as a CompressedImage, its label image, the real intrinsics, and
    the camera extrinsic given as a parameter; replay mode, compared with Pipeline.process."""
    import cv2
    from hybridtrav.datasets.rellis3d import load_calibration, read_label_image, read_ouster_bin

    calibration = load_calibration(rellis_sample_dir)
    jpeg = next(rellis_sample_dir.glob("frame*.jpg"))
    labels = read_label_image(jpeg.with_suffix(".png"))
    scan = read_ouster_bin(rellis_sample_dir / "000104.bin")[:, :3].copy()
    scan[~scan.any(axis=1)] = np.nan  # no-return points, as the Ouster driver publishes them
    settings = {"segmentation": {"kind": "oracle"}}  # the default 640 x 400 mask: scaled camera
    node = NodeProcess(
        master,
        "hybridtrav_rellis",
        {
            "mode": "replay",
            "lidar_frame": "os1_lidar",
            "transform_timeout": 5.0,
            "image_topic": "/camera/image_raw/compressed",
            "image_compressed": True,
            "T_camera_lidar": calibration.T_camera_lidar.reshape(-1).tolist(),
            "config_overrides": settings,
        },
        pythonpath=PYTHONPATH,
    )
    listener = Listener(node)
    from sensor_msgs.msg import CompressedImage

    pubs = publishers(
        {
            "tf": ("/tf", TFMessage),
            "cloud": ("/points", PointCloud2),
            "image": ("/camera/image_raw/compressed", CompressedImage),
            "info": ("/camera/camera_info", CameraInfo),
            "labels": ("/camera/labels", Image),
        }
    )
    stamp, pose = 1581624663.25, lidar_pose(0.0, 0.0)
    try:
        wait_connected(pubs, node)
        width, height = calibration.width, calibration.height
        pubs["tf"].publish(
            rm.transforms_to_tf_message(F, [StampedTransform("map", "os1_lidar", stamp, pose)])
        )
        header = rm.make_header(F, "pylon_camera", stamp)
        compressed = F.make(
            "sensor_msgs/msg/CompressedImage", header=header, format="jpeg", data=jpeg.read_bytes()
        )
        pubs["info"].publish(
            rm.camera_info_message(
                F, calibration.K, np.zeros(5), width, height, "pylon_camera", stamp
            )
        )
        wait_for(lambda: listener.count("camera_infos_received") == 1, "the camera_info", node)
        pubs["labels"].publish(rm.numpy_to_image(F, labels, "mono8", "pylon_camera", stamp))
        pubs["image"].publish(compressed)
        wait_for(lambda: listener.count("images_segmented") == 1, "the RELLIS image", node)
        cloud = rm.points_to_pointcloud2(F, scan, "os1_lidar", stamp)
        stamp = rm.header_stamp(cloud)  # a Unix-time stamp as it reads back from secs/nsecs
        pubs["cloud"].publish(cloud)
        received = wait_for(lambda: listener.map_at(stamp), "the RELLIS cost map", node)
    finally:
        listener.close()
        assert node.interrupt() == 0, node.log()[-4000:]
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.pipeline.pipeline import Pipeline

    rgb = cv2.cvtColor(cv2.imread(str(jpeg)), cv2.COLOR_BGR2RGB)
    camera = CameraCalibration(
        calibration.K, np.zeros(5), width, height, calibration.T_camera_lidar
    )
    points = rm.pointcloud2_to_points(cloud).xyz
    assert len(points) == np.count_nonzero(np.isfinite(scan).all(axis=1))
    frame = Frame(
        T_map_lidar=pose, stamp=stamp, points=points, image=rgb, labels=labels, camera=camera
    )
    result = Pipeline(load_pipeline_config(None, settings, use_environment=False)).process(frame)
    assert_same_map(received, result)
    assert np.count_nonzero(np.isfinite(result.grid["semantic_cost"])) > 1000
