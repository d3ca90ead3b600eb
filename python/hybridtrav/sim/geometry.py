"""Small rigid-body helpers for the simulator: Euler angles, quaternions and 4x4 transforms.

Conventions (as everywhere in hybridtrav): ``T_a_b`` is a 4x4 float64 matrix mapping points in frame
``b`` into frame ``a``; Euler angles are (roll, pitch, yaw) about the fixed x, y, z axes applied in
that order, i.e. ``R = Rz(yaw) @ Ry(pitch) @ Rx(roll)``; quaternions are (w, x, y, z).
"""

from __future__ import annotations

import numpy as np


def rotation_from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Return the 3x3 rotation ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (angles in radians)."""
    cr, sr = np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    cy, sy = np.cos(yaw), np.sin(yaw)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def euler_from_rotation(rotation: np.ndarray) -> tuple[float, float, float]:
    """Return (roll, pitch, yaw) of a 3x3 rotation, the inverse of :func:`rotation_from_euler`."""
    r = np.asarray(rotation, dtype=np.float64)
    pitch = float(np.arcsin(np.clip(-r[2, 0], -1.0, 1.0)))
    roll = float(np.arctan2(r[2, 1], r[2, 2]))
    yaw = float(np.arctan2(r[1, 0], r[0, 0]))
    return roll, pitch, yaw


def transform(rotation: np.ndarray, translation) -> np.ndarray:
    """Build a 4x4 rigid transform from a 3x3 rotation and a 3-vector translation."""
    out = np.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = np.asarray(translation, dtype=np.float64).reshape(3)
    return out


def invert(t_a_b: np.ndarray) -> np.ndarray:
    """Invert a 4x4 rigid transform (``T_b_a`` from ``T_a_b``) without a general matrix inverse."""
    r = t_a_b[:3, :3]
    return transform(r.T, -r.T @ t_a_b[:3, 3])


def quaternion_from_rotation(rotation: np.ndarray) -> np.ndarray:
    """Return the unit quaternion (w, x, y, z), w >= 0, of a 3x3 rotation matrix."""
    r = np.asarray(rotation, dtype=np.float64)
    w = np.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2.0
    x = np.copysign(x, r[2, 1] - r[1, 2])
    y = np.copysign(y, r[0, 2] - r[2, 0])
    z = np.copysign(z, r[1, 0] - r[0, 1])
    q = np.array([w, x, y, z])
    return q / np.linalg.norm(q)


def rotation_from_quaternion(q) -> np.ndarray:
    """Return the 3x3 rotation of a quaternion (w, x, y, z); it is normalised first."""
    w, x, y, z = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def apply(t_a_b: np.ndarray, points_b: np.ndarray) -> np.ndarray:
    """Map (N, 3) points from frame b into frame a with the 4x4 transform ``T_a_b``."""
    pts = np.asarray(points_b, dtype=np.float64)
    return pts @ t_a_b[:3, :3].T + t_a_b[:3, 3]
