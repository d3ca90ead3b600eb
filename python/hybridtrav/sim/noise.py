"""Smooth random fields for terrain and textures, made reproducibly from a numpy Generator.

A field is white noise on a coarse lattice upsampled with bicubic interpolation (OpenCV), so it is
smooth at the lattice spacing and costs one resize; octaves of such fields give fractal noise.
"""

from __future__ import annotations

import cv2
import numpy as np


def smooth_field(
    rng: np.random.Generator, shape: tuple[int, int], spacing_cells: float
) -> np.ndarray:
    """Return an (H, W) float32 field, roughly unit variance, with features about ``spacing_cells`` wide."""
    if spacing_cells <= 0:
        raise ValueError(f"spacing_cells must be > 0, got {spacing_cells}")
    h, w = shape
    ch = max(2, int(np.ceil(h / spacing_cells)) + 3)
    cw = max(2, int(np.ceil(w / spacing_cells)) + 3)
    coarse = rng.standard_normal((ch, cw)).astype(np.float32)
    # Upsample a lattice that is a little larger than needed and crop, so the border is not special.
    big = cv2.resize(
        coarse, (int(cw * spacing_cells), int(ch * spacing_cells)), interpolation=cv2.INTER_CUBIC
    )
    oy = int(spacing_cells)
    ox = int(spacing_cells)
    field = big[oy : oy + h, ox : ox + w]
    if field.shape != (h, w):  # tiny spacings: fall back to a plain resize
        field = cv2.resize(coarse, (w, h), interpolation=cv2.INTER_CUBIC)
    std = float(field.std()) or 1.0
    return np.ascontiguousarray((field - field.mean()) / std, dtype=np.float32)


def fractal_field(
    rng: np.random.Generator,
    shape: tuple[int, int],
    base_spacing_cells: float,
    octaves: int,
    gain: float = 0.5,
) -> np.ndarray:
    """Sum ``octaves`` smooth fields, each half the spacing and ``gain`` times the amplitude of the last."""
    total = np.zeros(shape, dtype=np.float32)
    amplitude, spacing = 1.0, float(base_spacing_cells)
    for _ in range(octaves):
        total += amplitude * smooth_field(rng, shape, max(spacing, 1.0))
        amplitude *= gain
        spacing /= 2.0
    std = float(total.std()) or 1.0
    return total / std
