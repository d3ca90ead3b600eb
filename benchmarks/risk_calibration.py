"""Calibration and appearance shift of the risk layers on simulated worlds (issue 15, item 4; docs/risk.md).

Per seed: a 40-frame drive (default appearance; ``--shift`` seeds also with ``--appearance shift``:
same LIDAR, poses and labels, other images), cached under /tmp/hybridtrav_calib
(evaluation/calibration.py); replayed in fusion mode ``risk`` (eq. 5's fused_cost is in the same map,
unchanged) with the oracle and the shipped ERFNet (class probabilities cached per image; with its
measured confusion, config/class_confusion_erfnet_demo.yaml, and on the shift seeds also without it:
``torchscript_raw``). Scored on
the last map (evaluation/risk_scores.py): the reliability of traversable_probability on every LIDAR
cell and of semantic_confidence on the cells with class evidence; recall / false lethal of
fused_cost >= 1 and risk_cost >= 1 on the LIDAR and the LIDAR+camera cells; LIDAR-only cells that
read free; the planner's path on fused_cost and on risk_cost to the same goal, its points on truly
lethal cells. Training seeds tune (risk_prior.py); held-out seeds are only reported.
Writes benchmarks/results/risk_calibration_detail.json (one row per seed, appearance, segmenter).
    PYTHONPATH=python nice -n 10 python benchmarks/risk_calibration.py
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

TRAIN_SEEDS = (101, 102, 103, 104)
HELDOUT_SEEDS = (131, 137, 139, 149)
SHIFT_SEEDS = (131, 137, 139, 149)
DETAIL = Path(__file__).resolve().parent / "results" / "risk_calibration_detail.json"


def score_run(grid, evidence, pose, config, on_grid, truth, camera_seen) -> dict:
    from hybridtrav.evaluation import risk_scores as S

    return {"traversable_probability": S.traversable_calibration(grid, on_grid),
            "semantic_confidence": S.semantic_calibration(grid, on_grid),
            "fused_cost": S.lethal_scores(grid, on_grid, "fused_cost", camera_seen),
            "risk_cost": S.lethal_scores(grid, on_grid, "risk_cost", camera_seen),
            "lidar_only": S.lidar_only_free(grid, evidence),
            "plan": S.plan_both(grid, pose, on_grid, truth, config)}


def evaluate_seed(seed: int, frames: int, runs: list[tuple[str, str]], split: str) -> list[dict]:
    """``runs``: (appearance, segmenter) pairs; the oracle on the default drive always runs first
    (camera visibility)."""
    from hybridtrav.evaluation.calibration import drive_for, run_risk_drive
    from hybridtrav.evaluation.worlds import truth_of_world, truth_on_grid

    truth = truth_of_world(seed)
    rows, camera_seen, on_grid = [], None, None
    for appearance, segmenter in [("default", "oracle")] + [r for r in runs if r != ("default", "oracle")]:
        started = time.perf_counter()
        raw = segmenter == "torchscript_raw"  # the network's softmax as it is, without its measured confusion
        grid, evidence, pose, config = run_risk_drive(drive_for(seed, frames, appearance),
                                                      "torchscript" if raw else segmenter, confusion=not raw)
        if camera_seen is None:
            camera_seen = np.isfinite(np.array(grid["semantic_cost"]))
            on_grid = truth_on_grid(truth, grid)
        if (appearance, segmenter) not in runs:
            continue
        row = {"seed": seed, "split": split, "appearance": appearance, "segmenter": segmenter, "frames": frames}
        row.update(score_run(grid, evidence, pose, config, on_grid, truth, camera_seen))
        row["seconds"] = time.perf_counter() - started
        rows.append(row)
        t, r, f = row["traversable_probability"], row["risk_cost"]["lidar"], row["fused_cost"]["lidar"]
        print(f"seed {seed} {split} {appearance} {segmenter}: ECE {t['ece']:.4f} ({t['cells']} cells); semantic ECE "
              f"{row['semantic_confidence']['ece']:.4f}; LIDAR recall eq5 {f['recall']:.3f} risk {r['recall']:.3f}, "
              f"false lethal eq5 {f['false_lethal']:.4f} risk {r['false_lethal']:.4f}", flush=True)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--train", type=int, nargs="*", default=list(TRAIN_SEEDS))
    parser.add_argument("--heldout", type=int, nargs="*", default=list(HELDOUT_SEEDS))
    parser.add_argument("--shift", type=int, nargs="*", default=list(SHIFT_SEEDS))
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--out", type=Path, default=DETAIL)
    args = parser.parse_args()
    rows = []
    for seed in dict.fromkeys(args.train + args.heldout + args.shift):
        split = "train" if seed in args.train else "heldout"
        runs = [("default", "oracle"), ("default", "torchscript")] if seed in args.train + args.heldout else []
        runs += [("shift", "torchscript")] if seed in args.shift else []
        if seed in args.shift:  # eq. 5 and risk without the confusion, beside: default and shifted
            runs += [("default", "torchscript_raw"), ("shift", "torchscript_raw")]
        rows += evaluate_seed(seed, args.frames, runs, split)
    args.out.write_text(json.dumps({"frames": args.frames, "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
