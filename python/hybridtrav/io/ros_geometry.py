"""Poses and transforms: ROS geometry messages <-> 4x4 matrices, quaternions, 6x6 covariances.

Conventions: a transform message from `header.frame_id` (parent) to `child_frame_id` (child) is
returned as `T_parent_child`, which maps child-frame points into the parent frame (ROS's meaning
too). Odometry and PoseWithCovariance give the pose of the child in the parent frame, with a 6x6
covariance in ROS order (x, y, z, rotation about fixed x, y, z) — the same order hybridtrav uses.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from hybridtrav.io.ros_common import MessageFactory, header_stamp, make_header
from hybridtrav.pipeline.frame import check_covariance, check_rigid_transform


@dataclass(frozen=True)
class StampedTransform:
    """`matrix` = T_parent_child at `stamp` seconds (from a TF entry, Odometry or a pose)."""

    parent: str
    child: str
    stamp: float
    matrix: np.ndarray


def quaternion_to_rotation(x: float, y: float, z: float, w: float) -> np.ndarray:
    """3x3 rotation of a quaternion (x, y, z, w); normalised first, ValueError when (near) zero."""
    q = np.array([x, y, z, w], dtype=np.float64)
    norm = float(np.linalg.norm(q))
    if not np.isfinite(norm) or norm < 1e-9:
        raise ValueError(f"quaternion must be finite and non-zero, got {q.tolist()}")
    x, y, z, w = q / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rotation_to_quaternion(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w) with w >= 0 of a 3x3 rotation (numerically stable branches)."""
    m = np.asarray(rotation, dtype=np.float64)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [(m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s]
    quaternion = np.asarray(q) / np.linalg.norm(q)
    return -quaternion if quaternion[3] < 0 else quaternion


def _matrix(translation: Any, rotation: Any) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = quaternion_to_rotation(rotation.x, rotation.y, rotation.z, rotation.w)
    matrix[:3, 3] = [translation.x, translation.y, translation.z]
    if not np.isfinite(matrix).all():
        raise ValueError(f"transform has a non-finite translation: {matrix[:3, 3].tolist()}")
    return matrix


def transform_to_matrix(transform: Any) -> np.ndarray:
    """4x4 matrix of a geometry_msgs/Transform (`translation`, `rotation`)."""
    return _matrix(transform.translation, transform.rotation)


def pose_to_matrix(pose: Any) -> np.ndarray:
    """4x4 matrix of a geometry_msgs/Pose (`position`, `orientation`)."""
    return _matrix(pose.position, pose.orientation)


def _vector_quaternion(factory: MessageFactory, matrix: np.ndarray, kind: str) -> tuple[Any, Any]:
    matrix = check_rigid_transform(matrix, "transform")
    x, y, z = (float(v) for v in matrix[:3, 3])
    qx, qy, qz, qw = (float(v) for v in rotation_to_quaternion(matrix[:3, :3]))
    return (
        factory.make(f"geometry_msgs/msg/{kind}", x=x, y=y, z=z),
        factory.make("geometry_msgs/msg/Quaternion", x=qx, y=qy, z=qz, w=qw),
    )


def matrix_to_transform(factory: MessageFactory, matrix: np.ndarray) -> Any:
    """geometry_msgs/Transform of a 4x4 rigid matrix."""
    translation, rotation = _vector_quaternion(factory, matrix, "Vector3")
    return factory.make("geometry_msgs/msg/Transform", translation=translation, rotation=rotation)


def matrix_to_pose(factory: MessageFactory, matrix: np.ndarray) -> Any:
    """geometry_msgs/Pose of a 4x4 rigid matrix."""
    position, orientation = _vector_quaternion(factory, matrix, "Point")
    return factory.make("geometry_msgs/msg/Pose", position=position, orientation=orientation)


def covariance_to_matrix(covariance: Any) -> np.ndarray:
    """6x6 covariance from a ROS float64[36] row-major field (x, y, z, roll, pitch, yaw)."""
    values = np.asarray(covariance, dtype=np.float64).reshape(-1)
    if values.size != 36:
        raise ValueError(f"a pose covariance has 36 values, got {values.size}")
    return values.reshape(6, 6).copy()


def tf_message_to_transforms(message: Any) -> list[StampedTransform]:
    """Every entry of a tf2_msgs/TFMessage as a StampedTransform (T_parent_child at its stamp)."""
    return [
        StampedTransform(
            parent=entry.header.frame_id.lstrip("/"),
            child=entry.child_frame_id.lstrip("/"),
            stamp=header_stamp(entry),
            matrix=transform_to_matrix(entry.transform),
        )
        for entry in message.transforms
    ]


def transforms_to_tf_message(factory: MessageFactory, transforms: list[StampedTransform]) -> Any:
    """A tf2_msgs/TFMessage holding `transforms`."""
    entries = [
        factory.make(
            "geometry_msgs/msg/TransformStamped",
            header=make_header(factory, t.parent, t.stamp),
            child_frame_id=t.child,
            transform=matrix_to_transform(factory, t.matrix),
        )
        for t in transforms
    ]
    return factory.make("tf2_msgs/msg/TFMessage", transforms=entries)


def pose_with_covariance_to_matrix(pose_with_covariance: Any) -> tuple[np.ndarray, np.ndarray]:
    """(4x4 pose, 6x6 covariance) of a geometry_msgs/PoseWithCovariance (covariance checked)."""
    covariance = covariance_to_matrix(pose_with_covariance.covariance)
    return pose_to_matrix(pose_with_covariance.pose), check_covariance(
        covariance, "pose covariance"
    )


def pose_message_to_transform(message: Any) -> tuple[StampedTransform, np.ndarray]:
    """(T_parent_child, 6x6 covariance) of an Odometry or a PoseWithCovarianceStamped message.

    The child frame of a PoseWithCovarianceStamped is not named in the message; it is returned as
    '' and the caller names it (the robot's body frame).
    """
    matrix, covariance = pose_with_covariance_to_matrix(message.pose)
    transform = StampedTransform(
        parent=message.header.frame_id.lstrip("/"),
        child=getattr(message, "child_frame_id", "").lstrip("/"),
        stamp=header_stamp(message),
        matrix=matrix,
    )
    return transform, covariance


def odometry_message(
    factory: MessageFactory, transform: StampedTransform, covariance: np.ndarray | None = None
) -> Any:
    """A nav_msgs/Odometry with pose T_parent_child, covariance (zeros if None), zero twist."""
    cov = np.zeros((6, 6)) if covariance is None else check_covariance(covariance, "covariance")
    zero = factory.make("geometry_msgs/msg/Vector3", x=0.0, y=0.0, z=0.0)
    twist = factory.make("geometry_msgs/msg/Twist", linear=zero, angular=zero)
    return factory.make(
        "nav_msgs/msg/Odometry",
        header=make_header(factory, transform.parent, transform.stamp),
        child_frame_id=transform.child,
        pose=factory.make(
            "geometry_msgs/msg/PoseWithCovariance",
            pose=matrix_to_pose(factory, transform.matrix),
            covariance=cov.reshape(-1).copy(),
        ),
        twist=factory.make(
            "geometry_msgs/msg/TwistWithCovariance", twist=twist, covariance=np.zeros(36)
        ),
    )


def propagate_pose_covariance(
    covariance: np.ndarray, T_parent_body: np.ndarray, T_body_sensor: np.ndarray
) -> np.ndarray:
    """Covariance of the sensor pose T_parent_body @ T_body_sensor, given that of the body pose.

    Rotation errors are small rotations about the fixed parent axes (ROS's convention), so the
    sensor position error is dp - [R t]x dtheta, with R t the lever arm from body to sensor
    expressed in the parent frame; the rotation error is unchanged.
    """
    lever = T_parent_body[:3, :3] @ T_body_sensor[:3, 3]
    skew = np.array(
        [[0.0, -lever[2], lever[1]], [lever[2], 0.0, -lever[0]], [-lever[1], lever[0], 0.0]]
    )
    jacobian = np.eye(6)
    jacobian[:3, 3:] = -skew
    result = jacobian @ np.asarray(covariance, dtype=np.float64) @ jacobian.T
    return 0.5 * (result + result.T)
