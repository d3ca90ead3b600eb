"""Planning on simulated worlds nobody tuned for (seeds 5, 17, 29; 30 frames, oracle segmenter).

On each, the run's own planning step (pipeline.runner.plan_ahead: goal 15 m ahead of the robot body,
footprint lattice planner on the fused cost) either returns a path with no pose on a truly lethal
node (evaluation/scoring.py path_crosses_lethal, the figure of evaluation.json) and no cell the map
itself marks lethal, or says why there is none.
"""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
from hybridtrav.evaluation.scoring import GroundTruth, path_crosses_lethal
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.pipeline.runner import plan_ahead, run_frames

STATUSES = {"start_blocked", "goal_blocked", "goal_enclosed", "budget_exhausted"}


@pytest.mark.parametrize("seed", [5, 17, 29])
def test_plan_never_crosses_true_lethal_or_says_why(seed, tmp_path):
    from hybridtrav.sim import SimConfig, simulate_sequence

    folder = tmp_path / f"world{seed}"
    simulate_sequence(folder, SimConfig(seed=seed, frames=30))
    config = load_pipeline_config(overrides={"segmentation": {"kind": "oracle"}}, use_environment=False)
    summary = run_frames(Rellis3DSequence(folder), Pipeline(config))
    assert summary.frames == 30
    path, goal = plan_ahead(summary.last, config, 15.0)
    print(f"world {seed}: {path.summary()}")  # shown with pytest -s: the per-world figure for the report
    if path.ok:
        assert path_crosses_lethal(path.positions, GroundTruth.load(folder / "ground_truth.npz")) == 0
        fused = np.array(summary.last.grid["fused_cost"])
        assert not np.any(fused[path.cells[:, 0], path.cells[:, 1]] >= 1.0)
        assert path.length > 5.0 and goal is not None
    else:
        assert path.status in STATUSES and path.message, (path.status, path.message)
