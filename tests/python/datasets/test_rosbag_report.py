"""A bag's topic choice is reported (one line: which topics are read, given or chosen), and frames
without a cloud or an image are warned about when the bag is opened."""

from __future__ import annotations

import logging

import numpy as np
import pytest

pytest.importorskip("rosbags")

from hybridtrav.datasets.rosbag import RosbagSequence  # noqa: E402
from hybridtrav.io.sensor_bag import write_sensor_bag  # noqa: E402
from hybridtrav.pipeline.frame import CameraCalibration, Frame  # noqa: E402

CAMERA = CameraCalibration(K=np.array([[50.0, 0, 8], [0, 50.0, 6], [0, 0, 1]]), distortion=np.zeros(5), width=16,
                           height=12, T_camera_lidar=np.eye(4))


def frames(n: int, image_every: int) -> list[Frame]:
    rng = np.random.default_rng(3)
    out = []
    for i in range(n):
        pose = np.eye(4)
        pose[0, 3] = 0.5 * i
        image = i % image_every == 0
        out.append(Frame(T_map_lidar=pose, stamp=100.0 + 0.1 * i, index=i,
                         pose_covariance=np.diag([0.01, 0.01, 0.01, 0.001, 0.001, 0.001]),
                         points=rng.normal(size=(20, 3)).astype(np.float32),
                         image=rng.integers(0, 256, (12, 16, 3), dtype=np.uint8) if image else None,
                         camera=CAMERA if image else None))
    return out


def test_chosen_topics_are_reported(tmp_path, caplog):
    path = write_sensor_bag(tmp_path / "d.bag", frames(2, 1))
    with caplog.at_level(logging.INFO, logger="hybridtrav"):
        RosbagSequence(path)
    lines = [r.getMessage() for r in caplog.records if "reading" in r.getMessage()]
    assert lines == [f"{path}: reading --cloud-topic /os1_cloud_node/points (chosen), --image-topic "
                     "/pylon_camera_node/image_raw (chosen), --camera-info-topic /pylon_camera_node/camera_info "
                     "(chosen), --pose-topic /odometry (chosen)"]
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="hybridtrav"):
        RosbagSequence(path, cloud_topic="/os1_cloud_node/points", pose_topic="tf")
    assert "--cloud-topic /os1_cloud_node/points (given)" in caplog.text and "--pose-topic tf (given)" in caplog.text


def test_frames_without_images_are_warned(tmp_path, caplog):
    path = write_sensor_bag(tmp_path / "d.bag", frames(4, 2))
    RosbagSequence(path)
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert warnings == [f"{path}: 2 of 4 frames have no camera image (topic /pylon_camera_node/image_raw): "
                        "no new semantic evidence at those frames"]
