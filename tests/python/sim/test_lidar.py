"""Simulated LIDAR scans: beam patterns, heights on a flat plane, noise, dropout, obstacles, range."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.semantics import ontology
from hybridtrav.sim import Primitives, World, flat_terrain, lidar_scan, os1_64, vlp_32c
from hybridtrav.sim.geometry import rotation_from_euler, transform
from hybridtrav.sim.objects import BOX

GRASS = ontology.by_name("grass").raw_id


def _pose(z: float, roll=0.0, pitch=0.0, yaw=0.0) -> np.ndarray:
    return transform(rotation_from_euler(roll, pitch, yaw), (0.0, 0.0, z))


def test_beam_patterns_match_the_sensors():
    os1, vlp = os1_64(), vlp_32c()
    assert os1.beams == 64 and os1.columns == 2048 and len(os1.directions()) == 131072
    assert max(os1.elevations_deg) == pytest.approx(16.6) and min(
        os1.elevations_deg
    ) == pytest.approx(-16.6)
    np.testing.assert_allclose(np.diff(os1.elevations_deg), -33.2 / 63)
    assert vlp.beams == 32 and max(vlp.elevations_deg) == 15.0 and min(vlp.elevations_deg) == -25.0
    spacing = -np.diff(vlp.elevations_deg)
    assert (
        spacing.min() == pytest.approx(1 / 3, abs=0.01) and spacing.max() > 9
    )  # dense near the horizon
    d = os1.directions().reshape(2048, 64, 3)
    np.testing.assert_allclose(
        d[0, 0], [np.cos(np.radians(16.6)), 0, np.sin(np.radians(16.6))], atol=1e-12
    )
    assert d[512, 32, 1] < -0.99  # a quarter turn later the column looks to the right (-y)


def test_flat_plane_returns_have_its_height_within_the_noise():
    world = World(flat_terrain(300.0, 0.1, height=2.0))
    sigma = 0.02
    s = lidar_scan(world, os1_64(range_noise=sigma), _pose(3.0), np.random.default_rng(0))
    z_world = s.xyz[s.valid, 2] + 3.0
    assert s.valid.sum() > 60000  # the 32 downward beams out to 120 m
    # A point's height error is its range error times sin(elevation): |error| <= |range error|.
    assert abs(z_world.mean() - 2.0) < 1e-3
    assert np.abs(z_world - 2.0).max() < 5 * sigma
    assert 0.1 * sigma < z_world.std() < sigma
    assert set(np.unique(s.label[s.valid]).tolist()) == {GRASS}
    assert np.all(s.xyz[~s.valid] == 0) and np.all(s.label[~s.valid] == 0)
    upward = np.asarray(os1_64().elevations_deg) > 0
    assert not s.valid.reshape(2048, 64)[:, upward].any()


def test_noise_free_scan_is_exact_and_tilted_sensor_is_handled():
    world = World(flat_terrain(300.0, 0.1, height=-1.0))
    pose = _pose(0.5, roll=0.05, pitch=-0.1, yaw=0.7)
    s = lidar_scan(world, os1_64(range_noise=0.0), pose, np.random.default_rng(0))
    p_world = s.xyz[s.valid].astype(np.float64) @ pose[:3, :3].T + pose[:3, 3]
    np.testing.assert_allclose(p_world[:, 2], -1.0, atol=2e-4)
    # Each return lies along its beam: the elevation of a point in the sensor frame is its beam's.
    el = np.degrees(np.arcsin(s.xyz[:, 2] / np.maximum(np.linalg.norm(s.xyz, axis=1), 1e-9)))
    beam_el = np.tile(np.asarray(os1_64().elevations_deg), 2048)
    np.testing.assert_allclose(el[s.valid], beam_el[s.valid], atol=1e-3)


def test_dropout_and_max_range():
    world = World(flat_terrain(300.0, 0.1, height=0.0))
    full = lidar_scan(world, vlp_32c(range_noise=0.0), _pose(1.5), np.random.default_rng(1))
    dropped = lidar_scan(
        world, vlp_32c(range_noise=0.0, dropout=0.3), _pose(1.5), np.random.default_rng(1)
    )
    assert dropped.valid.sum() / full.valid.sum() == pytest.approx(0.7, abs=0.02)
    short = lidar_scan(
        world, vlp_32c(range_noise=0.0, max_range=10.0), _pose(1.5), np.random.default_rng(1)
    )
    assert short.range[short.valid].max() <= 10.0
    # Beams reach the plane at 1.5 / tan(-el); those farther than 10 m are gone.
    el = -np.asarray(vlp_32c().elevations_deg)
    reach = np.where(
        el > 0, 1.5 / np.tan(np.radians(np.maximum(el, 1e-9))) / np.cos(np.radians(el)), np.inf
    )
    expected = np.tile(reach <= 10.0, 1800)
    np.testing.assert_array_equal(short.valid, expected)


def test_rays_stop_at_obstacles():
    wall = (BOX, ontology.by_name("vehicle").raw_id, (6.0, 0.0, 1.0), (1.0, 3.0, 1.0), 0.0)
    world = World(flat_terrain(100.0, 0.1, height=0.0), Primitives.from_rows([wall]))
    s = lidar_scan(world, os1_64(range_noise=0.0), _pose(1.0), np.random.default_rng(0))
    cols = s.xyz.reshape(2048, 64, 3)
    labels = s.label.reshape(2048, 64)
    ahead = labels[0]  # column 0 looks along +x
    horizontal = np.argmin(np.abs(np.asarray(os1_64().elevations_deg)))
    assert ahead[horizontal] == ontology.by_name("vehicle").raw_id
    assert cols[0, horizontal, 0] == pytest.approx(5.0, abs=1e-3)  # the wall's near face at x = 5
    behind = labels[1024]
    assert ontology.by_name("vehicle").raw_id not in behind.tolist()


def test_same_seed_same_scan_and_bad_models_refused():
    world = World(flat_terrain(60.0, 0.1))
    a = lidar_scan(world, os1_64(), _pose(1.0), np.random.default_rng(7))
    b = lidar_scan(world, os1_64(), _pose(1.0), np.random.default_rng(7))
    np.testing.assert_array_equal(a.xyz, b.xyz)
    with pytest.raises(ValueError, match="min_range"):
        os1_64(min_range=200.0)
    with pytest.raises(ValueError, match="dropout"):
        os1_64(dropout=1.0)
    with pytest.raises(ValueError, match="4x4"):
        lidar_scan(world, os1_64(), np.eye(3), np.random.default_rng(0))
