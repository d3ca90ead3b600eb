"""Transforms, poses, odometry and the TF buffer: hand-computed matrices and interpolation."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rosbags")

from hybridtrav.io import ros_messages as rm  # noqa: E402
from hybridtrav.io.ros_types import factory_for  # noqa: E402
from ros_roundtrip import roundtrip  # noqa: E402
from hybridtrav.io.transform_buffer import TransformBuffer, TransformError  # noqa: E402


def yaw_transform(yaw: float, translation=(0.0, 0.0, 0.0)) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    matrix[:3, 3] = translation
    return matrix


@pytest.fixture(params=[True, False], ids=["ros1", "ros2"])
def factory(request):
    return factory_for(request.param)


def test_quaternion_of_a_quarter_turn_about_z():
    np.testing.assert_allclose(
        rm.quaternion_to_rotation(0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)),
        [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
        atol=1e-15,
    )
    np.testing.assert_allclose(
        rm.rotation_to_quaternion(np.diag([1.0, -1.0, -1.0])), [1, 0, 0, 0], atol=1e-15
    )
    with pytest.raises(ValueError, match="non-zero"):
        rm.quaternion_to_rotation(0, 0, 0, 0)


def test_rotation_quaternion_roundtrip_on_random_rotations():
    rng = np.random.default_rng(1)
    for q in rng.normal(size=(50, 4)):
        rotation = rm.quaternion_to_rotation(*q)
        np.testing.assert_allclose(
            rm.quaternion_to_rotation(*rm.rotation_to_quaternion(rotation)), rotation, atol=1e-12
        )


def test_tf_message_roundtrip(factory):
    T = yaw_transform(0.3, (1.0, -2.0, 0.5))
    message = roundtrip(
        factory, rm.transforms_to_tf_message(factory, [rm.StampedTransform("map", "base", 4.5, T)])
    )
    (entry,) = rm.tf_message_to_transforms(message)
    assert (entry.parent, entry.child, entry.stamp) == ("map", "base", 4.5)
    np.testing.assert_allclose(entry.matrix, T, atol=1e-15)


def test_odometry_gives_pose_and_covariance_in_ros_order(factory):
    covariance = np.diag([0.1, 0.2, 0.3, 0.01, 0.02, 0.03])
    covariance[0, 5] = covariance[5, 0] = 0.001  # x-yaw correlation stays where ROS puts it
    T = yaw_transform(-1.0, (3.0, 4.0, 0.0))
    message = roundtrip(
        factory,
        rm.odometry_message(factory, rm.StampedTransform("odom", "base_link", 9.0, T), covariance),
    )
    transform, cov = rm.pose_message_to_transform(message)
    assert (transform.parent, transform.child, transform.stamp) == ("odom", "base_link", 9.0)
    np.testing.assert_allclose(transform.matrix, T, atol=1e-15)
    np.testing.assert_array_equal(cov, covariance)


def test_covariance_propagation_to_a_sensor_one_metre_ahead():
    # Yaw variance 0.01 rad^2: a sensor 1 m ahead along x gains y variance 0.01 m^2
    # and a y-yaw covariance of 0.01.
    covariance = np.zeros((6, 6))
    covariance[5, 5] = 0.01
    out = rm.propagate_pose_covariance(covariance, np.eye(4), yaw_transform(0.0, (1.0, 0.0, 0.0)))
    expected = np.zeros((6, 6))
    expected[1, 1] = expected[5, 5] = expected[1, 5] = expected[5, 1] = 0.01
    np.testing.assert_allclose(out, expected, atol=1e-18)


def test_buffer_chains_static_and_timed_edges():
    buffer = TransformBuffer(tolerance=0.05)
    buffer.add(
        rm.StampedTransform("base", "lidar", 0.0, yaw_transform(0.0, (0.5, 0.0, 1.0))), static=True
    )
    buffer.add(rm.StampedTransform("map", "base", 10.0, yaw_transform(0.0, (0.0, 0.0, 0.0))))
    buffer.add(rm.StampedTransform("map", "base", 11.0, yaw_transform(np.pi / 2, (2.0, 0.0, 0.0))))
    T = buffer.lookup("map", "lidar", 10.5)  # halfway: yaw pi/4, base at (1, 0, 0)
    np.testing.assert_allclose(
        T,
        yaw_transform(np.pi / 4, (1.0, 0.0, 0.0)) @ yaw_transform(0.0, (0.5, 0.0, 1.0)),
        atol=1e-12,
    )
    np.testing.assert_allclose(buffer.lookup("lidar", "map", 10.5), np.linalg.inv(T), atol=1e-12)
    np.testing.assert_allclose(
        buffer.lookup("map", "base", 11.04), yaw_transform(np.pi / 2, (2, 0, 0)), atol=1e-12
    )
    assert buffer.root_of("lidar") == "map" and buffer.frames == ["base", "lidar", "map"]
    with pytest.raises(TransformError, match="known from 10.000000 to 11.000000"):
        buffer.lookup("map", "lidar", 11.2)
    with pytest.raises(TransformError, match="unknown frame 'camera'"):
        buffer.lookup("map", "camera", 10.0)
    buffer.add(rm.StampedTransform("odom2", "other", 0.0, np.eye(4)), static=True)
    with pytest.raises(TransformError, match="not connected"):
        buffer.lookup("map", "other", 10.0)
    with pytest.raises(ValueError, match="already has parent 'base'"):
        buffer.add(rm.StampedTransform("map", "lidar", 0.0, np.eye(4)))
