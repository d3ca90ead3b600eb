"""Calibration of traversable_probability on held-out simulated worlds (issue 15; docs/risk.md).

For each seed: simulate a 40-frame drive (the simulator's default path and sensors), run the pipeline in
fusion mode `risk`, and score the last map on every cell the LIDAR saw (finite elevation and risk layers)
against the simulator's truth at the cell centre (ground_truth.npz `lethal`): a reliability diagram of
traversable_probability (10 equal-width bins) and its expected calibration error, and lethal recall /
false lethal of fused_cost (eq. 5) and risk_cost (>= 1), all on the LIDAR-seen cells (margin 0.2 m as in
evaluation/scoring.py). Writes benchmarks/results/risk_calibration.json.
    PYTHONPATH=python nice -n 10 python benchmarks/risk_calibration.py --seeds 101 102 --segmenter torchscript
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
from hybridtrav.evaluation.scoring import GroundTruth, cell_centres, score_lethal
from hybridtrav.layers import ELEVATION, FUSED_COST, RISK_COST, TRAVERSABLE_PROBABILITY
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.pipeline.runner import run_frames

BINS = 10


def reliability(probability: np.ndarray, safe: np.ndarray) -> dict:
    edges = np.linspace(0.0, 1.0, BINS + 1)
    index = np.clip(np.digitize(probability, edges) - 1, 0, BINS - 1)
    rows, ece = [], 0.0
    for b in range(BINS):
        inside = index == b
        n = int(inside.sum())
        if not n:
            continue
        mean_p, frequency = float(probability[inside].mean()), float(safe[inside].mean())
        ece += n / len(probability) * abs(mean_p - frequency)
        rows.append({"bin": [float(edges[b]), float(edges[b + 1])], "cells": n, "mean_probability": mean_p,
                     "observed_traversable": frequency})
    return {"ece": ece, "cells": int(len(probability)), "bins": rows}


def score_world(seed: int, segmenter: str, frames: int, work: Path) -> dict:
    from hybridtrav.sim import SimConfig, simulate_sequence

    folder = work / f"seed{seed}"
    simulate_sequence(folder, SimConfig(seed=seed, frames=frames))
    config = load_pipeline_config(overrides={"segmentation": {"kind": segmenter}, "fusion": {"mode": "risk"}},
                                  use_environment=False)
    grid = run_frames(Rellis3DSequence(folder), Pipeline(config)).last.grid
    truth = GroundTruth.load(folder / "ground_truth.npz")
    x, y = cell_centres(grid)
    probability = np.array(grid[TRAVERSABLE_PROBABILITY])
    seen = np.isfinite(np.array(grid[ELEVATION])) & np.isfinite(probability)
    safe = ~truth.sample(truth.lethal, x, y)
    result = {"seed": seed, "segmenter": segmenter, "frames": frames,
              "reliability": reliability(probability[seen], safe[seen].astype(float))}
    for layer in (FUSED_COST, RISK_COST):
        score = score_lethal(grid, truth, layer=layer, observed_layers=(ELEVATION,))
        result[layer] = {"lethal_recall": score.coverage, "false_lethal": score.false_lethal,
                         "obstacle_cells": score.obstacle_cells, "free_cells": score.free_cells}
    return result


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument("--segmenter", default="torchscript", choices=["torchscript", "oracle", "none"])
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--out", type=Path, default=Path(__file__).parent / "results" / "risk_calibration.json")
    args = parser.parse_args()
    results = []
    with tempfile.TemporaryDirectory() as work:
        for seed in args.seeds:
            results.append(score_world(seed, args.segmenter, args.frames, Path(work)))
            r = results[-1]
            print(f"seed {seed}: ECE {r['reliability']['ece']:.4f} over {r['reliability']['cells']} cells; "
                  f"eq5 recall {r[FUSED_COST]['lethal_recall']:.3f} false {r[FUSED_COST]['false_lethal']:.3f}; "
                  f"risk recall {r[RISK_COST]['lethal_recall']:.3f} false {r[RISK_COST]['false_lethal']:.3f}", flush=True)
    previous = json.loads(args.out.read_text()) if args.out.is_file() else {}
    previous[args.segmenter] = results
    args.out.write_text(json.dumps(previous, indent=1) + "\n")


if __name__ == "__main__":
    main()
