"""RospyFactory: the client-free conversions write genpy messages that serialise and read back.

Each message goes through genpy's own serialise/deserialise (what rospy does on the wire), so a
field that genpy cannot pack (a numpy array where it wants bytes or a list) fails here.
"""

from __future__ import annotations

import io

import numpy as np
import pytest

pytest.importorskip("rospy", reason="ROS 1 is not installed (apt-get install python3-rospy)")

from hybridtrav.io import ros_messages as rm
from hybridtrav.io.ros_geometry import StampedTransform
from hybridtrav.ros.rospy_factory import RospyFactory

F = RospyFactory()


def wire(message):
    """`message` after a serialise / deserialise round trip."""
    buffer = io.BytesIO()
    message.serialize(buffer)
    copy = type(message)()
    copy.deserialize(buffer.getvalue())
    return copy


def test_pointcloud_image_camera_info_survive_the_wire():
    xyz = np.array([[1.5, -2.0, 0.25], [0.0, 3.0, -1.0]], np.float32)
    cloud = wire(rm.points_to_pointcloud2(F, xyz, "lidar", 12.5, intensity=np.array([1.0, 2.0])))
    np.testing.assert_array_equal(rm.pointcloud2_to_points(cloud).xyz, xyz)
    assert rm.header_stamp(cloud) == 12.5 and cloud.header.frame_id == "lidar"
    rgb = np.arange(4 * 5 * 3, dtype=np.uint8).reshape(4, 5, 3)
    np.testing.assert_array_equal(
        rm.image_to_rgb(wire(rm.numpy_to_image(F, rgb, "rgb8", "cam", 1.0))), rgb
    )
    K = np.array([[100.0, 0.0, 50.0], [0.0, 90.0, 40.0], [0.0, 0.0, 1.0]])
    info = wire(rm.camera_info_message(F, K, [0.1, -0.2, 0.0, 0.0, 0.01], 100, 80, "cam", 1.0))
    intrinsics = rm.camera_info_to_intrinsics(info)
    np.testing.assert_array_equal(intrinsics.K, K)
    np.testing.assert_array_equal(intrinsics.distortion, [0.1, -0.2, 0.0, 0.0, 0.01])
    assert (intrinsics.width, intrinsics.height, intrinsics.frame_id) == (100, 80, "cam")


def test_occupancy_grid_tf_and_odometry_survive_the_wire():
    from hybridtrav import GridMap

    grid = GridMap(length=(1.0, 0.5), resolution=0.25, center=(0.0, 0.0))
    grid.add_layer("cost")
    grid["cost"] = np.array([[np.nan, 0.0, 0.5, 1.0], [0.01, 0.99, 0.2, 0.0]], np.float32)
    message = wire(rm.grid_to_occupancy_grid(F, grid, "cost", "map", 3.0))
    assert list(message.data) == [-1, 0, 50, 100, 1, 99, 20, 0]
    back, frame, stamp = rm.occupancy_grid_to_grid(message)
    assert (frame, stamp, back.shape) == ("map", 3.0, (2, 4))
    pose = np.eye(4)
    pose[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]
    pose[:3, 3] = [1.0, 2.0, 0.5]
    (entry,) = rm.tf_message_to_transforms(
        wire(rm.transforms_to_tf_message(F, [StampedTransform("map", "lidar", 2.25, pose)]))
    )
    assert (entry.parent, entry.child, entry.stamp) == ("map", "lidar", 2.25)
    np.testing.assert_allclose(entry.matrix, pose, atol=1e-15)
    covariance = np.diag([0.1, 0.2, 0.3, 0.01, 0.02, 0.03])
    odometry = wire(
        rm.odometry_message(F, StampedTransform("odom", "base_link", 4.0, pose), covariance)
    )
    transform, received = rm.pose_message_to_transform(odometry)
    assert (transform.parent, transform.child) == ("odom", "base_link")
    np.testing.assert_array_equal(received, covariance)


def test_unknown_message_type_names_the_package():
    with pytest.raises(KeyError, match="no_such_msgs"):
        F.make("no_such_msgs/msg/Thing")
    assert F.time(3, 500).to_sec() == pytest.approx(3.0000005)
