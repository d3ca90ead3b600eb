"""Fixed sensor extrinsics on the simulated robot body (Warthog-like: LIDAR on top, camera in front).

Frames: ``body`` origin at the centre of the wheel contact patch, x forward, y left, z up; ``lidar``
x forward, y left, z up; ``camera`` OpenCV optical. The camera sits 0.15 m ahead of and 0.18 m
below the LIDAR, looking forward and pitched down by ``CAMERA_PITCH_DEG``.
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.geometry import transform

LIDAR_HEIGHT_M = 1.05
CAMERA_PITCH_DEG = 5.0


def t_body_lidar() -> np.ndarray:
    """4x4 pose of the LIDAR in the body frame."""
    return transform(np.eye(3), (0.1, 0.0, LIDAR_HEIGHT_M))


def t_lidar_camera(pitch_deg: float = CAMERA_PITCH_DEG) -> np.ndarray:
    """4x4 pose of the camera in the LIDAR frame (the RELLIS-3D ``transforms.yaml`` quantity)."""
    p = np.radians(pitch_deg)
    z_cam = np.array([np.cos(p), 0.0, -np.sin(p)])  # optical axis: forward, tilted down
    x_cam = np.array([0.0, -1.0, 0.0])  # image right = robot right
    y_cam = np.cross(z_cam, x_cam)  # image down
    return transform(np.stack([x_cam, y_cam, z_cam], axis=1), (0.15, -0.04, -0.18))


def t_body_camera(pitch_deg: float = CAMERA_PITCH_DEG) -> np.ndarray:
    """4x4 pose of the camera in the body frame."""
    return t_body_lidar() @ t_lidar_camera(pitch_deg)
