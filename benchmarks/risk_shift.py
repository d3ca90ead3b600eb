"""Eq. 5 against `risk` on the real RELLIS-3D frame (issue 15, item 4; docs/risk.md, "appearance shift").

The frame (sequence 00000, frame 104; /work/shared/data/rellis3d_sample) is run through the pipeline
in fusion mode risk (fused_cost = eq. 5 in the same map) with the oracle (the label image) and the
shipped ERFNet. Truth per map cell: the majority label of the labelled Ouster returns in it; a cell is
truly lethal when that class costs 1 (docs/lethal.md rule 1: real data has no geometric truth), truly
free when labelled, not lethal and farther than 0.2 m from every lethal cell. Cells scored: those with
a labelled return and a known geometric cost (LIDAR), and those of them the camera saw in the oracle's
run (LIDAR+camera). No path: a single frame has no goal on a true cost map.
Writes benchmarks/results/risk_shift_rellis.json.
    PYTHONPATH=python nice -n 10 python benchmarks/risk_shift.py
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
SAMPLE = Path(os.environ.get("HYBRIDTRAV_RELLIS_SAMPLE", "/work/shared/data/rellis3d_sample"))
OUT = HERE / "results" / "risk_shift_rellis.json"
MARGIN_M = 0.2


def run_frame(segmenter: str):
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.pipeline.pipeline import Pipeline

    config = load_pipeline_config(None, {"segmentation": {"kind": segmenter}, "fusion": {"mode": "risk"}},
                                  use_environment=False)
    pipeline = Pipeline(config)
    frame = Rellis3DSequence(SAMPLE)[0]
    for _ in range(2):  # as tests/python/semantics/test_class_counts.py
        result = pipeline.process(frame)
    return result.grid, result.T_map_lidar


def label_truth(grid, T_map_lidar) -> tuple[np.ndarray, np.ndarray]:
    """(labelled, lethal) per map cell from the majority label of the Ouster returns."""
    from hybridtrav.datasets.rellis3d import read_ouster_bin, read_point_labels
    from hybridtrav.semantics.costs import default_cost_table

    points = read_ouster_bin(SAMPLE / "000104.bin")
    labels = read_point_labels(SAMPLE / "000104.label")
    keep = np.any(points[:, :3] != 0, axis=1) & (labels != 0)
    xyz = points[keep, :3] @ T_map_lidar[:3, :3].T + T_map_lidar[:3, 3]
    x0, y0 = grid.position_of(0, 0)
    col = np.floor((xyz[:, 0] - x0) / grid.resolution + 0.5).astype(int)
    row = np.floor((xyz[:, 1] - y0) / grid.resolution + 0.5).astype(int)
    inside = (col >= 0) & (col < grid.shape[1]) & (row >= 0) & (row < grid.shape[0])
    votes = np.zeros((*grid.shape, 256), np.int32)
    np.add.at(votes, (row[inside], col[inside], labels[keep][inside].astype(np.int64) & 255), 1)
    labelled = votes.sum(axis=2) > 0
    lookup = np.nan_to_num(default_cost_table().cost_lookup(), nan=0.0)
    return labelled, labelled & (lookup[votes.argmax(axis=2)] >= 1.0)


def main() -> None:
    from hybridtrav.evaluation.worlds import _dilate, score_cells

    rows, camera_seen = [], None
    for segmenter in ("oracle", "torchscript"):
        grid, pose = run_frame(segmenter)
        labelled, lethal = label_truth(grid, pose)
        if camera_seen is None:
            camera_seen = np.isfinite(np.array(grid["semantic_cost"]))
        margin = int(round(MARGIN_M / grid.resolution))
        near = _dilate(lethal, margin) | ~labelled  # unlabelled cells are never "truly free"
        lidar = labelled & np.isfinite(np.array(grid["geometric_cost"]))
        row = {"segmenter": segmenter}
        for layer in ("fused_cost", "risk_cost"):
            with np.errstate(invalid="ignore"):
                map_lethal = lidar & (np.array(grid[layer]) >= 1.0)
            row[layer] = {name: score_cells(map_lethal, lethal, near, cells, margin).__dict__
                          for name, cells in (("lidar", lidar), ("lidar_camera", lidar & camera_seen))}
            s = row[layer]["lidar_camera"]
            print(f"RELLIS {segmenter} {layer}: L+C recall {s['recall']:.3f} false lethal {s['false_lethal']:.4f} "
                  f"({s['obstacle_cells']} obstacle, {s['free_cells']} free cells)", flush=True)
        rows.append(row)
    OUT.write_text(json.dumps({"frame": "RELLIS-3D 00000/000104", "rows": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
