"""RELLIS-3D loader on the real sample frame, split lists, folder scan, augmentation, class weights.

Also holds ``make_tiny_rellis``, the tiny RELLIS-layout data set (the real frame, shrunk) that the
other segmentation tests train on.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from hybridtrav.segmentation.class_weights import count_pixels, erfnet_class_weights
from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID, by_name
from hybridtrav.segmentation.dataset import (
    RellisImageDataset,
    load_split,
    read_split_list,
    scan_rellis_folder,
)
from hybridtrav.segmentation.transforms import augment_pair, downscale_label

STEM = "frame000104-1581624663_149"


def make_rellis_layout(
    sample_dir: Path, root: Path, copies: int = 1, size: tuple[int, int] | None = None
) -> Path:
    """A RELLIS-layout folder with ``copies`` frames of the real sample (optionally resized) and .lst files."""
    lines = []
    image = Image.open(sample_dir / f"{STEM}.jpg").convert("RGB")
    label = Image.open(sample_dir / f"{STEM}.png")
    if size is not None:
        image, label = image.resize(size, Image.BILINEAR), label.resize(size, Image.NEAREST)
    for i in range(copies):
        seq = root / "00000"
        (seq / "pylon_camera_node").mkdir(parents=True, exist_ok=True)
        (seq / "pylon_camera_node_label_id").mkdir(parents=True, exist_ok=True)
        img, lab = (
            (image, label)
            if i % 2 == 0
            else (image.transpose(Image.FLIP_LEFT_RIGHT), label.transpose(Image.FLIP_LEFT_RIGHT))
        )
        name = f"frame{i:06d}-0_{i}"
        if size is None and i == 0:
            shutil.copy(sample_dir / f"{STEM}.jpg", seq / "pylon_camera_node" / f"{name}.jpg")
        else:
            img.save(seq / "pylon_camera_node" / f"{name}.jpg", quality=95)
        lab.save(seq / "pylon_camera_node_label_id" / f"{name}.png")
        lines.append(
            f"00000/pylon_camera_node/{name}.jpg 00000/pylon_camera_node_label_id/{name}.png"
        )
    for split in ("train", "val", "test"):
        (root / f"{split}.lst").write_text("\n".join(lines) + "\n")
    return root


def make_tiny_rellis(
    sample_dir: Path, root: Path, copies: int = 2, size: tuple[int, int] = (64, 40)
) -> Path:
    """The tiny training set of the segmentation tests: the real frame shrunk to 64x40."""
    return make_rellis_layout(sample_dir, root, copies, size)


def test_loader_reads_real_sample_at_full_and_network_size(rellis_sample_dir, tmp_path):
    root = make_rellis_layout(rellis_sample_dir, tmp_path)
    pairs = read_split_list(root / "train.lst", root)
    assert len(pairs) == 1
    full = RellisImageDataset(pairs, size=(1920, 1200))
    image, label = full[0]
    assert (
        image.shape == (3, 1200, 1920) and 0.0 <= float(image.min()) and float(image.max()) <= 1.0
    )
    # Pixel counts of the published sample, now as train ids: grass 415,080 and sky 498,914.
    counts = np.bincount(label.numpy().ravel(), minlength=19)
    assert counts[by_name("grass").train_id] == 415_080
    assert counts[by_name("sky").train_id] == 498_914
    assert counts[by_name("puddle").train_id] == 401_363
    present = {t for t in range(19) if counts[t]}
    expected = {
        by_name(n).train_id
        for n in (
            "grass",
            "tree",
            "sky",
            "vehicle",
            "object",
            "person",
            "fence",
            "bush",
            "puddle",
            "mud",
        )
    }
    assert present == expected
    small = RellisImageDataset(pairs, size=(640, 400))
    image, label = small[0]
    assert image.shape == (3, 400, 640) and label.shape == (400, 640)
    assert set(np.unique(label.numpy())) <= expected  # nearest resize invents no class
    share = (label.numpy() == by_name("sky").train_id).mean()
    assert share == pytest.approx(498_914 / (1920 * 1200), abs=0.002)


def test_folder_scan_matches_list_and_load_split_falls_back(rellis_sample_dir, tmp_path):
    root = make_rellis_layout(rellis_sample_dir, tmp_path, copies=3, size=(64, 40))
    (root / "00000" / "pylon_camera_node" / "unlabelled.jpg").write_bytes(b"")  # no label: skipped
    scanned = scan_rellis_folder(root)
    assert [p.image.name for p in scanned] == [
        p.image.name for p in read_split_list(root / "val.lst")
    ]
    (root / "val.lst").unlink()
    assert len(load_split(root, "val")) == 3  # no list: scan of the folder
    with pytest.raises(FileNotFoundError, match="listed file not found"):
        (root / "bad.lst").write_text("00000/pylon_camera_node/missing.jpg 00000/x.png\n")
        read_split_list(root / "bad.lst")
    with pytest.raises(ValueError, match="no image/label pairs"):
        scan_rellis_folder(tmp_path / "00000")


def test_augmentation_flips_and_shifts_with_ignore_padding():
    image = np.arange(4 * 6 * 3, dtype=np.uint8).reshape(4, 6, 3)
    label = np.arange(1, 25, dtype=np.uint8).reshape(4, 6)
    seen_flip = seen_shift = False
    for seed in range(40):
        img2, lab2 = augment_pair(image, label, np.random.default_rng(seed))
        assert img2.shape == image.shape and lab2.shape == label.shape
        pad = lab2 == IGNORE_TRAIN_ID
        assert (img2[pad] == 0).all()  # image border filled with 0 where the label is ignore
        kept = lab2[~pad]
        assert set(kept.tolist()) <= set(label.ravel().tolist())
        seen_shift |= bool(pad.any())
        seen_flip |= bool(
            lab2[1, 2] in (label[1, ::-1][1:4]).tolist() and lab2[1, 2] != label[1, 2]
        )
    assert seen_flip and seen_shift


def test_label_downscale_takes_block_centres():
    label = np.arange(16 * 16).reshape(1, 16, 16)
    import torch

    small = downscale_label(torch.from_numpy(label), 8)
    assert small.tolist() == [[[4 * 16 + 4, 4 * 16 + 12], [12 * 16 + 4, 12 * 16 + 12]]]


def test_class_weight_formula_by_hand():
    counts = np.array([1000, 600, 300, 100, 0])  # class 0 ignored: shares 0.6, 0.3, 0.1, 0
    w = erfnet_class_weights(counts, c=1.10, ignore_index=0)
    assert w[0] == 0.0
    assert w[1] == pytest.approx(1 / np.log(1.70), rel=1e-6)
    assert w[2] == pytest.approx(1 / np.log(1.40), rel=1e-6)
    assert w[3] == pytest.approx(1 / np.log(1.20), rel=1e-6)
    assert w[4] == pytest.approx(1 / np.log(1.10), rel=1e-6)  # 10.49, the decoder maximum
    assert erfnet_class_weights(counts, c=1.2)[4] == pytest.approx(5.4848, abs=1e-3)
    assert count_pixels([np.array([[1, 1], [2, 0]])], 4).tolist() == [1, 2, 1, 0]
    with pytest.raises(ValueError, match="c must exceed 1"):
        erfnet_class_weights(counts, c=1.0)


def test_split_lists_written_in_time_blocks_for_a_simulated_folder(rellis_sample_dir, tmp_path):
    from hybridtrav.segmentation.dataset import write_split_lists

    root = make_rellis_layout(rellis_sample_dir, tmp_path, copies=10, size=(16, 8))
    for name in ("train", "val", "test"):
        (root / f"{name}.lst").unlink()
    counts = write_split_lists(root, 0.2, 0.2)
    assert counts == {"train": 6, "val": 2, "test": 2}
    test_frames = [p.image.name for p in load_split(root, "test")]
    assert test_frames == ["frame000008-0_8.jpg", "frame000009-0_9.jpg"]  # the last block in time
