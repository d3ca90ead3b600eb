"""Scoring a cost map against the simulator's ground truth and the real RELLIS-3D labels.

Definitions (used by the demo, the tests and RESULTS.md):
- **observed** cells: cells of the map seen by both sensors, i.e. with a known geometric cost (LIDAR)
  and a known semantic cost (camera). Water, rubble or a puddle look like flat ground to the LIDAR,
  so the hybrid map can only be judged where the camera has seen the ground too; the LIDAR covers
  the whole 360 degrees, the camera a 38 degree wedge;
- **true obstacle** cells: observed cells whose centre is lethal in the simulator's truth
  (`ground_truth.npz`: an obstacle class, or true slope/step beyond the robot's limits);
- **true free** cells: observed cells farther than ``margin`` metres from every truly lethal node
  (the band around an obstacle is neither: a 0.1 m cell straddling a tree trunk's edge is both);
- **coverage**: share of true obstacle cells that the map marks lethal (fused cost >= 1), counting
  a cell as covered when a lethal map cell lies within ``margin`` of it (the same tolerance);
- **false lethal**: share of true free cells that the map marks lethal.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hybridtrav.layers import FUSED_COST, GEOMETRIC_COST, SEMANTIC_COST


@dataclass
class GroundTruth:
    """The simulator's truth rasters on their node lattice (row = y), with origin and resolution."""

    lethal: np.ndarray
    height: np.ndarray
    class_id: np.ndarray
    origin: tuple[float, float]
    resolution: float

    @classmethod
    def load(cls, path: str | Path) -> "GroundTruth":
        with np.load(path, allow_pickle=False) as data:
            return cls(lethal=data["lethal"].astype(bool), height=data["height"], class_id=data["class_id"],
                       origin=(float(data["origin"][0]), float(data["origin"][1])),
                       resolution=float(data["resolution"]))

    def class_id_obstacle(self) -> np.ndarray:
        """Nodes whose true class is lethal by the cost table (obstacles), whatever the geometry."""
        from hybridtrav.semantics.costs import default_cost_table

        lookup = default_cost_table().cost_lookup()
        return lookup[self.class_id] >= 1.0

    def sample(self, raster: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """Nearest-node values of ``raster`` at positions (x, y)."""
        col = np.clip(np.rint((x - self.origin[0]) / self.resolution).astype(int), 0, raster.shape[1] - 1)
        row = np.clip(np.rint((y - self.origin[1]) / self.resolution).astype(int), 0, raster.shape[0] - 1)
        return raster[row, col]


def cell_centres(grid) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) arrays of the cell centres of a GridMap, shaped like its layers."""
    rows, cols = grid.shape
    x0, y0 = grid.position_of(0, 0)
    xs = x0 + grid.resolution * np.arange(cols)
    ys = y0 + grid.resolution * np.arange(rows)
    return np.meshgrid(xs, ys)


def _dilate(mask: np.ndarray, cells: int) -> np.ndarray:
    if cells <= 0:
        return mask
    import cv2

    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * cells + 1, 2 * cells + 1))
    return cv2.dilate(mask.astype(np.uint8), kernel).astype(bool)


@dataclass
class LethalScore:
    """Coverage of true obstacles and false lethal share on true free ground (see the module docstring)."""

    observed: int
    obstacle_cells: int
    free_cells: int
    coverage: float
    false_lethal: float


def score_lethal(grid, truth: GroundTruth, layer: str = FUSED_COST, margin: float = 0.2,
                 observed_layers: tuple[str, ...] = (GEOMETRIC_COST, SEMANTIC_COST)) -> LethalScore:
    """Score the map's lethal cells against the truth (definitions in the module docstring)."""
    x, y = cell_centres(grid)
    cost = np.array(grid[layer])
    observed = np.isfinite(cost)
    for name in observed_layers:
        observed &= np.isfinite(np.array(grid[name]))
    map_lethal = observed & (cost >= 1.0)
    cells = int(round(margin / grid.resolution))
    true_lethal = truth.sample(truth.lethal, x, y)
    near_true = truth.sample(_dilate(truth.lethal, int(round(margin / truth.resolution))), x, y)
    obstacle = observed & true_lethal
    free = observed & ~near_true
    covered = obstacle & _dilate(map_lethal, cells)
    return LethalScore(
        observed=int(observed.sum()), obstacle_cells=int(obstacle.sum()), free_cells=int(free.sum()),
        coverage=float(covered.sum() / max(obstacle.sum(), 1)),
        false_lethal=float((free & map_lethal).sum() / max(free.sum(), 1)),
    )


def path_crosses_lethal(path_xy: np.ndarray, truth: GroundTruth) -> int:
    """Number of path points that lie on a truly lethal node."""
    return int(truth.sample(truth.lethal, path_xy[:, 0], path_xy[:, 1]).sum())


def run_report(summary, path, goal, truth: GroundTruth) -> tuple[dict, LethalScore, int | None]:
    """The demo's ``evaluation.json`` of a run (RunSummary, PlanOutcome or None, goal) against the truth,
    with the score and the path's points on true lethal cells (None without a path). ``plan_status``
    and ``plan_message`` say why when there is no path."""
    score = score_lethal(summary.last.grid, truth)
    planned = path is not None and path.ok
    crossings = path_crosses_lethal(path.positions, truth) if planned else None
    report = {"frames": summary.frames, "frames_per_second": summary.frames / summary.wall_time,
              "stage_ms": {k: 1000 * v for k, v in summary.stage_times.items()},
              "lethal_coverage": score.coverage, "false_lethal": score.false_lethal,
              "observed_cells": score.observed, "obstacle_cells": score.obstacle_cells,
              "path_length_m": path.length if planned else None,
              "plan_status": path.status if path is not None else "not_planned",
              "plan_message": path.message if path is not None else "no frame was processed",
              "path_points_on_true_lethal": crossings, "goal": list(goal) if goal is not None else None}
    return report, score, crossings
