"""A minimal image-folder classification set (``<root>/<class>/*.jpg``), read with PIL.

torchvision's ImageFolder cannot be used here (torchvision does not install beside this torch
build), so this is the small subset the encoder pretraining needs: classes are the sorted
sub-folder names, samples every image file below them; training crops a random region of 35-100 %
of the area with aspect 3/4..4/3 and flips it with p = 0.5, evaluation resizes the shorter side to
256/224 of the crop and takes the centre. Tensors are scaled to [0, 1] without mean/std, like the
segmentation input, so the pretrained encoder sees the distribution it will see later.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import torch
from PIL import Image
from torch.utils.data import Dataset

from hybridtrav.segmentation.transforms import image_to_tensor

__all__ = ["ImageFolderDataset"]

_SUFFIXES = {".jpg", ".jpeg", ".png", ".bmp", ".webp"}


class ImageFolderDataset(Dataset):
    """(3, size, size) float image in [0, 1] and its int64 class index."""

    def __init__(self, root: Path, size: int = 224, augment: bool = False, seed: int = 0) -> None:
        self.root = Path(root)
        if not self.root.is_dir():
            raise FileNotFoundError(f"image folder not found: {self.root}")
        self.classes = sorted(p.name for p in self.root.iterdir() if p.is_dir())
        self.samples = [
            (f, index)
            for index, name in enumerate(self.classes)
            for f in sorted((self.root / name).rglob("*"))
            if f.suffix.lower() in _SUFFIXES
        ]
        if len(self.classes) < 2 or not self.samples:
            raise ValueError(
                f"{self.root} needs >= 2 class sub-folders holding images, found {self.classes}"
            )
        self.size, self.augment, self.seed, self.epoch = size, augment, seed, 0

    def set_epoch(self, epoch: int) -> None:
        """Change the augmentation draw."""
        self.epoch = epoch

    def __len__(self) -> int:
        return len(self.samples)

    def _random_crop(self, image: Image.Image, rng: np.random.Generator) -> Image.Image:
        w, h = image.size
        for _ in range(10):
            area = w * h * rng.uniform(0.35, 1.0)
            aspect = math.exp(rng.uniform(math.log(3 / 4), math.log(4 / 3)))
            cw, ch = int(round(math.sqrt(area * aspect))), int(round(math.sqrt(area / aspect)))
            if 0 < cw <= w and 0 < ch <= h:
                x, y = int(rng.integers(0, w - cw + 1)), int(rng.integers(0, h - ch + 1))
                return image.crop((x, y, x + cw, y + ch))
        return image

    def __getitem__(self, index: int) -> tuple[torch.Tensor, int]:
        path, label = self.samples[index]
        image = Image.open(path).convert("RGB")
        if self.augment:
            rng = np.random.default_rng((self.seed, self.epoch, index))
            image = self._random_crop(image, rng).resize((self.size, self.size), Image.BILINEAR)
            if rng.random() < 0.5:
                image = image.transpose(Image.FLIP_LEFT_RIGHT)
        else:
            scale = self.size * 256 / 224 / min(image.size)
            image = image.resize(
                (
                    max(self.size, round(image.size[0] * scale)),
                    max(self.size, round(image.size[1] * scale)),
                ),
                Image.BILINEAR,
            )
            left, top = (image.size[0] - self.size) // 2, (image.size[1] - self.size) // 2
            image = image.crop((left, top, left + self.size, top + self.size))
        return image_to_tensor(np.array(image, dtype=np.uint8)), label
