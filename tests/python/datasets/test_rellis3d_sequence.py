"""Reading RELLIS-3D sequence folders (the real sample frame and a hand-made two-frame layout)."""

from __future__ import annotations

import shutil

import cv2
import numpy as np
import pytest

from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence


def test_real_sample_as_one_frame_sequence(rellis_sample_dir):
    sequence = Rellis3DSequence(rellis_sample_dir)
    assert len(sequence) == 1
    frame = sequence[0]
    assert frame.index == 104
    assert frame.image.shape == (1200, 1920, 3) and frame.image.dtype == np.uint8
    assert frame.labels.shape == (1200, 1920)
    assert set(np.unique(frame.labels)) == {3, 4, 7, 8, 9, 17, 18, 19, 31, 33}
    raw = np.fromfile(rellis_sample_dir / "000104.bin", np.float32).reshape(-1, 4)
    assert frame.points.shape == (int(np.any(raw[:, :3] != 0, axis=1).sum()), 3)
    assert frame.stamp == pytest.approx(1581624663.149)
    np.testing.assert_array_equal(frame.T_map_lidar, np.eye(4))
    assert frame.camera.K[0, 0] == pytest.approx(2813.643275)


def _two_frame_folder(root, sample):
    for sub in ("pylon_camera_node", "pylon_camera_node_label_id", "os1_cloud_node_kitti_bin"):
        (root / sub).mkdir(parents=True)
    shutil.copy(sample / "camera_info.txt", root)
    shutil.copy(sample / "transforms.yaml", root)
    image = np.zeros((40, 64, 3), np.uint8)
    image[..., 0] = 200  # red in RGB
    for k in range(2):
        stem = f"frame{k:06d}-100_{k * 100:03d}"
        cv2.imwrite(str(root / "pylon_camera_node" / f"{stem}.jpg"), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        cv2.imwrite(str(root / "pylon_camera_node_label_id" / f"{stem}.png"), np.full((40, 64), 3, np.uint8))
        points = np.array([[1, 2, 3, 0.5], [0, 0, 0, 0], [4, 5, 6, 0.1]], np.float32)
        points.tofile(root / "os1_cloud_node_kitti_bin" / f"{k:06d}.bin")
    poses = np.array([np.eye(4)[:3].ravel(), np.hstack([np.eye(3), [[2.0], [0.0], [0.0]]]).ravel()])
    np.savetxt(root / "poses.txt", poses)


def test_layout_with_poses_and_stamps(tmp_path, rellis_sample_dir):
    _two_frame_folder(tmp_path, rellis_sample_dir)
    frames = list(Rellis3DSequence(tmp_path))
    assert [f.index for f in frames] == [0, 1]
    assert [f.stamp for f in frames] == [pytest.approx(100.0), pytest.approx(100.1)]
    np.testing.assert_array_equal(frames[1].T_map_lidar[:3, 3], [2.0, 0.0, 0.0])
    np.testing.assert_array_equal(frames[0].points, [[1, 2, 3], [4, 5, 6]])  # zero point dropped
    assert frames[0].image[20, 30, 0] > 150 and frames[0].image[20, 30, 2] < 50  # RGB order
    assert frames[0].camera.width == 64 and frames[0].camera.height == 40
    assert (frames[1].labels == 3).all()


def test_missing_and_broken_files(tmp_path, rellis_sample_dir):
    with pytest.raises(FileNotFoundError, match="sequence folder not found"):
        Rellis3DSequence(tmp_path / "nope")
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no scans"):
        Rellis3DSequence(tmp_path / "empty")
    _two_frame_folder(tmp_path / "seq", rellis_sample_dir)
    (tmp_path / "seq" / "poses.txt").unlink()
    with pytest.raises(FileNotFoundError, match="poses.txt is missing"):
        Rellis3DSequence(tmp_path / "seq")
    np.savetxt(tmp_path / "seq" / "poses.txt", np.eye(4)[:3].ravel()[None])
    with pytest.raises(ValueError, match="1 poses, but frame 1 exists"):
        Rellis3DSequence(tmp_path / "seq")
    (tmp_path / "seq" / "poses.txt").write_text("1 2 3\n")
    with pytest.raises(ValueError, match="poses.txt line 1: expected 12 numbers"):
        Rellis3DSequence(tmp_path / "seq")
    np.savetxt(tmp_path / "seq" / "poses.txt", np.tile(np.eye(4)[:3].ravel(), (2, 1)))
    sequence = Rellis3DSequence(tmp_path / "seq")
    with open(tmp_path / "seq" / "os1_cloud_node_kitti_bin" / "000001.bin", "ab") as f:
        f.write(b"\x00\x01")  # truncated record
    with pytest.raises(ValueError, match="not a multiple of 16"):
        sequence[1]  # truncated after the folder was opened: refused when read
    (tmp_path / "seq" / "os1_cloud_node_kitti_bin" / "000001.bin").write_bytes(b"\0" * 16)
    (tmp_path / "seq" / "pylon_camera_node" / "frame000000-100_000.jpg").write_bytes(b"not a jpeg")
    with pytest.raises(ValueError, match="not a readable image"):
        sequence[0]
    (tmp_path / "seq" / "camera_info.txt").unlink()
    with pytest.raises(FileNotFoundError, match="camera_info.txt"):
        Rellis3DSequence(tmp_path / "seq")


@pytest.mark.parametrize("text, expected", [
    ("1 2 3\n",
     r"poses.txt line 1: expected 12 numbers \(a KITTI pose: the 3x4 matrix T_map_lidar row by row\), got 3"),
    ("# header\n1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 x 0 1 0 0 0 0 1 0\n", r"poses.txt line 3: 'x' is not a number"),
    ("1 0 0 nan 0 1 0 0 0 0 1 0\n" * 2, r"poses.txt line 1: numbers must be finite"),
    ("\n", r"poses.txt is empty: expected one line of 12 numbers"),
])
def test_bad_poses_name_the_file_the_line_and_the_format(tmp_path, rellis_sample_dir, text, expected):
    _two_frame_folder(tmp_path, rellis_sample_dir)
    (tmp_path / "poses.txt").write_text(text)
    with pytest.raises(ValueError, match=expected) as caught:
        Rellis3DSequence(tmp_path)
    assert "usecols" not in str(caught.value) and "\n" not in str(caught.value)  # not numpy's words, one line


def test_frames_without_clouds_or_images_are_warned(tmp_path, rellis_sample_dir, caplog):
    _two_frame_folder(tmp_path / "a", rellis_sample_dir)
    shutil.rmtree(tmp_path / "a" / "os1_cloud_node_kitti_bin")  # images only
    Rellis3DSequence(tmp_path / "a")
    assert "none of its 2 frames has a LIDAR cloud (os1_cloud_node_kitti_bin/NNNNNN.bin)" in caplog.text
    caplog.clear()
    _two_frame_folder(tmp_path / "b", rellis_sample_dir)
    (tmp_path / "b" / "os1_cloud_node_kitti_bin" / "000001.bin").unlink()
    for jpg in (tmp_path / "b" / "pylon_camera_node").glob("*.jpg"):
        jpg.unlink()  # no images at all; frame 1 has neither, so it is gone
    Rellis3DSequence(tmp_path / "b")
    assert "none of its 1 frames has a camera image" in caplog.text and "LIDAR" not in caplog.text
    caplog.clear()
    _two_frame_folder(tmp_path / "c", rellis_sample_dir)
    (tmp_path / "c" / "os1_cloud_node_kitti_bin" / "000000.bin").unlink()
    Rellis3DSequence(tmp_path / "c")
    assert "1 of 2 frames have no LIDAR cloud" in caplog.text and "camera image" not in caplog.text
    caplog.clear()
    _two_frame_folder(tmp_path / "d", rellis_sample_dir)
    Rellis3DSequence(tmp_path / "d")
    assert caplog.text == ""  # a complete folder: nothing to say


def test_empty_scans_are_warned_and_truncated_ones_refused_at_open(tmp_path, rellis_sample_dir, caplog):
    _two_frame_folder(tmp_path, rellis_sample_dir)
    scan = tmp_path / "os1_cloud_node_kitti_bin" / "000001.bin"
    scan.write_bytes(b"")
    frames = list(Rellis3DSequence(tmp_path))
    assert f"{scan}: empty scan file (0 bytes)" in caplog.text and "1 of 2 frames have no LIDAR cloud" in caplog.text
    assert frames[0].points is not None and frames[1].points is None and frames[1].image is not None
    scan.write_bytes(b"\0" * 18)
    with pytest.raises(ValueError, match=r"000001.bin: size 18 bytes is not a multiple of 16 .*truncated scan"):
        Rellis3DSequence(tmp_path)
