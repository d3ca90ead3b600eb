"""A simulated sequence on disk loads like the real RELLIS-3D sample; writes are atomic and reproducible."""

from __future__ import annotations

import hashlib
from pathlib import Path

import cv2
import numpy as np
import pytest
import yaml
from hybridtrav.cli.app import app
from hybridtrav.sim import SimConfig, mount, simulate_sequence
from hybridtrav.sim import writer as W
from hybridtrav.sim.geometry import rotation_from_quaternion
from typer.testing import CliRunner

CONFIG = SimConfig(seed=1, frames=3, size=40.0, width=96, height=60, workers=1, velodyne=True)


@pytest.fixture(scope="module")
def sequence(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("seq")
    simulate_sequence(out, CONFIG)
    return out


def _digest(folder: Path) -> dict[str, str]:
    return {
        str(p.relative_to(folder)): hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def test_layout_and_names(sequence):
    images = sorted((sequence / W.CAMERA_DIR).iterdir())
    assert [p.name for p in images] == [
        "frame000000-1700000000_000.jpg",
        "frame000001-1700000000_100.jpg",
        "frame000002-1700000000_200.jpg",
    ]
    labels = sorted((sequence / W.LABEL_DIR).iterdir())
    assert [p.stem for p in labels] == [p.stem for p in images]
    assert sorted(p.name for p in (sequence / W.OS1_DIR).iterdir()) == [
        "000000.bin",
        "000001.bin",
        "000002.bin",
    ]
    for name in (
        "poses.txt",
        "camera_info.txt",
        "transforms.yaml",
        "odometry.txt",
        "ground_truth.npz",
        "sim_meta.yaml",
        "times.txt",
        "poses_body.txt",
    ):
        assert (sequence / name).is_file(), name
    assert not [p for p in sequence.rglob(".*")]  # no temporary files left behind


def test_files_load_like_the_real_sample(sequence, rellis_sample_dir):
    real_bin = np.fromfile(rellis_sample_dir / "000104.bin", dtype=np.float32).reshape(-1, 4)
    sim_bin = np.fromfile(sequence / W.OS1_DIR / "000000.bin", dtype=np.float32).reshape(-1, 4)
    assert sim_bin.shape == real_bin.shape == (131072, 4)
    real_label = np.fromfile(rellis_sample_dir / "000104.label", dtype=np.uint32)
    sim_label = np.fromfile(sequence / W.OS1_LABEL_DIR / "000000.label", dtype=np.uint32)
    assert sim_label.shape == real_label.shape
    no_return = np.all(sim_bin[:, :3] == 0, axis=1)
    assert no_return.any() and (~no_return).sum() > 20000
    assert np.all(sim_label[no_return] == 0) and np.all(sim_label[~no_return] > 0)
    real_png = cv2.imread(str(next(rellis_sample_dir.glob("frame*.png"))), cv2.IMREAD_UNCHANGED)
    sim_png = cv2.imread(str(next((sequence / W.LABEL_DIR).iterdir())), cv2.IMREAD_UNCHANGED)
    assert sim_png.dtype == real_png.dtype == np.uint8 and sim_png.ndim == real_png.ndim == 2
    assert sim_png.shape == (60, 96)
    jpg = cv2.imread(str(next((sequence / W.CAMERA_DIR).iterdir())))
    assert jpg.shape == (60, 96, 3)
    real_tf = yaml.safe_load((rellis_sample_dir / "transforms.yaml").read_text())
    sim_tf = yaml.safe_load((sequence / "transforms.yaml").read_text())
    key = "os1_cloud_node-pylon_camera_node"
    assert set(sim_tf) == set(real_tf) == {key}
    assert set(sim_tf[key]["q"]) == set(real_tf[key]["q"]) and set(sim_tf[key]["t"]) == set(
        real_tf[key]["t"]
    )
    real_k = (rellis_sample_dir / "camera_info.txt").read_text().split()
    sim_k = [float(v) for v in (sequence / "camera_info.txt").read_text().split()]
    assert len(sim_k) == len(real_k) == 4 and sim_k[0] == pytest.approx(2813.643275 * 96 / 1920)


def test_transforms_give_the_camera_pose_in_the_lidar_frame(sequence):
    tf = yaml.safe_load((sequence / "transforms.yaml").read_text())[
        "os1_cloud_node-pylon_camera_node"
    ]
    q = [tf["q"][k] for k in "wxyz"]
    np.testing.assert_allclose(
        rotation_from_quaternion(q), mount.t_lidar_camera()[:3, :3], atol=1e-9
    )
    np.testing.assert_allclose(
        [tf["t"][k] for k in "xyz"], mount.t_lidar_camera()[:3, 3], atol=1e-12
    )


def test_poses_points_labels_and_truth_are_consistent(sequence):
    poses = np.loadtxt(sequence / "poses.txt").reshape(-1, 3, 4)
    assert poses.shape == (3, 3, 4)
    truth = np.load(sequence / "ground_truth.npz")
    heights, origin, res = truth["height"], truth["origin"], float(truth["resolution"])
    for k, pose in enumerate(poses):
        cloud = np.fromfile(sequence / W.OS1_DIR / f"{k:06d}.bin", dtype=np.float32).reshape(-1, 4)
        label = np.fromfile(sequence / W.OS1_LABEL_DIR / f"{k:06d}.label", dtype=np.uint32) & 0xFFFF
        ground = np.isin(label, [3, 1, 10, 23, 33])  # grass, dirt, asphalt, concrete, mud
        p = cloud[ground, :3].astype(np.float64) @ pose[:, :3].T + pose[:, 3]
        i = np.rint((p[:, 0] - origin[0]) / res).astype(int)
        j = np.rint((p[:, 1] - origin[1]) / res).astype(int)
        near = np.linalg.norm(cloud[ground, :3], axis=1) < 15
        # Returns from the ground lie on the true height (noise 2 cm, plus one node of slope).
        assert np.median(np.abs(p[near, 2] - heights[j[near], i[near]])) < 0.03
    assert truth["traversability"].shape == heights.shape and truth["lethal"].dtype == bool
    odo = np.loadtxt(sequence / "odometry.txt")
    assert odo.shape == (3, 1 + 6 + 36)
    vel = np.fromfile(sequence / W.VEL_DIR / "000000.bin", dtype=np.float32).reshape(-1, 4)
    assert len(vel) == len(
        np.fromfile(sequence / W.VEL_LABEL_DIR / "000000.label", dtype=np.uint32)
    )


def test_same_seed_gives_identical_files_with_one_or_two_workers(sequence, tmp_path):
    simulate_sequence(tmp_path, SimConfig(**{**CONFIG.__dict__, "workers": 2}))
    assert _digest(tmp_path) == _digest(sequence)


def test_atomic_write_leaves_nothing_when_the_rename_fails(tmp_path, monkeypatch):
    target = tmp_path / "sub" / "x.bin"

    def broken_replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(W.os, "replace", broken_replace)
    with pytest.raises(OSError):
        W.atomic_write(target, b"12345")
    assert not target.exists() and list(target.parent.iterdir()) == []


def test_frame_stem_like_rellis():
    assert W.frame_stem(104, 1581624663.149) == "frame000104-1581624663_149"


def test_cli_writes_a_sequence_and_refuses_bad_input(tmp_path):
    runner = CliRunner()
    out = tmp_path / "cli"
    args = [
        "sim",
        "--out",
        str(out),
        "--seed",
        "2",
        "--frames",
        "2",
        "--size",
        "40",
        "--width",
        "64",
        "--height",
        "40",
    ]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert len(list((out / W.CAMERA_DIR).iterdir())) == 2
    bad = runner.invoke(app, ["sim", "--out", str(out), "--frames", "0"])
    assert bad.exit_code != 0
    too_long = runner.invoke(
        app, ["sim", "--out", str(tmp_path / "x"), "--frames", "5000", "--size", "40"]
    )
    assert too_long.exit_code == 2 and "path" in too_long.output


def test_cli_speed_spreads_the_frames(tmp_path):
    """--speed 8 at 10 Hz puts consecutive body poses 0.8 m apart along the path (2 m/s: 0.2 m)."""
    runner = CliRunner()
    base = ["sim", "--seed", "2", "--frames", "3", "--size", "60", "--width", "32", "--height", "20"]
    gaps = {}
    for speed in ("2", "8"):
        out = tmp_path / f"s{speed}"
        result = runner.invoke(app, [*base, "--out", str(out), "--speed", speed])
        assert result.exit_code == 0, result.output
        poses = np.loadtxt(out / "poses_body.txt").reshape(-1, 3, 4)[:, :2, 3]
        gaps[speed] = np.linalg.norm(np.diff(poses, axis=0), axis=1)
    # the drive weaves +-0.4 m around the path, so the chord is a little longer than s
    assert np.all((gaps["2"] > 0.2) & (gaps["2"] < 0.22))
    assert np.all((gaps["8"] > 0.8) & (gaps["8"] < 0.86))
    bad = runner.invoke(app, [*base, "--out", str(tmp_path / "z"), "--speed", "0"])
    assert bad.exit_code != 0
