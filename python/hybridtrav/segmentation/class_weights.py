"""ERFNet class weights: w_c = 1 / ln(c + p_c), p_c the class's share of the labelled pixels.

The published Torch code uses c = 1.2 for the encoder stage and c = 1.10 for the decoder stage
(ENet's 1.02 would give weights up to ~50). Shares are computed over the training labels with the
ignore class excluded from both the count and the total, and the ignore class gets weight 0 so that
it never contributes to the loss. A class absent from the training set gets the maximum weight
1 / ln(c), which is harmless because no pixel carries it.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from hybridtrav.semantics.ontology import IGNORE_TRAIN_ID, NUM_TRAIN_CLASSES

__all__ = ["ENCODER_C", "DECODER_C", "count_pixels", "erfnet_class_weights"]

ENCODER_C = 1.2
DECODER_C = 1.10


def count_pixels(labels: Iterable[np.ndarray], num_classes: int = NUM_TRAIN_CLASSES) -> np.ndarray:
    """Per-class pixel counts (int64, length ``num_classes``) over an iterable of train-id labels."""
    counts = np.zeros(num_classes, dtype=np.int64)
    for label in labels:
        label = np.asarray(label)
        if label.size and label.max() >= num_classes:
            raise ValueError(f"label holds id {label.max()} >= num_classes {num_classes}")
        counts += np.bincount(label.ravel().astype(np.intp), minlength=num_classes)
    return counts


def erfnet_class_weights(
    counts: np.ndarray, c: float, ignore_index: int | None = IGNORE_TRAIN_ID
) -> np.ndarray:
    """Weights 1/ln(c + p) from per-class pixel ``counts``; the ignore class is excluded and gets 0."""
    counts = np.asarray(counts, dtype=np.float64)
    if counts.ndim != 1 or (counts < 0).any():
        raise ValueError(f"counts must be a 1-D array of non-negative pixel counts, got {counts}")
    if not c > 1.0:
        raise ValueError(f"c must exceed 1 so that ln(c + p) > 0, got {c}")
    valid = np.ones(counts.shape, dtype=bool)
    if ignore_index is not None:
        valid[ignore_index] = False
    total = counts[valid].sum()
    if total <= 0:
        raise ValueError("no labelled pixel outside the ignore class: cannot compute class weights")
    shares = np.where(valid, counts / total, 0.0)
    weights = 1.0 / np.log(c + shares)
    weights[~valid] = 0.0
    return weights.astype(np.float32)
