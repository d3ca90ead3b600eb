"""The robot body's heading from the LIDAR pose: the goal "ahead" and the picture's arrow use it.

A source's LIDAR is not always mounted looking forward: on RELLIS-3D the camera looks along -x of the
Ouster frame, so the LIDAR's x axis points backwards. The forward direction, as a unit vector in the
LIDAR frame, comes from the source's ``T_body_lidar`` (body x) when it has one, else from the
camera's viewing direction (its optical z axis), else the LIDAR's x axis. The heading is that vector
in the map frame, projected onto the ground plane.
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

LIDAR_X = np.array([1.0, 0.0, 0.0])


def forward_in_lidar(T_body_lidar: Optional[np.ndarray] = None,
                     T_camera_lidar: Optional[np.ndarray] = None) -> np.ndarray:
    """Unit vector of the robot's forward direction in the LIDAR frame (see the module docstring)."""
    if T_body_lidar is not None:
        # body x in LIDAR coordinates: R_lidar_body[:, 0] = R_body_lidar[0, :]
        return np.asarray(T_body_lidar, dtype=np.float64)[0, :3].copy()
    if T_camera_lidar is not None:
        # the optical axis in LIDAR coordinates: R_lidar_camera[:, 2] = R_camera_lidar[2, :]
        return np.asarray(T_camera_lidar, dtype=np.float64)[2, :3].copy()
    return LIDAR_X.copy()


def heading_yaw(T_map_lidar: np.ndarray, forward: np.ndarray = LIDAR_X) -> float:
    """Yaw (rad, map frame) of ``forward`` (LIDAR frame) projected onto the map's ground plane;
    ValueError when it points (nearly) straight up or down, where no heading exists."""
    direction = np.asarray(T_map_lidar, dtype=np.float64)[:3, :3] @ np.asarray(forward, dtype=np.float64)
    if math.hypot(direction[0], direction[1]) < 1e-3 * max(np.linalg.norm(direction), 1e-12):
        raise ValueError(f"the forward direction {np.round(forward, 3).tolist()} points straight up or down in the "
                         "map frame: no ground heading")
    return float(math.atan2(direction[1], direction[0]))


def robot_pose_2d(T_map_lidar: np.ndarray, forward: np.ndarray = LIDAR_X,
                  T_body_lidar: Optional[np.ndarray] = None) -> tuple[float, float, float]:
    """(x, y, yaw) of the robot: the body origin (the LIDAR's when ``T_body_lidar`` is unknown) and
    the heading of ``forward``."""
    T_map_lidar = np.asarray(T_map_lidar, dtype=np.float64)
    position = T_map_lidar[:3, 3]
    if T_body_lidar is not None:
        position = (T_map_lidar @ np.linalg.inv(np.asarray(T_body_lidar, dtype=np.float64)))[:3, 3]
    return float(position[0]), float(position[1]), heading_yaw(T_map_lidar, forward)
