"""The one place that converts ROS messages to and from numpy, for bags and live nodes alike.

Nothing here imports a ROS client library: reading works on any message object with the usual
attributes (rosbags dataclasses, rospy, rclpy), and writing goes through a `MessageFactory`
(`RosbagsFactory` for bags; a ROS node passes one that builds its client library's messages). The
implementations live in small modules by topic (ros_common, ros_pointcloud, ros_image,
ros_geometry, ros_maps); import them from here.

- stamps and headers: `stamp_to_seconds`, `header_stamp`, `make_header`, `MessageFactory`,
  `RosbagsFactory`
- sensors: `pointcloud2_to_points` / `points_to_pointcloud2`, `image_to_numpy`, `image_to_rgb` /
  `numpy_to_image`, `compressed_image_to_rgb` / `rgb_to_compressed_image`,
  `camera_info_to_intrinsics`,
  `camera_info_to_calibration`, `camera_info_message`
- poses: `transform_to_matrix`, `pose_to_matrix`, `matrix_to_transform`, `matrix_to_pose`,
  `tf_message_to_transforms` / `transforms_to_tf_message`, `pose_message_to_transform` (Odometry,
  PoseWithCovarianceStamped -> 4x4 + 6x6), `odometry_message`, `propagate_pose_covariance`
- maps: `cost_to_occupancy` / `occupancy_to_cost`, `grid_to_occupancy_grid` /
  `occupancy_grid_to_grid`,
  `grid_to_grid_map_message` / `grid_map_message_to_grid`
"""

from __future__ import annotations

from hybridtrav.io.ros_common import (
    MessageFactory,
    RosbagsFactory,
    header_stamp,
    make_header,
    normalize_msgtype,
    seconds_to_sec_nanosec,
    stamp_to_seconds,
)
from hybridtrav.io.ros_geometry import (
    StampedTransform,
    covariance_to_matrix,
    matrix_to_pose,
    matrix_to_transform,
    odometry_message,
    pose_message_to_transform,
    pose_to_matrix,
    pose_with_covariance_to_matrix,
    propagate_pose_covariance,
    quaternion_to_rotation,
    rotation_to_quaternion,
    tf_message_to_transforms,
    transform_to_matrix,
    transforms_to_tf_message,
)
from hybridtrav.io.ros_image import (
    IMAGE_ENCODINGS,
    CameraIntrinsics,
    camera_info_message,
    camera_info_to_calibration,
    camera_info_to_intrinsics,
    compressed_image_to_rgb,
    image_to_numpy,
    image_to_rgb,
    numpy_to_image,
    rgb_to_compressed_image,
)
from hybridtrav.io.ros_maps import (
    FREE,
    LETHAL,
    UNKNOWN,
    cost_to_occupancy,
    grid_map_message_to_grid,
    grid_to_grid_map_message,
    grid_to_occupancy_grid,
    occupancy_grid_to_grid,
    occupancy_to_cost,
)
from hybridtrav.io.ros_pointcloud import (
    PointCloud,
    pointcloud2_to_points,
    pointcloud2_to_structured,
    points_to_pointcloud2,
)

__all__ = [
    "FREE",
    "IMAGE_ENCODINGS",
    "LETHAL",
    "UNKNOWN",
    "CameraIntrinsics",
    "MessageFactory",
    "PointCloud",
    "RosbagsFactory",
    "StampedTransform",
    "camera_info_message",
    "camera_info_to_calibration",
    "camera_info_to_intrinsics",
    "compressed_image_to_rgb",
    "cost_to_occupancy",
    "covariance_to_matrix",
    "grid_map_message_to_grid",
    "grid_to_grid_map_message",
    "grid_to_occupancy_grid",
    "header_stamp",
    "image_to_numpy",
    "image_to_rgb",
    "make_header",
    "matrix_to_pose",
    "matrix_to_transform",
    "normalize_msgtype",
    "numpy_to_image",
    "occupancy_grid_to_grid",
    "occupancy_to_cost",
    "odometry_message",
    "pointcloud2_to_points",
    "pointcloud2_to_structured",
    "points_to_pointcloud2",
    "pose_message_to_transform",
    "pose_to_matrix",
    "pose_with_covariance_to_matrix",
    "propagate_pose_covariance",
    "quaternion_to_rotation",
    "rgb_to_compressed_image",
    "rotation_to_quaternion",
    "seconds_to_sec_nanosec",
    "stamp_to_seconds",
    "tf_message_to_transforms",
    "transform_to_matrix",
    "transforms_to_tf_message",
]
