"""The shipped ERFNet's measured confusion on the calibration training worlds (docs/risk.md, "segmenter
calibration"): config/class_confusion_erfnet_demo.yaml.

The risk fusion took the network's softmax as calibrated; on the training worlds it is not (cells whose
fused lethal-class mass is 0.76 are truly lethal 2 % of the time). For each training seed (101-104, a
40-frame drive, evaluation/calibration.py), the network's decayed class counts of every cell the camera
saw are compared with the true class at the cell centre: N[j, k] = sum over cells of (share of class j
in the cell's counts) * [true class = k]; M = (N + kappa I) / (row sums + kappa), kappa = 1 (a class
the network rarely says keeps most of its own mass). Cells whose true class has no cost are skipped.
    PYTHONPATH=python nice -n 10 python benchmarks/risk_confusion.py [--seeds ...] [--write]
"""

from __future__ import annotations

import argparse
import hashlib
from pathlib import Path

import numpy as np

TRAIN_SEEDS = (101, 102, 103, 104)
KAPPA = 1.0
OUT = Path(__file__).resolve().parents[1] / "python" / "hybridtrav" / "config" / "class_confusion_erfnet_demo.yaml"


def confusion_counts(seed: int, class_ids: list[int], frames: int = 40) -> np.ndarray:
    from hybridtrav.evaluation.calibration import drive_for, run_risk_drive
    from hybridtrav.evaluation.worlds import truth_of_world, truth_on_grid

    grid, evidence, _, _ = run_risk_drive(drive_for(seed, frames), "torchscript", confusion=False)
    truth = truth_on_grid(truth_of_world(seed), grid)["class_id"].astype(np.int64)
    counts = np.stack([np.nan_to_num(np.array(evidence[f"semantic_count_{i}"]), nan=0.0)
                       if f"semantic_count_{i}" in evidence else np.zeros(grid.shape) for i in class_ids], -1)
    total = counts.sum(-1)
    index = {raw: k for k, raw in enumerate(class_ids)}
    true_k = np.vectorize(lambda raw: index.get(int(raw), -1))(truth)
    cells = (total > 0) & (true_k >= 0)
    shares = counts[cells] / total[cells, None]
    n = np.zeros((len(class_ids), len(class_ids)))
    np.add.at(n.T, true_k[cells], shares)  # n[j, k] += share_j for the cell's true class k
    return n


def main() -> None:
    from hybridtrav.pipeline.build import demo_model_path
    from hybridtrav.semantics.costs import default_cost_table
    from hybridtrav.semantics.risk import counted_class_ids

    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, nargs="+", default=list(TRAIN_SEEDS))
    parser.add_argument("--write", action="store_true")
    args = parser.parse_args()
    ids = counted_class_ids(default_cost_table())
    n = sum(confusion_counts(seed, ids) for seed in args.seeds)
    m = (n + KAPPA * np.eye(len(ids))) / (n.sum(axis=1, keepdims=True) + KAPPA)
    digest = hashlib.sha1(demo_model_path().read_bytes()).hexdigest()
    lines = ["# P(true class | the shipped ERFNet says class j) on the calibration training worlds",
             f"# {', '.join(map(str, args.seeds))} (benchmarks/risk_confusion.py; docs/risk.md). Rows: the class said, columns: the",
             "# true class, in the order of `classes` (raw ids). Applies only to the model file with this sha1.",
             f"model_sha1: {digest}", f"classes: {ids}", "said_cells: [" + ", ".join(f"{v:.0f}" for v in n.sum(1)) + "]",
             "matrix:"]
    lines += ["  - [" + ", ".join(f"{v:.5f}" for v in row) + "]" for row in m]
    text = "\n".join(lines) + "\n"
    if args.write:
        OUT.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
