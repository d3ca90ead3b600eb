"""The RELLIS-3D ontology: raw label ids, names, colours and the 19-class training-id mapping.

RELLIS-3D labels images and point clouds with *raw* ids that are not contiguous (0..34, with gaps).
Networks train on 19 contiguous *training* ids; the benchmark mapping folds ``dirt`` (raw 1) into
``void`` (train 0) and ignores train id 0 in evaluation, so a model trained on it cannot predict dirt.
The extra raw ids 29 and 30 map to grass and 32 to water, as in the dataset's own benchmark loaders.

Everything outside this module speaks raw ids (map layers, label images, cost tables); training ids
exist only inside the segmentation code, converted here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "TerrainClass",
    "CLASSES",
    "RAW_IDS",
    "NUM_TRAIN_CLASSES",
    "IGNORE_TRAIN_ID",
    "NO_UPDATE_RAW_IDS",
    "by_name",
    "by_raw_id",
    "raw_to_train",
    "train_to_raw",
    "colorize",
    "colors_to_raw",
]


@dataclass(frozen=True)
class TerrainClass:
    """One class of the ontology: its raw id, name, RGB colour and training id."""

    raw_id: int
    name: str
    rgb: tuple[int, int, int]
    train_id: int


# Raw id, name, RGB (as in the dataset's colour label images), training id of the image benchmark.
CLASSES: tuple[TerrainClass, ...] = (
    TerrainClass(0, "void", (0, 0, 0), 0),
    TerrainClass(1, "dirt", (108, 64, 20), 0),
    TerrainClass(3, "grass", (0, 102, 0), 1),
    TerrainClass(4, "tree", (0, 255, 0), 2),
    TerrainClass(5, "pole", (0, 153, 153), 3),
    TerrainClass(6, "water", (0, 128, 255), 4),
    TerrainClass(7, "sky", (0, 0, 255), 5),
    TerrainClass(8, "vehicle", (255, 255, 0), 6),
    TerrainClass(9, "object", (255, 0, 127), 7),
    TerrainClass(10, "asphalt", (64, 64, 64), 8),
    TerrainClass(12, "building", (255, 0, 0), 9),
    TerrainClass(15, "log", (102, 0, 0), 10),
    TerrainClass(17, "person", (204, 153, 255), 11),
    TerrainClass(18, "fence", (102, 0, 204), 12),
    TerrainClass(19, "bush", (255, 153, 204), 13),
    TerrainClass(23, "concrete", (170, 170, 170), 14),
    TerrainClass(27, "barrier", (41, 121, 255), 15),
    TerrainClass(31, "puddle", (134, 255, 239), 16),
    TerrainClass(33, "mud", (99, 66, 34), 17),
    TerrainClass(34, "rubble", (110, 22, 138), 18),
)

RAW_IDS: tuple[int, ...] = tuple(c.raw_id for c in CLASSES)
NUM_TRAIN_CLASSES = 19
IGNORE_TRAIN_ID = 0
# Classes that carry no information about the ground: they never update a map cell.
NO_UPDATE_RAW_IDS: frozenset[int] = frozenset({0, 7})

# Raw ids used by the benchmark loaders that are not in the published colour table.
_EXTRA_RAW_TO_TRAIN = {29: 1, 30: 1, 32: 4}

_BY_NAME = {c.name: c for c in CLASSES}
_BY_RAW = {c.raw_id: c for c in CLASSES}

# Lookup tables over all 256 possible uint8 ids; unknown raw ids map to the ignore id.
_RAW_TO_TRAIN_LUT = np.full(256, IGNORE_TRAIN_ID, dtype=np.uint8)
for _c in CLASSES:
    _RAW_TO_TRAIN_LUT[_c.raw_id] = _c.train_id
for _raw, _train in _EXTRA_RAW_TO_TRAIN.items():
    _RAW_TO_TRAIN_LUT[_raw] = _train
# Train id -> raw id: train 0 is void (dirt cannot be predicted by a benchmark-trained model).
_TRAIN_TO_RAW_LUT = np.zeros(NUM_TRAIN_CLASSES, dtype=np.uint8)
for _c in CLASSES:
    if _c.name != "dirt":
        _TRAIN_TO_RAW_LUT[_c.train_id] = _c.raw_id


def by_name(name: str) -> TerrainClass:
    """Return the class called ``name``; raise ``KeyError`` naming the known classes otherwise."""
    try:
        return _BY_NAME[name]
    except KeyError:
        raise KeyError(f"unknown RELLIS-3D class name {name!r}; known: {sorted(_BY_NAME)}") from None


def by_raw_id(raw_id: int) -> TerrainClass:
    """Return the class with raw id ``raw_id``; raise ``KeyError`` otherwise."""
    try:
        return _BY_RAW[int(raw_id)]
    except KeyError:
        raise KeyError(f"unknown RELLIS-3D raw class id {raw_id}; known: {list(RAW_IDS)}") from None


def raw_to_train(raw: np.ndarray) -> np.ndarray:
    """Map an integer array of raw ids to training ids (uint8); unknown ids become the ignore id."""
    raw = np.asarray(raw)
    if not np.issubdtype(raw.dtype, np.integer):
        raise TypeError(f"raw_to_train expects an integer array of class ids, got dtype {raw.dtype}")
    if raw.size and (raw.min() < 0 or raw.max() > 255):
        raise ValueError(f"raw class ids must lie in [0, 255], got [{raw.min()}, {raw.max()}]")
    return _RAW_TO_TRAIN_LUT[raw.astype(np.intp, copy=False)]


def train_to_raw(train: np.ndarray) -> np.ndarray:
    """Map an integer array of training ids (0..18) to raw ids (uint8)."""
    train = np.asarray(train)
    if not np.issubdtype(train.dtype, np.integer):
        raise TypeError(f"train_to_raw expects an integer array, got dtype {train.dtype}")
    if train.size and (train.min() < 0 or train.max() >= NUM_TRAIN_CLASSES):
        raise ValueError(
            f"training ids must lie in [0, {NUM_TRAIN_CLASSES - 1}], got [{train.min()}, {train.max()}]"
        )
    return _TRAIN_TO_RAW_LUT[train.astype(np.intp, copy=False)]


def colorize(raw: np.ndarray) -> np.ndarray:
    """Turn an (H, W) array of raw ids into an (H, W, 3) uint8 RGB image in the ontology's colours."""
    lut = np.zeros((256, 3), dtype=np.uint8)
    for c in CLASSES:
        lut[c.raw_id] = c.rgb
    raw = np.asarray(raw)
    if not np.issubdtype(raw.dtype, np.integer):
        raise TypeError(f"colorize expects an integer array of raw ids, got dtype {raw.dtype}")
    return lut[np.clip(raw, 0, 255).astype(np.intp)]


def colors_to_raw(rgb: np.ndarray) -> np.ndarray:
    """Turn an (H, W, 3) uint8 colour mask into raw ids; a colour not in the ontology raises ``ValueError``."""
    rgb = np.asarray(rgb)
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"colour mask must be (H, W, 3) uint8, got shape {rgb.shape} dtype {rgb.dtype}")
    key = (rgb[..., 0].astype(np.uint32) << 16) | (rgb[..., 1].astype(np.uint32) << 8) | rgb[..., 2]
    table = {(r << 16) | (g << 8) | b: c.raw_id for c in CLASSES for (r, g, b) in [c.rgb]}
    uniq, inverse = np.unique(key, return_inverse=True)
    unknown = [hex(int(u)) for u in uniq if int(u) not in table]
    if unknown:
        raise ValueError(f"colour mask holds colours outside the RELLIS-3D ontology: {unknown[:5]}")
    mapped = np.array([table[int(u)] for u in uniq], dtype=np.uint8)
    return mapped[inverse].reshape(rgb.shape[:2])
