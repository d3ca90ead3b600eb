"""Image/label preprocessing and the ERFNet training augmentation.

Images are resized with PIL's bilinear filter (which low-pass filters when shrinking, like
``torch.nn.functional.interpolate(..., antialias=True)`` in the exported model) and labels with
nearest neighbour so that no invented class ids appear at boundaries. The augmentation is the one of
the ERFNet recipe: a horizontal flip with probability 0.5 and a random translation of -2..2 pixels
in x and y, the uncovered border of the image filled with 0 and of the label with the ignore id.
``photometric_jitter`` (opt-in: ``hybridtrav train --photometric``) adds what the ERFNet recipe
lacks for a model trained on synthetic frames and used on real ones: random brightness, contrast,
saturation, per-channel gain (colour cast), gamma, sensor noise and occasional blur. It changes
pixel values only, never where a class is, so the label needs no change.
"""

from __future__ import annotations

import numpy as np
import torch
from PIL import Image

from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID

__all__ = [
    "resize_pair",
    "augment_pair",
    "photometric_jitter",
    "image_to_tensor",
    "downscale_label",
]


def resize_pair(
    image: Image.Image, label: Image.Image, size: tuple[int, int]
) -> tuple[Image.Image, Image.Image]:
    """Resize an RGB image (bilinear) and its id label (nearest) to ``size`` = (width, height)."""
    width, height = size
    if width % 8 or height % 8:
        raise ValueError(f"network size must have width and height divisible by 8, got {size}")
    if image.size != label.size:
        raise ValueError(f"image size {image.size} differs from label size {label.size}")
    if image.size != (width, height):
        image = image.resize((width, height), Image.BILINEAR)
        label = label.resize((width, height), Image.NEAREST)
    return image, label


def _shift(array: np.ndarray, dx: int, dy: int, fill: int) -> np.ndarray:
    """Translate ``array`` by (dx, dy) pixels, filling the uncovered border with ``fill``."""
    out = np.full_like(array, fill)
    h, w = array.shape[:2]
    src_y = slice(max(0, -dy), min(h, h - dy))
    dst_y = slice(max(0, dy), min(h, h + dy))
    src_x = slice(max(0, -dx), min(w, w - dx))
    dst_x = slice(max(0, dx), min(w, w + dx))
    out[dst_y, dst_x] = array[src_y, src_x]
    return out


def augment_pair(
    image: np.ndarray, label: np.ndarray, rng: np.random.Generator, max_shift: int = 2
) -> tuple[np.ndarray, np.ndarray]:
    """ERFNet augmentation of an (H, W, 3) image and (H, W) train-id label: flip p=0.5, shift -2..2 px."""
    if rng.random() < 0.5:
        image = image[:, ::-1]
        label = label[:, ::-1]
    dx, dy = (int(v) for v in rng.integers(-max_shift, max_shift + 1, size=2))
    image = _shift(np.ascontiguousarray(image), dx, dy, 0)
    label = _shift(np.ascontiguousarray(label), dx, dy, IGNORE_TRAIN_ID)
    return image, label


def photometric_jitter(image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Random photometric changes of an (H, W, 3) uint8 RGB image (a new uint8 array)."""
    import cv2

    x = image.astype(np.float32) / 255.0
    grey = x @ np.array([0.299, 0.587, 0.114], np.float32)
    saturation = np.float32(rng.uniform(0.6, 1.4))
    x = grey[..., None] + saturation * (x - grey[..., None])
    contrast, brightness = np.float32(rng.uniform(0.7, 1.3)), np.float32(rng.uniform(-0.12, 0.12))
    x = (x - np.float32(grey.mean())) * contrast + np.float32(grey.mean()) + brightness
    x *= np.exp(rng.normal(0.0, 0.06, 3)).astype(np.float32)  # colour cast
    x = np.clip(x, 0.0, 1.0) ** np.float32(rng.uniform(0.75, 1.33))
    if rng.random() < 0.25:
        sigma = float(rng.uniform(0.5, 1.5))
        x = cv2.GaussianBlur(x, (0, 0), sigma)
    x += rng.standard_normal(x.shape, dtype=np.float32) * np.float32(rng.uniform(0.0, 0.03))
    return (np.clip(x, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)


def image_to_tensor(image: np.ndarray) -> torch.Tensor:
    """(H, W, 3) uint8 RGB -> (3, H, W) float32 in [0, 1]; no mean/std normalisation (ERFNet recipe)."""
    return torch.from_numpy(np.ascontiguousarray(image)).permute(2, 0, 1).float().div_(255.0)


def downscale_label(label: torch.Tensor, factor: int = 8) -> torch.Tensor:
    """Nearest-neighbour downscale of an (N, H, W) integer label batch by ``factor`` (encoder stage).

    Takes the pixel at offset ``factor // 2`` of each block (the block centre), as PIL's nearest
    resize does in the published recipe; torch's ``interpolate(mode="nearest")`` would take the
    block's first pixel instead.
    """
    if label.shape[-1] % factor or label.shape[-2] % factor:
        raise ValueError(f"label size {tuple(label.shape[-2:])} is not divisible by {factor}")
    return label[..., factor // 2 :: factor, factor // 2 :: factor].contiguous()
