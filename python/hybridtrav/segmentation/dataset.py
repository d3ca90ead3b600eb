"""RELLIS-3D image/label pairs: the official split lists, folders in the RELLIS layout, and a Dataset.

A split is a list of (image path, label path) pairs. It comes from an official ``train.lst`` /
``val.lst`` / ``test.lst`` (one pair per line, paths relative to the dataset root, e.g.
``00000/pylon_camera_node/X.jpg 00000/pylon_camera_node_label_id/X.png``) or, where no list exists
(simulated sequences), from a scan of ``<root>/<seq>/pylon_camera_node/*.jpg`` matched by file stem
with ``<root>/<seq>/pylon_camera_node_label_id/*.png``. Labels hold raw RELLIS ids and are mapped
to the 19 training ids with :func:`hybridtrav.semantics.ontology.raw_to_train`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from PIL import Image
from torch.utils.data import Dataset

from hybridtrav.segmentation.transforms import (
    augment_pair,
    image_to_tensor,
    photometric_jitter,
    resize_pair,
)
from hybridtrav.semantics.ontology import raw_to_train

__all__ = [
    "ImageLabelPair",
    "read_split_list",
    "scan_rellis_folder",
    "load_split",
    "RellisImageDataset",
    "write_split_lists",
]

IMAGE_DIR = "pylon_camera_node"
LABEL_DIR = "pylon_camera_node_label_id"
IMAGE_SUFFIXES = (".jpg", ".jpeg", ".png")


@dataclass(frozen=True)
class ImageLabelPair:
    """One camera image and its raw-id label image (absolute paths)."""

    image: Path
    label: Path


def read_split_list(list_path: Path, root: Path | None = None) -> list[ImageLabelPair]:
    """Read an official RELLIS-3D ``*.lst`` file; relative paths are resolved against ``root``.

    ``root`` defaults to the list's folder. Every listed file must exist (FileNotFoundError names
    the first missing one and the line it is on); malformed lines raise ValueError.
    """
    list_path = Path(list_path)
    if not list_path.is_file():
        raise FileNotFoundError(f"split list not found: {list_path}")
    root = Path(root) if root is not None else list_path.parent
    pairs: list[ImageLabelPair] = []
    for number, line in enumerate(list_path.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        fields = line.split()
        if len(fields) != 2:
            raise ValueError(f"{list_path}:{number}: expected '<image> <label>', got {line!r}")
        pair = ImageLabelPair(root / fields[0], root / fields[1])
        for path in (pair.image, pair.label):
            if not path.is_file():
                raise FileNotFoundError(f"{list_path}:{number}: listed file not found: {path}")
        pairs.append(pair)
    if not pairs:
        raise ValueError(f"split list {list_path} holds no image/label pairs")
    return pairs


def scan_rellis_folder(root: Path, sequences: list[str] | None = None) -> list[ImageLabelPair]:
    """Pair every image in ``<root>/<seq>/pylon_camera_node/`` with the same-stem label PNG.

    Images without a label are skipped (RELLIS-3D labels only a subset of frames); a folder with
    no pair at all raises ValueError. ``sequences`` restricts the scan to those sequence folders.
    """
    root = Path(root)
    if not root.is_dir():
        raise FileNotFoundError(f"dataset root is not a folder: {root}")
    seq_dirs = sorted(p for p in root.iterdir() if (p / IMAGE_DIR).is_dir())
    if sequences is not None:
        seq_dirs = [root / s for s in sequences]
    pairs: list[ImageLabelPair] = []
    for seq in seq_dirs:
        labels = {p.stem: p for p in (seq / LABEL_DIR).glob("*.png")}
        for image in sorted((seq / IMAGE_DIR).iterdir()):
            if image.suffix.lower() in IMAGE_SUFFIXES and image.stem in labels:
                pairs.append(ImageLabelPair(image, labels[image.stem]))
    if not pairs:
        raise ValueError(
            f"no image/label pairs under {root} (expected <seq>/{IMAGE_DIR}/*.jpg with "
            f"<seq>/{LABEL_DIR}/*.png of the same stem)"
        )
    return pairs


def load_split(root: Path, split: str | Path) -> list[ImageLabelPair]:
    """A split by name or file: ``<root>/<split>.lst`` if it exists, a path to a list, or ``"all"``.

    ``"all"`` (or a name whose list is absent) scans the RELLIS-layout folder; a simulated world
    written without split lists thus loads through the same code.
    """
    root = Path(root)
    split_path = Path(split)
    if split_path.suffix == ".lst":
        return read_split_list(split_path if split_path.is_absolute() else root / split_path, root)
    candidate = root / f"{split}.lst"
    if candidate.is_file():
        return read_split_list(candidate, root)
    return scan_rellis_folder(root)


def load_pair(pair: ImageLabelPair) -> tuple[Image.Image, Image.Image]:
    """Open one pair: the image as RGB and the label as an 8-bit id image of the same size."""
    image = Image.open(pair.image).convert("RGB")
    label = Image.open(pair.label)
    if label.mode not in ("L", "P", "I", "I;16"):
        raise ValueError(
            f"label {pair.label} must be a single-channel id image, got mode {label.mode}"
        )
    return image, label


class RellisImageDataset(Dataset):
    """Training/evaluation samples: (3, H, W) float image in [0, 1] and (H, W) int64 train ids.

    ``size`` is the network input (width, height), 640x400 in the paper; ``augment`` enables the
    ERFNet flip/translation augmentation (training only), ``photometric`` also the photometric
    jitter (with ``augment``). ``seed`` makes augmentation repeatable per sample and epoch (call
    :meth:`set_epoch`).
    """

    def __init__(
        self,
        pairs: list[ImageLabelPair],
        size: tuple[int, int] = (640, 400),
        augment: bool = False,
        seed: int = 0,
        photometric: bool = False,
    ) -> None:
        if not pairs:
            raise ValueError("RellisImageDataset needs at least one image/label pair")
        self.pairs = list(pairs)
        self.size = (int(size[0]), int(size[1]))
        if self.size[0] % 8 or self.size[1] % 8:
            raise ValueError(f"size (width, height) must be divisible by 8, got {self.size}")
        self.augment = augment
        self.photometric = photometric
        self.seed = seed
        self.epoch = 0

    def set_epoch(self, epoch: int) -> None:
        """Change the augmentation draw (the sampler's epoch, for repeatable runs)."""
        self.epoch = epoch

    def __len__(self) -> int:
        return len(self.pairs)

    def load_train_ids(self, index: int) -> np.ndarray:
        """The resized (H, W) uint8 train-id label of sample ``index`` without augmentation."""
        label = Image.open(self.pairs[index].label)
        if label.size != self.size:
            label = label.resize(self.size, Image.NEAREST)
        return raw_to_train(np.asarray(label))

    def __getitem__(self, index: int) -> tuple[torch.Tensor, torch.Tensor]:
        image, label = resize_pair(*load_pair(self.pairs[index]), self.size)
        image_np = np.array(image, dtype=np.uint8)
        label_np = raw_to_train(np.asarray(label))
        if self.augment:
            rng = np.random.default_rng((self.seed, self.epoch, index))
            image_np, label_np = augment_pair(image_np, label_np, rng)
            if self.photometric:  # drawn after the flip/shift, which stay as without it
                image_np = photometric_jitter(image_np, rng)
        return image_to_tensor(image_np), torch.from_numpy(np.ascontiguousarray(label_np)).long()


def write_split_lists(
    root: Path, val_fraction: float = 0.15, test_fraction: float = 0.15
) -> dict[str, int]:
    """Write ``train.lst`` / ``val.lst`` / ``test.lst`` for a RELLIS-layout folder that has none.

    Consecutive frames are near-duplicates, so frames are never split at random: with three or
    more sequences whole sequences go to each split (the last ones to test, then val), otherwise
    each sequence is cut into contiguous blocks in time (train first, then val, then test).
    Returns the number of pairs per split.
    """
    root = Path(root)
    if not (0 < val_fraction < 1 and 0 < test_fraction < 1 and val_fraction + test_fraction < 1):
        raise ValueError(
            f"fractions must be in (0, 1) with a sum < 1, got {val_fraction}, {test_fraction}"
        )
    pairs = scan_rellis_folder(root)
    by_seq: dict[str, list[ImageLabelPair]] = {}
    for pair in pairs:
        by_seq.setdefault(pair.image.parent.parent.name, []).append(pair)
    splits: dict[str, list[ImageLabelPair]] = {"train": [], "val": [], "test": []}
    seqs = sorted(by_seq)
    if len(seqs) >= 3:
        n_test = max(1, round(len(seqs) * test_fraction))
        n_val = max(1, round(len(seqs) * val_fraction))
        for i, seq in enumerate(seqs):
            name = (
                "test"
                if i >= len(seqs) - n_test
                else "val"
                if i >= len(seqs) - n_test - n_val
                else "train"
            )
            splits[name] += by_seq[seq]
    else:
        for seq in seqs:
            frames = by_seq[seq]
            a = int(len(frames) * (1 - val_fraction - test_fraction))
            b = int(len(frames) * (1 - test_fraction))
            splits["train"] += frames[:a]
            splits["val"] += frames[a:b]
            splits["test"] += frames[b:]
    for name, items in splits.items():
        if not items:
            raise ValueError(
                f"{root}: too few frames for a non-empty {name} split ({len(pairs)} pairs)"
            )
        lines = [f"{p.image.relative_to(root)} {p.label.relative_to(root)}" for p in items]
        tmp = root / f"{name}.lst.tmp"
        tmp.write_text("\n".join(lines) + "\n")
        tmp.replace(root / f"{name}.lst")
    return {name: len(items) for name, items in splits.items()}
