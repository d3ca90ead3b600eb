"""RELLIS-3D calibration loader and the lidar/image label agreement on the real sample frame."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.datasets.rellis3d import (
    RELLIS_PLUMB_BOB,
    load_calibration,
    read_label_image,
    read_ouster_bin,
    read_point_labels,
)

IMAGE = "frame000104-1581624663_149.png"


def test_loads_the_sample_calibration(rellis_sample_dir):
    calibration = load_calibration(rellis_sample_dir)
    np.testing.assert_allclose(
        calibration.K, [[2813.643275, 0, 969.285772], [0, 2808.326079, 624.049972], [0, 0, 1]]
    )
    np.testing.assert_array_equal(calibration.distortion, np.zeros(5))  # the images behave as rectified
    np.testing.assert_array_equal(load_calibration(rellis_sample_dir, "notebook").distortion, RELLIS_PLUMB_BOB)
    T = calibration.T_camera_lidar
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-9)
    # Inverse of the camera pose in the Ouster frame: camera x ~ lidar +y, y ~ -z, z ~ -x (Ouster x is backwards).
    np.testing.assert_allclose(np.abs(T[:3, :3]).round(), [[0, 1, 0], [0, 0, 1], [1, 0, 0]])
    assert T[0, 1] > 0.99 and T[1, 2] < -0.99 and T[2, 0] < -0.99
    # The camera centre in the lidar frame is transforms.yaml's t.
    centre = -T[:3, :3].T @ T[:3, 3]
    np.testing.assert_allclose(centre, [-0.13165462, 0.03870398, -0.17253834], atol=1e-8)
    camera = calibration.camera(640, 400)
    assert (camera.width, camera.height) == (640, 400)


def _agreement(folder, calibration):
    points = read_ouster_bin(folder / "000104.bin")
    labels = read_point_labels(folder / "000104.label")
    image = read_label_image(folder / IMAGE)
    returned = np.any(points[:, :3] != 0, axis=1)
    T = calibration.T_camera_lidar
    in_camera = points[returned, :3].astype(np.float64) @ T[:3, :3].T + T[:3, 3]
    uv, valid = calibration.camera().project(in_camera)
    pixel = np.floor(uv[valid] + 0.5).astype(int)
    lidar = labels[returned][valid]
    seen = image[pixel[:, 1], pixel[:, 0]]
    labelled = (lidar != 0) & (seen != 0)
    return int(labelled.sum()), float((lidar[labelled] == seen[labelled]).mean())


def test_lidar_labels_agree_with_the_image(rellis_sample_dir):
    count, agreement = _agreement(rellis_sample_dir, load_calibration(rellis_sample_dir))
    assert count == 7429
    assert agreement == pytest.approx(0.7726, abs=0.0005)  # recorded: 77.3 % of 7,429 points
    # With the notebook's distortion (fold radius respected) agreement is a little lower: 76.9 %.
    count_d, agreement_d = _agreement(rellis_sample_dir, load_calibration(rellis_sample_dir, "notebook"))
    assert count_d == 7615 and agreement_d == pytest.approx(0.7691, abs=0.0005)
    assert agreement_d < agreement


def test_non_inverted_transform_agrees_with_nothing(rellis_sample_dir):
    calibration = load_calibration(rellis_sample_dir)
    wrong = type(calibration)(calibration.K, calibration.distortion, np.linalg.inv(calibration.T_camera_lidar))
    count, agreement = _agreement(rellis_sample_dir, wrong)
    assert count == 0 or agreement < 0.05


def test_point_and_image_readers(rellis_sample_dir):
    points = read_ouster_bin(rellis_sample_dir / "000104.bin")
    assert points.shape == (131072, 4) and points.dtype == np.float32
    labels = read_point_labels(rellis_sample_dir / "000104.label")
    assert labels.shape == (131072,) and set(np.unique(labels)) == {0, 3, 4, 17, 18, 19, 23, 31, 33}
    image = read_label_image(rellis_sample_dir / IMAGE)
    assert image.shape == (1200, 1920) and set(np.unique(image)) == {3, 4, 7, 8, 9, 17, 18, 19, 31, 33}


def _folder(tmp_path, camera_info, transforms):
    (tmp_path / "camera_info.txt").write_text(camera_info)
    (tmp_path / "transforms.yaml").write_text(transforms)
    return tmp_path


GOOD_T = """os1_cloud_node-pylon_camera_node:
  q: {w: 1.0, x: 0.0, y: 0.0, z: 0.0}
  t: {x: 0.1, y: 0.2, z: 0.3}
"""


@pytest.mark.parametrize(
    "camera_info, transforms, message",
    [
        ("2813 2808 969", GOOD_T, r"camera_info.txt: expected four numbers"),
        ("a b c d", GOOD_T, r"camera_info.txt: expected four numbers"),
        ("0 2808 969 624", GOOD_T, r"camera_info.txt: focal lengths must be positive"),
        ("2813 2808 969 624", "other: 1\n", r"transforms.yaml: expected the key 'os1_cloud_node-pylon_camera_node'"),
        ("2813 2808 969 624", GOOD_T.replace("w: 1.0", "w: 2.0"), r"transforms.yaml: quaternion q must have unit norm"),
        ("2813 2808 969 624", GOOD_T.replace("t: {x: 0.1, ", "t: {"), r"transforms.yaml: .* needs numbers"),
        ("2813 2808 969 624", "os1: [1, 2\n", r"transforms.yaml: not valid YAML"),
    ],
)
def test_malformed_files_are_named(tmp_path, camera_info, transforms, message):
    with pytest.raises(ValueError, match=message):
        load_calibration(_folder(tmp_path, camera_info, transforms))


def test_missing_files_and_bad_options(tmp_path):
    with pytest.raises(FileNotFoundError, match="folder not found"):
        load_calibration(tmp_path / "nope")
    with pytest.raises(FileNotFoundError, match="camera_info.txt"):
        load_calibration(tmp_path)
    folder = _folder(tmp_path, "2813 2808 969 624", GOOD_T)
    T = load_calibration(folder).T_camera_lidar
    np.testing.assert_allclose(T[:3, 3], [-0.1, -0.2, -0.3])
    with pytest.raises(ValueError, match="distortion must be"):
        load_calibration(folder, "fisheye")
    with pytest.raises(ValueError, match="5 finite numbers"):
        load_calibration(folder, (0.1, 0.2))
    (tmp_path / "odd.bin").write_bytes(b"\0" * 10)
    with pytest.raises(ValueError, match="multiple of 16"):
        read_ouster_bin(tmp_path / "odd.bin")
