"""End to end on the real RELLIS-3D frame: an elevation map built from the labelled Ouster scan is
projected with the loaded calibration into the label image; the fused cell classes must agree with
the cells' own lidar labels for a large majority of cells (recorded figures in docs/projection.md)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from hybridtrav import GridMap, SemanticProjector
from hybridtrav.datasets.rellis3d import load_calibration, read_label_image, read_ouster_bin, read_point_labels
from hybridtrav.semantics.projector import SemanticProjectorConfig

RESOLUTION = 0.2


def _lidar_map(folder):
    """Max-height elevation map (lidar frame, z up) of the labelled returns, and each cell's majority label."""
    points = read_ouster_bin(folder / "000104.bin")
    labels = read_point_labels(folder / "000104.label")
    keep = np.any(points[:, :3] != 0, axis=1) & (labels != 0)
    xyz, labels = points[keep, :3], labels[keep]
    grid = GridMap(length=(40.0, 40.0), resolution=RESOLUTION, center=(-20.0, 0.0))  # the camera looks along -x
    grid.add_layer("elevation")
    x0, y0 = grid.position_of(0, 0)
    col = np.floor((xyz[:, 0] - x0) / RESOLUTION + 0.5).astype(int)
    row = np.floor((xyz[:, 1] - y0) / RESOLUTION + 0.5).astype(int)
    inside = (col >= 0) & (col < grid.shape[1]) & (row >= 0) & (row < grid.shape[0])
    elevation = np.full(grid.shape, np.nan, np.float32)
    np.fmax.at(elevation, (row[inside], col[inside]), xyz[inside, 2])
    grid["elevation"] = elevation
    votes = np.zeros((*grid.shape, 256), np.int32)
    np.add.at(votes, (row[inside], col[inside], labels[inside]), 1)
    return grid, votes.argmax(axis=2)


@pytest.mark.parametrize("occlusion, expected", [(True, 0.745), (False, 0.770)])
def test_fused_classes_agree_with_lidar_labels(rellis_sample_dir, occlusion, expected):
    calibration = load_calibration(rellis_sample_dir)
    grid, majority = _lidar_map(rellis_sample_dir)
    image = read_label_image(rellis_sample_dir / "frame000104-1581624663_149.png")
    mask = cv2.resize(image, (640, 400), interpolation=cv2.INTER_NEAREST)  # the segmentation input size
    projector = SemanticProjector(calibration.camera(640, 400), config=SemanticProjectorConfig(occlusion=occlusion))
    stats = projector.update(grid, mask, calibration.T_camera_lidar)
    cls = grid["semantic_class"]
    labelled = ~np.isnan(cls)
    assert labelled.sum() == stats.updated > 1000
    agreement = float((cls[labelled] == majority[labelled]).mean())
    print(f"occlusion={occlusion}: {stats}, agreement {agreement:.4f}")
    assert agreement == pytest.approx(expected, abs=0.005)
    assert agreement > 0.7
