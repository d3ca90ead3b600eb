"""Check an exported model's class table against the ontology before anything uses its masks.

A model trained with another class list (another dataset's ids, an older ontology, a different
number of classes) still produces masks of plausible-looking ids; the map would then cost
terrain by the wrong class without any error. The metadata that ``export-model`` writes carries
the table, so a mismatch is refused at load with the first difference named.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hybridtrav.semantics.ontology import NUM_TRAIN_CLASSES, train_to_raw
from hybridtrav.segmentation.metrics import TRAIN_CLASS_NAMES

__all__ = ["check_class_table"]

_REQUIRED = (
    "model_name", "input_width", "input_height", "num_classes", "class_names", "train_to_raw"
)


def _first_difference(found: list, expected: list) -> str:
    for i, (a, b) in enumerate(zip(found, expected)):
        if a != b:
            return f"train id {i} is {a!r} in the model, {b!r} in the ontology"
    return f"the model has {len(found)} entries, the ontology {len(expected)}"


def check_class_table(meta: dict, path: str | Path) -> None:
    """ValueError naming the problem unless ``meta`` has the ontology's classes in its order."""
    missing = [key for key in _REQUIRED if key not in meta]
    if missing:
        raise ValueError(f"{path}: model metadata lacks {', '.join(missing)}")
    if meta["num_classes"] != NUM_TRAIN_CLASSES:
        raise ValueError(
            f"{path}: the model predicts {meta['num_classes']} classes, the ontology has "
            f"{NUM_TRAIN_CLASSES} training classes"
        )
    names = list(meta["class_names"])
    if names != list(TRAIN_CLASS_NAMES):
        raise ValueError(
            f"{path}: the model's class names do not match the ontology: "
            + _first_difference(names, list(TRAIN_CLASS_NAMES))
        )
    table = [int(v) for v in meta["train_to_raw"]]
    expected = train_to_raw(np.arange(NUM_TRAIN_CLASSES)).astype(int).tolist()
    if table != expected:
        raise ValueError(
            f"{path}: the model's train-id -> raw-id table does not match the ontology: "
            + _first_difference(table, expected)
        )
