"""The randomised camera's geometry: its pose on the robot and a radial lens distortion.

A distorted camera's pixel (u, v) sees the ray through the *undistorted* normalised point
(x, y) with ``(x, y) * (1 + k1 r^2 + k2 r^4) = ((u - cx) / fx, (v - cy) / fy)``, r^2 = x^2 + y^2
(the Brown-Conrady radial model, as OpenCV's k1, k2). The inverse has no closed form; a
fixed-point iteration converges for the mild coefficients the randomiser draws (|k1| <= 0.25).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from hybridtrav.sim import mount
from hybridtrav.sim.camera_render import PinholeCamera
from hybridtrav.sim.randomize import CameraGeometry

__all__ = ["camera_mount", "distorted_rays", "distort"]


def camera_mount(geometry: CameraGeometry) -> tuple[np.ndarray, np.ndarray]:
    """(T_body_camera, T_lidar_camera) for the camera at ``geometry``'s pitch and height offset."""
    t_lidar_camera = mount.t_lidar_camera(geometry.pitch_deg)
    t_lidar_camera[2, 3] += geometry.height_offset_m  # LIDAR z is up, as body z
    return mount.t_body_lidar() @ t_lidar_camera, t_lidar_camera


def distort(x: np.ndarray, y: np.ndarray, k1: float, k2: float) -> tuple[np.ndarray, np.ndarray]:
    """Normalised undistorted (x, y) -> distorted (the forward model)."""
    r2 = x * x + y * y
    f = 1.0 + k1 * r2 + k2 * r2 * r2
    return x * f, y * f


def distorted_rays(camera: PinholeCamera, k1: float, k2: float) -> np.ndarray:
    """(height * width, 3) unit camera-frame rays of the distorted camera's pixels (read-only)."""
    if k1 == 0.0 and k2 == 0.0:
        return camera.pixel_rays()
    return _rays(camera, float(k1), float(k2))


@lru_cache(maxsize=4)
def _rays(camera: PinholeCamera, k1: float, k2: float) -> np.ndarray:
    u, v = np.meshgrid(
        np.arange(camera.width, dtype=np.float64), np.arange(camera.height, dtype=np.float64)
    )
    xd, yd = (u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy
    x, y = xd.copy(), yd.copy()
    for _ in range(50):
        r2 = x * x + y * y
        f = 1.0 + k1 * r2 + k2 * r2 * r2
        x, y = xd / f, yd / f
    d = np.stack([x, y, np.ones_like(x)], axis=-1).reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d.flags.writeable = False
    return d
