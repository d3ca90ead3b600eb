"""Confusion matrix, per-class IoU and the two mIoU conventions used for RELLIS-3D.

IoU_c = TP / (TP + FP + FN) from a confusion matrix whose rows are ground truth and columns are
predictions. Pixels whose ground truth is the ignore id (train id 0: void, with dirt merged into it)
are dropped, so class 0 never counts. Two means are reported:

- ``miou_18``: the mean over the 18 real classes (train ids 1..18) that are defined (TP+FP+FN > 0);
  this is the paper-style figure (GSCNN 52.92 on RELLIS-3D).
- ``miou_19``: the RELLIS-3D README convention, the sum of the 18 real-class IoUs divided by 19
  (void counted as an IoU of 0; undefined classes also count 0); GSCNN 50.13 there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from hybridtrav.semantics.ontology import CLASSES, IGNORE_TRAIN_ID, NUM_TRAIN_CLASSES

__all__ = ["confusion_matrix", "IoUResult", "iou_from_confusion", "TRAIN_CLASS_NAMES"]

# Train id -> class name (train 0 is void; dirt shares it but cannot be predicted).
TRAIN_CLASS_NAMES: tuple[str, ...] = tuple(
    next(c.name for c in CLASSES if c.train_id == t and c.name != "dirt")
    for t in range(NUM_TRAIN_CLASSES)
)


def confusion_matrix(
    target: torch.Tensor | np.ndarray,
    prediction: torch.Tensor | np.ndarray,
    num_classes: int = NUM_TRAIN_CLASSES,
    ignore_index: int | None = IGNORE_TRAIN_ID,
) -> torch.Tensor:
    """(num_classes, num_classes) int64 counts, rows = ground truth, columns = prediction."""
    target = torch.as_tensor(np.asarray(target) if not isinstance(target, torch.Tensor) else target)
    prediction = torch.as_tensor(
        np.asarray(prediction) if not isinstance(prediction, torch.Tensor) else prediction
    )
    if target.shape != prediction.shape:
        raise ValueError(
            f"target shape {tuple(target.shape)} != prediction shape {tuple(prediction.shape)}"
        )
    t = target.reshape(-1).long()
    p = prediction.reshape(-1).long().to(t.device)
    keep = (t >= 0) & (t < num_classes)
    if ignore_index is not None:
        keep &= t != ignore_index
    t, p = t[keep], p[keep]
    if p.numel() and (p.min() < 0 or p.max() >= num_classes):
        raise ValueError(
            f"predictions must lie in [0, {num_classes - 1}], got [{p.min()}, {p.max()}]"
        )
    return torch.bincount(t * num_classes + p, minlength=num_classes**2).reshape(
        num_classes, num_classes
    )


@dataclass(frozen=True)
class IoUResult:
    """Per-class IoU (NaN where undefined) and the two means, all as fractions in [0, 1]."""

    iou: np.ndarray
    miou_18: float
    miou_19: float
    defined_classes: int
    pixel_accuracy: float


def iou_from_confusion(
    conf: torch.Tensor | np.ndarray, ignore_index: int = IGNORE_TRAIN_ID
) -> IoUResult:
    """IoU per class and the 18- and 19-class means from a square confusion matrix."""
    conf = np.asarray(conf.cpu() if isinstance(conf, torch.Tensor) else conf, dtype=np.float64)
    if conf.ndim != 2 or conf.shape[0] != conf.shape[1]:
        raise ValueError(f"confusion matrix must be square, got shape {conf.shape}")
    n = conf.shape[0]
    tp = np.diag(conf)
    union = conf.sum(axis=0) + conf.sum(axis=1) - tp
    with np.errstate(invalid="ignore", divide="ignore"):
        iou = np.where(union > 0, tp / union, np.nan)
    real = [c for c in range(n) if c != ignore_index]
    real_iou = iou[real]
    defined = int(np.isfinite(real_iou).sum())
    miou_18 = float(np.nanmean(real_iou)) if defined else float("nan")
    miou_19 = float(np.nansum(real_iou) / n)
    total = conf[real].sum()
    accuracy = float(tp[real].sum() / total) if total > 0 else float("nan")
    return IoUResult(
        iou=iou, miou_18=miou_18, miou_19=miou_19, defined_classes=defined, pixel_accuracy=accuracy
    )
