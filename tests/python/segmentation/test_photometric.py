"""Photometric training augmentation: seeded, bounded, opt-in, and it never touches the label."""

from __future__ import annotations

import numpy as np
import torch
from PIL import Image

from hybridtrav.segmentation.dataset import ImageLabelPair, RellisImageDataset
from hybridtrav.segmentation.train_config import TrainConfig
from hybridtrav.segmentation.transforms import photometric_jitter


def test_jitter_is_seeded_changes_pixels_and_keeps_shape():
    image = np.random.default_rng(0).integers(0, 256, (40, 64, 3), dtype=np.uint8)
    a = photometric_jitter(image, np.random.default_rng(5))
    assert a.shape == image.shape and a.dtype == np.uint8
    assert np.array_equal(a, photometric_jitter(image, np.random.default_rng(5)))
    assert not np.array_equal(a, image)
    assert not np.array_equal(a, photometric_jitter(image, np.random.default_rng(6)))
    # Bounded: a mid-grey image stays a plausible image, not black or white.
    grey = photometric_jitter(np.full((16, 16, 3), 128, np.uint8), np.random.default_rng(1))
    assert 40 < grey.mean() < 215


def test_dataset_jitter_is_opt_in_and_labels_are_identical(tmp_path):
    rng = np.random.default_rng(0)
    Image.fromarray(rng.integers(0, 256, (40, 64, 3), dtype=np.uint8)).save(tmp_path / "a.png")
    label = rng.choice(np.array([3, 4, 7, 10], np.uint8), (40, 64))
    Image.fromarray(label).save(tmp_path / "a_label.png")
    pairs = [ImageLabelPair(tmp_path / "a.png", tmp_path / "a_label.png")]
    plain = RellisImageDataset(pairs, (64, 40), augment=True, seed=3)
    jittered = RellisImageDataset(pairs, (64, 40), augment=True, seed=3, photometric=True)
    (x0, y0), (x1, y1) = plain[0], jittered[0]
    assert torch.equal(y0, y1)  # same flip and shift, label untouched by the jitter
    assert not torch.equal(x0, x1)
    assert torch.equal(jittered[0][0], x1)  # repeatable for the same seed, epoch and index
    assert TrainConfig(data_root=tmp_path, out_dir=tmp_path).photometric is False
