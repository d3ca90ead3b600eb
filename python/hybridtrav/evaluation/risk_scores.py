"""Scores of one risk-mode map against the simulator's truth (issue 15, item 4; docs/risk.md).

Cell sets, as evaluation/worlds.py and docs/lethal.md define them:

* **LIDAR cells**: finite elevation (and, for the probability, a finite traversable_probability);
* **LIDAR+camera cells**: those the camera has seen in the oracle's run of the same drive (a finite
  semantic_cost): visibility is geometry, so every segmenter and both appearances of a seed are
  scored on the same cells;
* **LIDAR-only cells**: LIDAR cells without class evidence in *this* run (no class counts).

Truth at the cell centre (nearest node) from ``truth_of_world`` (the current definition of lethal).
Recall / false lethal as evaluation/worlds.py (margin 0.2 m); a layer marks a cell lethal at >= 1.
"""

from __future__ import annotations

import numpy as np

from hybridtrav.evaluation.calibration import reliability

MARGIN_M = 0.2


def _layer(grid, name: str) -> np.ndarray:
    return np.array(grid[name], dtype=np.float64)


def lidar_cells(grid) -> np.ndarray:
    return np.isfinite(_layer(grid, "elevation")) & np.isfinite(_layer(grid, "traversable_probability"))


def traversable_calibration(grid, on_grid: dict, bins: int = 10) -> dict:
    """Reliability of traversable_probability against 'truly not lethal' on every LIDAR cell."""
    seen = lidar_cells(grid)
    return reliability(_layer(grid, "traversable_probability")[seen], ~on_grid["lethal"].astype(bool)[seen], bins)


def semantic_calibration(grid, on_grid: dict, bins: int = 10) -> dict:
    """Reliability of semantic_confidence against 'semantic_class is the true class' on the cells with
    class evidence (finite semantic_class), with the share of cells whose class is right."""
    cls, confidence = _layer(grid, "semantic_class"), _layer(grid, "semantic_confidence")
    seen = np.isfinite(cls) & np.isfinite(confidence)
    right = cls[seen].astype(np.int64) == on_grid["class_id"][seen].astype(np.int64)
    result = reliability(np.clip(confidence[seen], 0.0, 1.0), right, bins)
    result["accuracy"] = float(right.mean()) if right.size else float("nan")
    return result


def lethal_scores(grid, on_grid: dict, layer: str, camera_seen: np.ndarray) -> dict:
    """Recall and false lethal of ``layer >= 1`` on the LIDAR and the LIDAR+camera cells."""
    from dataclasses import asdict

    from hybridtrav.evaluation.worlds import _dilate, score_cells

    margin = int(round(MARGIN_M / grid.resolution))
    lidar = np.isfinite(_layer(grid, "elevation")) & np.isfinite(_layer(grid, "geometric_cost"))
    with np.errstate(invalid="ignore"):
        map_lethal = lidar & (_layer(grid, layer) >= 1.0)
    true_lethal = on_grid["lethal"].astype(bool)
    near = _dilate(true_lethal, margin)
    return {"lidar": asdict(score_cells(map_lethal, true_lethal, near, lidar, margin)),
            "lidar_camera": asdict(score_cells(map_lethal, true_lethal, near, lidar & camera_seen, margin))}


def lidar_only_free(grid, evidence) -> dict:
    """Cells only the LIDAR saw (no class counts): how many, and how many read risk_cost 0 (free)."""
    total = np.zeros(grid.shape)
    for name in evidence.layers:
        if name.startswith("semantic_count_"):
            total += np.nan_to_num(_layer(evidence, name), nan=0.0)
    risk = _layer(grid, "risk_cost")
    only = np.isfinite(_layer(grid, "elevation")) & np.isfinite(risk) & (total <= 0)
    histogram, _ = np.histogram(np.clip(risk[only], 0.0, 1.0), bins=20, range=(0.0, 1.0))
    return {"cells": int(only.sum()), "free": int((only & (risk <= 0)).sum()),
            "min_risk_cost": float(risk[only].min()) if only.any() else float("nan"),
            "risk_cost_histogram": histogram.tolist()}


def plan_both(grid, pose, on_grid: dict, truth, config) -> dict:
    """The planner (planning/planner.py plan_on_grid, the configured lattice planner) from the robot to
    the same goal 15 m ahead (evaluation/worlds_planning.py), on fused_cost and on risk_cost: each
    plan's status, length, points on truly lethal cells and cost over the true-map optimum."""
    from hybridtrav.evaluation.worlds_planning import footprint_planner, plan_world

    base = footprint_planner(config)
    rows = {}
    for layer in ("fused_cost", "risk_cost"):
        def plan(g, _layer_name, start, goal, layer=layer):
            return base(g, layer, start, goal)  # plan_world names fused_cost; this plans on ``layer``

        plan.settings = base.settings
        rows[layer] = plan_world(grid, pose, on_grid, truth, config, plan)
    return rows
