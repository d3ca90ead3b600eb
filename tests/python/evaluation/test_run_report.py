"""evaluation.json: the plan's status and message beside its length, with and without a path."""

from __future__ import annotations

import types

import numpy as np

from hybridtrav import _core
from hybridtrav.evaluation.scoring import GroundTruth, run_report
from hybridtrav.pipeline.runner import _plan_title
from hybridtrav.planning.planner import PlanOutcome


def _summary():
    grid = _core.GridMap(length=(4.0, 4.0), resolution=0.1, center=(0.0, 0.0))
    for name in ("geometric_cost", "semantic_cost", "fused_cost"):
        grid.add_layer(name, 0.1)
    last = types.SimpleNamespace(grid=grid)
    return types.SimpleNamespace(frames=3, wall_time=1.5, stage_times={"load": 0.01}, last=last)


def _truth(lethal_column=None):
    lethal = np.zeros((41, 41), dtype=bool)
    if lethal_column is not None:
        lethal[:, lethal_column] = True
    return GroundTruth(lethal=lethal, height=np.zeros((41, 41)), class_id=np.zeros((41, 41), dtype=np.int32),
                       origin=(-2.0, -2.0), resolution=0.1)


def test_a_path_is_reported_with_its_length_and_crossings():
    poses = np.array([[-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    path = PlanOutcome("success", "path of 2 m found", poses=poses, length=2.0, cost=2.0)
    report, _, crossings = run_report(_summary(), path, (1.0, 0.0), _truth(lethal_column=20))  # x = 0 is lethal
    assert report["plan_status"] == "success" and report["path_length_m"] == 2.0
    assert crossings == 1 and report["path_points_on_true_lethal"] == 1
    assert report["goal"] == [1.0, 0.0]
    assert _plan_title(path) == "planned path (2.0 m)"


def test_no_path_says_why():
    path = PlanOutcome("start_blocked", "start pose (0, 0, 0) is blocked: a cell under the footprint is lethal",
                       block_reason="lethal_cell")
    report, _, crossings = run_report(_summary(), path, (1.0, 0.0), _truth())
    assert report["path_length_m"] is None and crossings is None
    assert report["plan_status"] == "start_blocked"
    assert "is blocked" in report["plan_message"]
    assert _plan_title(path) == "no path: start blocked (lethal cell)"
    assert "planned path" not in _plan_title(PlanOutcome("goal_enclosed", "walled off"))
    assert _plan_title(None) == "no path planned"
    report, _, _ = run_report(_summary(), None, None, _truth())
    assert report["plan_status"] == "not_planned" and report["goal"] is None
