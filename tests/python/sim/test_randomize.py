"""Domain randomisation of the simulated camera: off is bit-identical, on is seeded, labels follow rays."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from hybridtrav.cli.app import app
from hybridtrav.sim import SimConfig, mount, simulate_sequence
from hybridtrav.sim import writer as W
from hybridtrav.sim.appearance import Appearance
from hybridtrav.sim.camera_render import PinholeCamera, render
from hybridtrav.sim.drive import drive_poses
from hybridtrav.sim.lens import camera_mount, distort, distorted_rays
from hybridtrav.sim.randomize import CameraGeometry, Photo, photometric, style_for
from hybridtrav.sim.world_gen import generate_world

BASE = dict(seed=1, frames=2, size=40.0, width=96, height=60, workers=1)


def _files(folder: Path, sub: str) -> dict[str, str]:
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted((folder / sub).glob("*"))
    }


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    out = {}
    for name, preset, seed in (("default", "default", 1), ("rand", "randomized", 1),
                               ("rand_again", "randomized", 1), ("rand2", "randomized", 2),
                               ("shift", "shift", 1)):  # fmt: skip
        folder = tmp_path_factory.mktemp(name)
        simulate_sequence(folder, SimConfig(**(BASE | {"seed": seed}), appearance=preset))
        out[name] = folder
    return out


def test_default_writes_exactly_what_the_plain_renderer_draws(runs):
    cfg = SimConfig(**BASE)
    world = generate_world(cfg.seed, cfg.size, cfg.resolution)
    body = drive_poses(world, cfg.frames, cfg.speed, cfg.rate_hz)
    camera = PinholeCamera.rellis().scaled(cfg.width, cfg.height)
    appearance = Appearance(np.random.default_rng([cfg.seed, 2]))
    view = render(world, camera, body[0] @ mount.t_body_camera(), appearance,
                  np.random.default_rng([cfg.seed, 3, 0]))  # fmt: skip
    jpg = sorted((runs["default"] / W.CAMERA_DIR).glob("*.jpg"))[0]
    assert jpg.read_bytes() == W.encode_image(view.rgb)
    meta = yaml.safe_load((runs["default"] / "sim_meta.yaml").read_text())
    assert "appearance" not in meta["config"] and meta["camera"]["distortion"] == "none"
    assert np.array_equal(np.array(meta["T_lidar_camera"]), mount.t_lidar_camera())


def test_randomized_is_seeded_reproducible_and_leaves_the_lidar_alone(runs):
    rand, again, other, default = runs["rand"], runs["rand_again"], runs["rand2"], runs["default"]
    for sub in (W.CAMERA_DIR, W.LABEL_DIR, W.OS1_DIR):
        assert _files(rand, sub) == _files(again, sub)
    assert _files(rand, W.CAMERA_DIR).keys() == _files(default, W.CAMERA_DIR).keys()
    assert set(_files(rand, W.CAMERA_DIR).values()).isdisjoint(_files(default, W.CAMERA_DIR).values())
    assert set(_files(rand, W.CAMERA_DIR).values()).isdisjoint(_files(other, W.CAMERA_DIR).values())
    assert _files(rand, W.OS1_DIR) == _files(default, W.OS1_DIR)  # scan noise has its own seed
    meta = yaml.safe_load((rand / "sim_meta.yaml").read_text())
    style = style_for("randomized", 1)
    assert meta["config"]["appearance"] == "randomized"
    assert meta["camera"]["distortion"]["k1"] == pytest.approx(style.camera.k1)
    assert np.allclose(meta["T_lidar_camera"], camera_mount(style.camera)[1])


def test_appearance_changes_never_change_a_label(runs):
    # The shift preset changes look and camera response, not the camera pose: labels identical.
    assert _files(runs["shift"], W.LABEL_DIR) == _files(runs["default"], W.LABEL_DIR)
    assert set(_files(runs["shift"], W.CAMERA_DIR).values()).isdisjoint(
        _files(runs["default"], W.CAMERA_DIR).values()
    )


def test_photometric_identity_exposure_blur_and_seed():
    rng = np.random.default_rng(0)
    image = rng.integers(0, 256, (20, 30, 3), dtype=np.uint8)
    assert np.array_equal(photometric(image, Photo(), np.random.default_rng(1)), image)
    half = photometric(np.full((4, 4, 3), 200, np.uint8), Photo(exposure=0.5), rng)
    assert np.all(half == 100)
    dot = np.zeros((9, 9, 3), np.uint8)
    dot[4, 4] = 255
    blurred = photometric(dot, Photo(blur_px=3.0, blur_angle_deg=0.0), rng)
    assert np.all(blurred[4, 3:6, 0] == 85) and blurred[3].max() == 0  # 255 / 3 along the row
    noisy = Photo(noise_sigma=5.0, jpeg_quality=60)
    a = photometric(image, noisy, np.random.default_rng(7))
    assert np.array_equal(a, photometric(image, noisy, np.random.default_rng(7)))
    assert not np.array_equal(a, photometric(image, noisy, np.random.default_rng(8)))


def test_distorted_rays_land_back_on_their_pixels():
    camera = PinholeCamera.rellis().scaled(64, 40)
    assert distorted_rays(camera, 0.0, 0.0) is camera.pixel_rays()
    rays = distorted_rays(camera, -0.2, 0.03).reshape(40, 64, 3)
    x, y = rays[..., 0] / rays[..., 2], rays[..., 1] / rays[..., 2]
    xd, yd = distort(x, y, -0.2, 0.03)
    u, v = np.meshgrid(np.arange(64), np.arange(40))
    assert np.allclose(xd * camera.fx + camera.cx, u, atol=1e-6)
    assert np.allclose(yd * camera.fy + camera.cy, v, atol=1e-6)
    assert not np.allclose(rays.reshape(-1, 3), camera.pixel_rays())


def test_default_camera_geometry_is_the_fixed_mount():
    t_body_camera, t_lidar_camera = camera_mount(CameraGeometry())
    assert np.array_equal(t_body_camera, mount.t_body_camera())
    assert np.array_equal(t_lidar_camera, mount.t_lidar_camera())
    raised, _ = camera_mount(CameraGeometry(height_offset_m=0.1))
    assert raised[2, 3] == pytest.approx(mount.t_body_camera()[2, 3] + 0.1)


def test_bad_presets_are_refused(tmp_path):
    with pytest.raises(ValueError, match="appearance must be one of default, randomized, shift"):
        simulate_sequence(tmp_path / "x", SimConfig(**BASE, appearance="sunny"))
    runner = CliRunner()
    result = runner.invoke(app, ["sim", "--out", str(tmp_path / "y"), "--frames", "1",
                                 "--randomize-appearance", "--appearance", "shift"])  # fmt: skip
    assert result.exit_code == 2 and "contradicts" in result.output
