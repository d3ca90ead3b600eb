"""Semantic segmentation: ERFNet and Gated-SCNN, RELLIS-3D data, training, evaluation, export, inference.

Names are imported lazily so that ``Segmenter`` / ``OracleSegmenter`` can be used without torch
being imported first. See docs/segmentation.md.
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY: dict[str, str] = {
    "ERFNet": "hybridtrav.segmentation.erfnet",
    "GSCNN": "hybridtrav.segmentation.gscnn",
    "DualTaskLoss": "hybridtrav.segmentation.gscnn_loss",
    "RellisImageDataset": "hybridtrav.segmentation.dataset",
    "load_split": "hybridtrav.segmentation.dataset",
    "erfnet_class_weights": "hybridtrav.segmentation.class_weights",
    "iou_from_confusion": "hybridtrav.segmentation.metrics",
    "confusion_matrix": "hybridtrav.segmentation.metrics",
    "TrainConfig": "hybridtrav.segmentation.train_config",
    "export_model": "hybridtrav.segmentation.export",
    "export_module": "hybridtrav.segmentation.export",
    "Segmenter": "hybridtrav.segmentation.segmenter",
    "TorchScriptSegmenter": "hybridtrav.segmentation.segmenter",
    "OracleSegmenter": "hybridtrav.segmentation.segmenter",
    "NoSegmenter": "hybridtrav.segmentation.segmenter",
    "evaluate_segmenter": "hybridtrav.segmentation.evaluate",
}

__all__ = list(_LAZY)


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'hybridtrav.segmentation' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
