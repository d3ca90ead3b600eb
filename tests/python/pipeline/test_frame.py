"""Frame and CameraCalibration: valid frames pass through, bad fields are refused by name."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.pipeline.frame import CameraCalibration, Frame

K = np.array([[500.0, 0.0, 32.0], [0.0, 500.0, 24.0], [0.0, 0.0, 1.0]])


def camera(width=64, height=48) -> CameraCalibration:
    return CameraCalibration(
        K=K, distortion=np.zeros(5), width=width, height=height, T_camera_lidar=np.eye(4)
    )


def test_a_full_frame_is_kept_as_given():
    points = np.ones((4, 3), np.float32)
    image = np.zeros((48, 64, 3), np.uint8)
    frame = Frame(
        T_map_lidar=np.eye(4, dtype=np.float32),
        stamp=3,
        points=points,
        image=image,
        pose_covariance=np.eye(6) * 0.01,
        camera=camera(),
        labels=np.zeros((48, 64), np.uint8),
        index=7,
    )
    assert frame.T_map_lidar.dtype == np.float64 and frame.stamp == 3.0 and frame.index == 7
    assert frame.points is points  # already float32 C-contiguous: no copy


def test_pose_only_frame_is_allowed():
    assert Frame(T_map_lidar=np.eye(4), stamp=0.0).points is None


@pytest.mark.parametrize(
    "changes, error, message",
    [
        (dict(points=np.ones((4, 3))), TypeError, "Frame.points must be a float32"),
        (dict(points=np.ones((4, 2), np.float32)), ValueError, r"shape \(N, 3\)"),
        (dict(image=np.zeros((48, 64, 3), np.float32)), TypeError, "Frame.image must be a uint8"),
        (dict(image=np.zeros((48, 64), np.uint8)), ValueError, r"\(H, W, 3\)"),
        (dict(T_map_lidar=np.diag([2.0, 1, 1, 1])), ValueError, "rigid"),
        (dict(T_map_lidar=np.eye(3)), ValueError, "4x4"),
        (dict(stamp=float("nan")), ValueError, "stamp"),
        (dict(pose_covariance=-np.eye(6)), ValueError, "positive semi-definite"),
        (dict(pose_covariance=np.eye(3)), ValueError, "6x6"),
        (
            dict(image=np.zeros((40, 64, 3), np.uint8), camera=camera()),
            ValueError,
            "64x40 but the camera",
        ),
        (dict(labels=np.zeros((48, 64), np.float32)), TypeError, "integer"),
        (
            dict(image=np.zeros((48, 64, 3), np.uint8), labels=np.zeros((4, 4), np.uint8)),
            ValueError,
            "labels",
        ),
    ],
)
def test_bad_fields_are_refused(changes, error, message):
    fields = dict(T_map_lidar=np.eye(4), stamp=1.0)
    fields.update(changes)
    with pytest.raises(error, match=message):
        Frame(**fields)


def test_bad_calibration_is_refused():
    with pytest.raises(ValueError, match="fx, fy > 0"):
        CameraCalibration(
            K=np.zeros((3, 3)) + np.diag([0, 0, 1.0]),
            distortion=np.zeros(5),
            width=4,
            height=3,
            T_camera_lidar=np.eye(4),
        )
    with pytest.raises(ValueError, match="5 finite numbers"):
        CameraCalibration(K=K, distortion=np.zeros(4), width=4, height=3, T_camera_lidar=np.eye(4))
    with pytest.raises(ValueError, match="width must be a positive integer"):
        CameraCalibration(K=K, distortion=np.zeros(5), width=0, height=3, T_camera_lidar=np.eye(4))
