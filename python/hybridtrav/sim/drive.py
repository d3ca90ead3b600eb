"""A 10 Hz drive along the world's path: true body poses from the terrain, and noisy odometry.

The body follows the path centre with a gentle 0.4 m weave at ``speed`` m/s. Its height and
attitude come from the true surface under four wheel contact points (a plane through their mean
height with the front/rear and left/right differences as pitch and roll).

Odometry is dead reckoning of noisy body-frame increments. Per step, with travelled distance d and
heading change dyaw, the increment (forward, lateral, dz, droll, dpitch, dyaw) gets independent
Gaussian noise with sigmas ``OdometryNoise`` (linear in d and |dyaw|, plus a floor). The 6x6
covariance, order (x, y, z, roll, pitch, yaw), is propagated to first order:
``P <- F P F^T + G Q G^T``, F carrying heading uncertainty into x, y. It starts at zero at frame 0,
where the odometry frame coincides with the world frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybridtrav.sim.geometry import euler_from_rotation, rotation_from_euler, transform
from hybridtrav.sim.world import World

WHEEL_HALF_BASE, WHEEL_HALF_TRACK = 0.55, 0.45
START_STAMP = 1_700_000_000.0


@dataclass(frozen=True)
class OdometryNoise:
    """Per-step sigmas: fwd/lat/z per metre (m/m), roll/pitch/yaw per metre (rad/m), yaw per rad turned."""

    forward_per_m: float = 0.02
    lateral_per_m: float = 0.01
    z_per_m: float = 0.01
    tilt_per_m: float = 0.002
    yaw_per_m: float = 0.004
    yaw_per_rad: float = 0.03
    floor: float = 1e-4


def body_pose(world: World, x: float, y: float, yaw: float) -> np.ndarray:
    """4x4 T_world_body of a robot at (x, y) with heading yaw, resting on the true surface."""
    c, s = np.cos(yaw), np.sin(yaw)
    fx, fy = WHEEL_HALF_BASE * c, WHEEL_HALF_BASE * s
    lx, ly = -WHEEL_HALF_TRACK * s, WHEEL_HALF_TRACK * c
    px = np.array([x + fx + lx, x + fx - lx, x - fx + lx, x - fx - lx])
    py = np.array([y + fy + ly, y + fy - ly, y - fy + ly, y - fy - ly])
    fl, fr, rl, rr = world.height(px, py)
    pitch = -np.arctan(((fl + fr) - (rl + rr)) / 2 / (2 * WHEEL_HALF_BASE))
    roll = np.arctan(((fl + rl) - (fr + rr)) / 2 / (2 * WHEEL_HALF_TRACK))
    return transform(rotation_from_euler(roll, pitch, yaw), (x, y, (fl + fr + rl + rr) / 4))


def drive_poses(world: World, frames: int, speed: float = 2.0, rate_hz: float = 10.0) -> np.ndarray:
    """(frames, 4, 4) true T_world_body along the world's path from its drive start (s = 0)."""
    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    if not speed > 0 or not rate_hz > 0:
        raise ValueError(f"speed and rate_hz must be > 0, got {speed}, {rate_hz}")
    s = np.arange(frames) * speed / rate_hz
    s_end = world.path.s_range()[1] - 3.0
    if s[-1] > s_end:
        raise ValueError(
            f"{frames} frames at {speed} m/s need {s[-1]:.1f} m of path but only {s_end:.1f} m remain; "
            "use fewer frames or a larger world"
        )
    n = 0.4 * np.sin(2 * np.pi * s / 25.0)
    dn = 0.4 * 2 * np.pi / 25.0 * np.cos(2 * np.pi * s / 25.0)
    xy = world.path.point(s, n)
    yaw = world.path.heading(s) + np.arctan(dn)
    return np.stack([body_pose(world, float(x), float(y), float(a)) for (x, y), a in zip(xy, yaw)])


def _state(t: np.ndarray) -> np.ndarray:
    return np.array([*t[:3, 3], *euler_from_rotation(t[:3, :3])])


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def simulate_odometry(
    true_poses: np.ndarray, rng: np.random.Generator, noise: OdometryNoise = OdometryNoise()
):
    """Return (odometry T_world_body (K, 4, 4), covariance (K, 6, 6)) for true poses (K, 4, 4)."""
    k = len(true_poses)
    est = _state(true_poses[0])
    cov = np.zeros((6, 6))
    poses, covs = [true_poses[0].copy()], [cov.copy()]
    for i in range(1, k):
        a, b = _state(true_poses[i - 1]), _state(true_poses[i])
        ca, sa = np.cos(a[5]), np.sin(a[5])
        dxw, dyw = b[0] - a[0], b[1] - a[1]
        inc = np.array(
            [
                ca * dxw + sa * dyw,
                -sa * dxw + ca * dyw,
                b[2] - a[2],
                _wrap(b[3] - a[3]),
                _wrap(b[4] - a[4]),
                _wrap(b[5] - a[5]),
            ]
        )
        d = float(np.hypot(inc[0], inc[1]))
        sig = noise.floor + np.array(
            [
                noise.forward_per_m * d,
                noise.lateral_per_m * d,
                noise.z_per_m * d,
                noise.tilt_per_m * d,
                noise.tilt_per_m * d,
                noise.yaw_per_m * d + noise.yaw_per_rad * abs(inc[5]),
            ]
        )
        meas = inc + rng.standard_normal(6) * sig
        c, s = np.cos(est[5]), np.sin(est[5])
        f = np.eye(6)
        f[0, 5] = -s * meas[0] - c * meas[1]
        f[1, 5] = c * meas[0] - s * meas[1]
        g = np.eye(6)
        g[:2, :2] = [[c, -s], [s, c]]
        cov = f @ cov @ f.T + g @ np.diag(sig**2) @ g.T
        est = est + np.array([c * meas[0] - s * meas[1], s * meas[0] + c * meas[1], *meas[2:]])
        poses.append(transform(rotation_from_euler(est[3], est[4], est[5]), est[:3]))
        covs.append(cov.copy())
    return np.stack(poses), np.stack(covs)


def stamps(frames: int, rate_hz: float = 10.0, start: float = START_STAMP) -> np.ndarray:
    """Frame times in seconds (float64)."""
    return start + np.arange(frames) / rate_hz
