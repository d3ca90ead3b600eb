"""The robot body's heading: from T_body_lidar, else the camera's viewing direction (real RELLIS-3D frame)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav.planning.heading import forward_in_lidar, heading_yaw, robot_pose_2d


def _yaw_matrix(yaw: float, t=(0.0, 0.0, 0.0)) -> np.ndarray:
    T = np.eye(4)
    T[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T[:3, 3] = t
    return T


def _angle(a: float, b: float) -> float:
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def test_body_heading_from_t_body_lidar_by_hand():
    # LIDAR mounted turned by 180 deg on the body, 0.5 m ahead of its origin; the LIDAR faces +y in the map
    T_body_lidar = _yaw_matrix(math.pi, (0.5, 0.0, 1.0))
    T_map_lidar = _yaw_matrix(math.pi / 2, (3.0, 4.0, 1.0))
    forward = forward_in_lidar(T_body_lidar=T_body_lidar)
    np.testing.assert_allclose(forward, [-1.0, 0.0, 0.0], atol=1e-12)
    x, y, yaw = robot_pose_2d(T_map_lidar, forward, T_body_lidar)
    assert _angle(yaw, -math.pi / 2) < 1e-9  # the body faces -y
    # the body origin lies 0.5 m behind the LIDAR along the body's heading: (3, 4.5)
    assert (x, y) == pytest.approx((3.0, 4.5), abs=1e-9)


def test_without_calibration_the_lidar_x_axis_is_used_and_straight_down_is_refused():
    assert robot_pose_2d(_yaw_matrix(0.3))[2] == pytest.approx(0.3)
    with pytest.raises(ValueError, match="straight up or down"):
        heading_yaw(np.eye(4), np.array([0.0, 0.0, -1.0]))


def test_real_rellis_frame_heading_follows_the_camera(rellis_sample_dir):
    """On RELLIS-3D the camera looks along -x of the Ouster frame. The heading used for the goal and
    the arrow must point where the camera looks: checked against the LIDAR points that project into
    the image (their mean ground direction), independently of the calibration's axes."""
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.pipeline.pipeline import Pipeline

    frame = Rellis3DSequence(rellis_sample_dir)[0]
    camera = frame.camera
    result = Pipeline(load_pipeline_config(overrides={"segmentation": {"kind": "oracle"}},
                                           use_environment=False)).process(frame)
    yaw = result.robot_pose()[2]
    assert _angle(yaw, math.pi) < math.radians(10)  # backwards along the Ouster's x axis

    points = frame.points.astype(np.float64)
    in_camera = (camera.T_camera_lidar[:3, :3] @ points.T).T + camera.T_camera_lidar[:3, 3]
    ahead = in_camera[:, 2] > 1.0
    pixels = (camera.K @ in_camera[ahead].T).T
    u, v = pixels[:, 0] / pixels[:, 2], pixels[:, 1] / pixels[:, 2]
    seen = (u >= 0) & (u < camera.width) & (v >= 0) & (v < camera.height)
    assert seen.sum() > 5000
    visible = points[ahead][seen]
    directions = visible[:, :2] / np.linalg.norm(visible[:, :2], axis=1, keepdims=True)
    mean = directions.mean(axis=0)
    seen_yaw = math.atan2(mean[1], mean[0])  # T_map_lidar is the identity for the single frame
    assert _angle(yaw, seen_yaw) < math.radians(5)
    # and the optical axis projected onto the ground, computed here by hand from the inverse pose
    optical_axis = np.linalg.inv(camera.T_camera_lidar)[:3, 2]
    assert _angle(yaw, math.atan2(optical_axis[1], optical_axis[0])) < math.radians(1)
