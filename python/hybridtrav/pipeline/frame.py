"""One time step of sensor input, as every source (RELLIS-3D, simulator, rosbag) yields it.

A `Frame` is what `Pipeline.process` consumes: an optional LIDAR cloud, an optional RGB image with
its camera calibration, the pose of the LIDAR in the fixed `map` frame with an optional covariance,
and a stamp. The pose is given for the LIDAR itself (`T_map_lidar`), because that is what the
elevation mapper integrates with; sources that know the body pose compose it with their static
body -> lidar calibration once, at the source. Arrays are validated here so that a source bug shows
up where it is made, with a message naming the field, and not deep inside the C++ core.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

_RIGID_TOLERANCE = 1e-5


def check_rigid_transform(matrix: np.ndarray, name: str) -> np.ndarray:
    """Return `matrix` as 4x4 float64, or raise ValueError unless it is a finite rigid motion.

    Rigid means: last row (0, 0, 0, 1) and an orthonormal rotation block with determinant +1 (within
    1e-5). Used for every transform at an API boundary of the I/O layer.
    """
    array = np.asarray(matrix, dtype=np.float64)
    if array.shape != (4, 4):
        raise ValueError(f"{name} must be a 4x4 matrix, got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    rotation = array[:3, :3]
    if (
        not np.allclose(array[3], [0.0, 0.0, 0.0, 1.0], atol=_RIGID_TOLERANCE)
        or not np.allclose(rotation @ rotation.T, np.eye(3), atol=_RIGID_TOLERANCE)
        or np.linalg.det(rotation) < 0.0
    ):
        raise ValueError(
            f"{name} must be a rigid transform (rotation + translation), got {array.tolist()}"
        )
    return np.ascontiguousarray(array)


def check_covariance(matrix: np.ndarray, name: str) -> np.ndarray:
    """Return `matrix` as 6x6 float64, or raise ValueError unless finite, symmetric and PSD."""
    array = np.asarray(matrix, dtype=np.float64)
    if array.shape != (6, 6):
        raise ValueError(f"{name} must be 6x6, got shape {array.shape}")
    if not np.isfinite(array).all():
        raise ValueError(f"{name} must be finite")
    scale = max(float(np.abs(array).max()), 1e-12)
    if not np.allclose(array, array.T, atol=1e-9 * scale):
        raise ValueError(f"{name} must be symmetric")
    if np.linalg.eigvalsh(0.5 * (array + array.T)).min() < -1e-9 * scale:
        raise ValueError(f"{name} must be positive semi-definite")
    return np.ascontiguousarray(array)


@dataclass
class CameraCalibration:
    """Pinhole intrinsics with plumb-bob distortion, and the camera's place relative to the LIDAR.

    `K` is the 3x3 camera matrix in pixels, `distortion` the five OpenCV/ROS plumb-bob coefficients
    (k1, k2, p1, p2, k3), `width` x `height` the image size in pixels, and `T_camera_lidar` maps
    points in the LIDAR frame into the camera's optical frame (x right, y down, z forward).
    """

    K: np.ndarray
    distortion: np.ndarray
    width: int
    height: int
    T_camera_lidar: np.ndarray

    def __post_init__(self) -> None:
        K = np.asarray(self.K, dtype=np.float64)
        if K.shape != (3, 3) or not np.isfinite(K).all():
            raise ValueError(
                f"CameraCalibration.K must be a finite 3x3 matrix, got shape {K.shape}"
            )
        if K[0, 0] <= 0 or K[1, 1] <= 0 or not np.allclose(K[2], [0.0, 0.0, 1.0]):
            raise ValueError(
                f"CameraCalibration.K must have fx, fy > 0 and last row (0, 0, 1), got {K.tolist()}"
            )
        distortion = np.asarray(self.distortion, dtype=np.float64).reshape(-1)
        if distortion.shape != (5,) or not np.isfinite(distortion).all():
            raise ValueError(
                f"CameraCalibration.distortion must be 5 finite numbers, got {distortion.shape}"
            )
        for field in ("width", "height"):
            value = getattr(self, field)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value <= 0:
                raise ValueError(
                    f"CameraCalibration.{field} must be a positive integer, got {value!r}"
                )
            setattr(self, field, int(value))
        self.K = np.ascontiguousarray(K)
        self.distortion = np.ascontiguousarray(distortion)
        self.T_camera_lidar = check_rigid_transform(
            self.T_camera_lidar, "CameraCalibration.T_camera_lidar"
        )


@dataclass
class Frame:
    """One synchronised time step: cloud and/or image, the LIDAR pose in `map`, stamp and index.

    - `points`: (N, 3) float32 in the LIDAR frame, or None when this step has no cloud.
    - `image`: (H, W, 3) uint8 RGB, or None when this step has no image.
    - `T_map_lidar`: 4x4 pose of the LIDAR in the map frame (maps LIDAR points into `map`).
    - `pose_covariance`: optional 6x6 covariance of that pose in ROS order (x, y, z, roll, pitch,
      yaw; rotation errors about the fixed map axes), or None when the source has none.
    - `stamp`: seconds (the cloud's header stamp, or the image's when there is no cloud).
    - `camera`: the calibration belonging to `image`; its size must match the image.
    - `labels`: optional (H, W) integer ground-truth mask of raw RELLIS-3D ids (oracle segmenter).
    - `index`: position of the frame in its sequence.
    - `T_body_lidar`: optional 4x4 pose of the LIDAR on the robot body (x forward), the source's static
      calibration; without it the robot's heading is the camera's viewing direction
      (planning/heading.py).
    A frame with neither cloud nor image is allowed: it carries only a pose (a motion update).
    """

    T_map_lidar: np.ndarray
    stamp: float
    points: np.ndarray | None = None
    image: np.ndarray | None = None
    pose_covariance: np.ndarray | None = None
    camera: CameraCalibration | None = None
    labels: np.ndarray | None = None
    index: int = 0
    T_body_lidar: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.T_map_lidar = check_rigid_transform(self.T_map_lidar, "Frame.T_map_lidar")
        if self.T_body_lidar is not None:
            self.T_body_lidar = check_rigid_transform(self.T_body_lidar, "Frame.T_body_lidar")
        if not np.isfinite(self.stamp):
            raise ValueError(f"Frame.stamp must be finite seconds, got {self.stamp!r}")
        self.stamp = float(self.stamp)
        if self.points is not None:
            points = self.points
            if not isinstance(points, np.ndarray) or points.dtype != np.float32:
                raise TypeError(
                    f"Frame.points must be a float32 numpy array, got {_describe(points)}"
                )
            if points.ndim != 2 or points.shape[1] != 3:
                raise ValueError(f"Frame.points must have shape (N, 3), got {points.shape}")
            self.points = np.ascontiguousarray(points)
        if self.image is not None:
            image = self.image
            if not isinstance(image, np.ndarray) or image.dtype != np.uint8:
                raise TypeError(f"Frame.image must be a uint8 numpy array, got {_describe(image)}")
            if image.ndim != 3 or image.shape[2] != 3:
                raise ValueError(f"Frame.image must have shape (H, W, 3) RGB, got {image.shape}")
            self.image = np.ascontiguousarray(image)
        if self.pose_covariance is not None:
            self.pose_covariance = check_covariance(self.pose_covariance, "Frame.pose_covariance")
        if self.camera is not None and not isinstance(self.camera, CameraCalibration):
            raise TypeError(
                f"Frame.camera must be a CameraCalibration, got {type(self.camera).__name__}"
            )
        if self.camera is not None and self.image is not None:
            if self.image.shape[:2] != (self.camera.height, self.camera.width):
                raise ValueError(
                    f"Frame.image is {self.image.shape[1]}x{self.image.shape[0]} but the camera "
                    "calibration "
                    f"is for {self.camera.width}x{self.camera.height}"
                )
        if self.labels is not None:
            labels = self.labels
            if not isinstance(labels, np.ndarray) or not np.issubdtype(labels.dtype, np.integer):
                raise TypeError(
                    f"Frame.labels must be an integer numpy array, got {_describe(labels)}"
                )
            if labels.ndim != 2:
                raise ValueError(f"Frame.labels must have shape (H, W), got {labels.shape}")
            if self.image is not None and labels.shape != self.image.shape[:2]:
                raise ValueError(
                    f"Frame.labels has shape {labels.shape} but the image is {self.image.shape[:2]}"
                )
        if isinstance(self.index, bool) or not isinstance(self.index, (int, np.integer)):
            raise TypeError(f"Frame.index must be an integer, got {self.index!r}")
        self.index = int(self.index)


def _describe(value: object) -> str:
    if isinstance(value, np.ndarray):
        return f"an array of dtype {value.dtype}"
    return type(value).__name__
