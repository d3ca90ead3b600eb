"""hybridtrav.PinholeCamera: agreement with cv2.projectPoints, scaling, pixel convention, refusals."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from hybridtrav import PinholeCamera

K_RELLIS = np.array([[2813.643275, 0.0, 969.285772], [0.0, 2808.326079, 624.049972], [0.0, 0.0, 1.0]])


@pytest.mark.parametrize("seed", range(6))
def test_project_matches_opencv(seed):
    rng = np.random.default_rng(seed)
    distortion = rng.uniform([-0.3, -0.1, -0.005, -0.005, -0.05], [0.3, 0.1, 0.005, 0.005, 0.05])
    camera = PinholeCamera(K_RELLIS, 1920, 1200, distortion)
    points = rng.uniform([-2.0, -1.5, 1.0], [2.0, 1.5, 30.0], size=(2000, 3))
    uv, valid = camera.project(points)
    reference, _ = cv2.projectPoints(points, np.zeros(3), np.zeros(3), K_RELLIS, distortion)
    reference = reference.reshape(-1, 2)
    r2 = (points[:, 0] / points[:, 2]) ** 2 + (points[:, 1] / points[:, 2]) ** 2
    projectable = r2 <= camera.max_radius_squared
    assert projectable.mean() > 0.9
    assert uv.dtype == np.float32 and uv.shape == (2000, 2) and valid.dtype == np.bool_
    assert np.abs(uv[projectable] - reference[projectable]).max() < 0.01
    inside = (reference[:, 0] >= -0.5) & (reference[:, 0] < 1919.5) & (reference[:, 1] >= -0.5) & (reference[:, 1] < 1199.5)
    np.testing.assert_array_equal(valid, inside & projectable)
    assert np.isnan(uv[~projectable]).all()


def test_float32_points_and_behind_the_camera():
    camera = PinholeCamera(np.array([[500.0, 0, 320], [0, 400, 240], [0, 0, 1]]), 640, 480)
    uv, valid = camera.project(np.array([[1.0, 0.5, 5.0], [0.0, 0.0, -1.0], [10.0, 0.0, 1.0]], dtype=np.float32))
    np.testing.assert_allclose(uv[0], [420.0, 280.0])
    assert np.isnan(uv[1]).all()
    np.testing.assert_allclose(uv[2], [5320.0, 240.0])  # projectable, outside the image
    np.testing.assert_array_equal(valid, [True, False, False])
    uv_list, valid_list = camera.project([[1.0, 0.5, 5.0]])  # sequences are taken as float64
    np.testing.assert_allclose(uv_list, [[420.0, 280.0]])


def test_scaled_to_the_segmentation_input():
    camera = PinholeCamera(K_RELLIS, 1920, 1200)
    small = camera.scaled(640, 400)
    assert (small.width, small.height) == (640, 400)
    assert small.fx == pytest.approx(2813.643275 / 3) and small.fy == pytest.approx(2808.326079 / 3)
    assert small.cx == pytest.approx((969.285772 + 0.5) / 3 - 0.5)
    assert small.cy == pytest.approx((624.049972 + 0.5) / 3 - 0.5)
    # The full-resolution pixel block (3i .. 3i+2) is small pixel i: its centre 3i + 1 maps to i.
    points = np.array([[0.3, -0.2, 4.0], [-1.0, 0.5, 9.0]])
    big_uv, _ = camera.project(points)
    small_uv, _ = small.project(points)
    np.testing.assert_allclose(small_uv, (big_uv + 0.5) / 3 - 0.5, atol=1e-3)


@pytest.mark.parametrize(
    "K, message",
    [
        (np.array([[0.0, 0, 320], [0, 400, 240], [0, 0, 1]]), "not invertible"),
        (np.array([[500.0, 0, 320], [0, -400, 240], [0, 0, 1]]), "positive focal"),
        (np.array([[500.0, 2, 320], [0, 400, 240], [0, 0, 1]]), "no skew"),
        (np.eye(3)[:2], "shape"),
    ],
)
def test_refuses_bad_intrinsics(K, message):
    with pytest.raises(ValueError, match=message):
        PinholeCamera(K, 640, 480)


def test_refuses_bad_arguments():
    K = np.array([[500.0, 0, 320], [0, 400, 240], [0, 0, 1]])
    with pytest.raises(ValueError, match="image size"):
        PinholeCamera(K, 0, 480)
    with pytest.raises(ValueError, match="plumb-bob"):
        PinholeCamera(K, 640, 480, np.zeros(8))
    with pytest.raises(TypeError, match="numbers"):
        PinholeCamera(np.array([["a"] * 3] * 3), 640, 480)
    camera = PinholeCamera(K, 640, 480)
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        camera.project(np.zeros((4, 2)))
    with pytest.raises(TypeError, match="float32 or float64"):
        camera.project(np.zeros((4, 3), dtype=np.int32))
