"""The simulated drive: poses on the terrain at 10 Hz, mount extrinsics, odometry and its covariance."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.sim import (
    World,
    drive_poses,
    flat_terrain,
    generate_world,
    mount,
    simulate_odometry,
)
from hybridtrav.sim.drive import body_pose, stamps
from hybridtrav.sim.geometry import euler_from_rotation, invert
from hybridtrav.sim.terrain import Terrain


def test_drive_moves_at_speed_on_the_true_surface():
    world = generate_world(1, size=60.0)
    poses = drive_poses(world, 40, speed=2.0)
    steps = np.linalg.norm(np.diff(poses[:, :2, 3], axis=0), axis=1)
    np.testing.assert_allclose(steps, 0.2, rtol=0.05)  # 2 m/s at 10 Hz
    ground = world.height(poses[:, 0, 3], poses[:, 1, 3])
    # The body sits at the mean height of its four wheel contacts: near the ground under its centre.
    assert np.abs(poses[:, 2, 3] - ground).max() < 0.2
    np.testing.assert_allclose(np.diff(stamps(40)), 0.1, atol=1e-6)  # float64 seconds near 1.7e9


def test_body_attitude_follows_a_tilted_plane():
    xs = np.arange(101) * 0.1 - 5
    gx, _gy = np.meshgrid(xs, xs)
    slope = np.tan(np.radians(10.0))
    t = Terrain(slope * gx, np.full(gx.shape, 3, np.uint8), (-5.0, -5.0), 0.1)
    world = World(t)
    pose = body_pose(world, 0.0, 0.0, 0.0)
    assert pose[2, 3] == pytest.approx(0.0, abs=1e-6)  # on a plane: the height under the centre
    roll, pitch, yaw = euler_from_rotation(pose[:3, :3])
    assert pitch == pytest.approx(-np.radians(10.0), abs=1e-6)  # nose up climbing +x
    assert roll == pytest.approx(0.0, abs=1e-9)
    roll, pitch, yaw = euler_from_rotation(body_pose(world, 0.0, 0.0, np.pi / 2)[:3, :3])
    assert roll == pytest.approx(
        -np.radians(10.0), abs=1e-3
    )  # facing +y: the left (-x) side is lower
    assert yaw == pytest.approx(np.pi / 2)


def test_mount_puts_the_camera_ahead_looking_forward_and_down():
    cam = mount.t_body_camera()
    optical_axis = cam[:3, 2]
    assert optical_axis[0] > 0.99 and optical_axis[2] < 0  # forward, slightly down
    assert cam[:3, 0] @ np.array([0, -1, 0]) > 0.99  # image right = robot right
    lidar = mount.t_body_lidar()
    assert lidar[2, 3] > cam[2, 3]  # LIDAR on top
    np.testing.assert_allclose(invert(lidar) @ cam, mount.t_lidar_camera(), atol=1e-12)


def test_drive_refuses_more_frames_than_path():
    world = World(flat_terrain(30.0, 0.1))
    with pytest.raises(ValueError):
        drive_poses(world, 0)
    small = generate_world(0, size=30.0)
    with pytest.raises(ValueError, match="path"):
        drive_poses(small, 10_000)


def _error(odom: np.ndarray, true: np.ndarray) -> np.ndarray:
    a = np.array([*odom[:3, 3], *euler_from_rotation(odom[:3, :3])])
    b = np.array([*true[:3, 3], *euler_from_rotation(true[:3, :3])])
    e = a - b
    e[3:] = (e[3:] + np.pi) % (2 * np.pi) - np.pi
    return e


def test_odometry_drifts_and_its_covariance_is_consistent():
    world = generate_world(1, size=60.0)
    true = drive_poses(world, 60)
    odom, cov = simulate_odometry(true, np.random.default_rng(0))
    np.testing.assert_array_equal(odom[0], true[0])
    assert np.all(cov[0] == 0)
    np.testing.assert_allclose(cov, np.transpose(cov, (0, 2, 1)), atol=1e-15)
    assert np.all(np.linalg.eigvalsh(cov[1:]) > 0)
    assert np.all(np.diff(np.trace(cov, axis1=1, axis2=2)) > 0)
    # Normalised estimation error squared over many runs: mean ~ 6 (six degrees of freedom).
    nees = []
    for seed in range(150):
        o, c = simulate_odometry(true, np.random.default_rng(seed))
        e = _error(o[-1], true[-1])
        nees.append(e @ np.linalg.solve(c[-1], e))
    assert 5.0 < np.mean(nees) < 7.0
    drift = np.linalg.norm(
        simulate_odometry(true, np.random.default_rng(3))[0][-1, :2, 3] - true[-1, :2, 3]
    )
    assert drift > 1e-3
