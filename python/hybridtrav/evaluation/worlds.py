"""Multi-world evaluation: the pipeline on simulated worlds it was never tuned on, scored against the truth.

For every world seed, one 60-frame drive is simulated once and cached on disk (``cache_dir``, under
/tmp by default); every segmenter (``oracle``, ``torchscript`` = the shipped ERFNet, ``none`` =
geometry only) replays the *same* sequence. The truth is recomputed from the world with the current
definition of lethal (``docs/lethal.md``, ``sim/ground_truth.py``) for the robot the pipeline uses,
so cached sequences stay valid when that definition changes.

Scores on the last frame's map (all on the same cells for every segmenter of a world):

* **cells seen by the LIDAR**: map cells with a known geometric cost; **cells seen by LIDAR and
  camera**: those of them that the camera has seen (a known semantic cost in the oracle's run, or
  the first camera run's: visibility is a matter of geometry, not of the segmenter);
* **recall** (true-obstacle recall): share of truly lethal cells with a map-lethal cell (fused cost
  >= 1) within ``margin``; **false lethal**: share of true free cells (farther than ``margin`` from
  every truly lethal node) that the map marks lethal (``evaluation.py``'s definitions);
* **miss kinds** on the LIDAR + camera cells (``evaluation/worlds_misses.py``): lethal by class, by
  a step whose lethal part the map never saw, by a step it saw, by slope, each with the median
  excess of the truth over its limit (reported only; the recall counts every miss);
* **misses** by ``true class/truth cause`` (cause: ``class`` = lethal by its class, ``step``,
  ``slope``) and **false lethal** by ``true class/map cause`` (``semantic``, ``step``, ``slope``,
  ``roughness``), counted on the LIDAR cells;
* **planning** (``evaluation/worlds_planning.py``): from the robot to a goal 15 m ahead chosen on the
  true cost map among cells the LIDAR has seen; success, path points on true lethal cells, and the
  planned path's cost on the true map over the optimal true-map path's cost.
"""

from __future__ import annotations

import logging
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from hybridtrav.evaluation.worlds_drives import (  # noqa: F401  (re-exported)
    DEFAULT_CACHE, SEGMENTERS, CachingSegmenter, cached_masks, run_drive, segmenter_for, sequence_for,
    truth_of_world, world_truth)

log = logging.getLogger(__name__)

# Seeds of record (never 0, the demo's world). The investigation seeds were looked at while fixing
# the definition of lethal (docs/lethal.md). The first held-out seeds were held out until the run of
# 2026-12-16 and looked at afterwards (session 3, planning failures); the session-3 fresh ones were
# simulated and scored once after the session-3 changes (and looked at in session 4: world 113's
# plan). The session-4 held-out seeds were simulated (drives and ERFNet masks, nothing scored) at
# the start of session 4 and scored once, in its final run (the risk work's seeds 101-104, 131,
# 137, 139, 149 are not among them); looked at since (world 151's plan). The session-6 held-out
# seeds were simulated at the start of session 6 and scored once, in its final run (nothing of the
# map changed in session 6).
INVESTIGATION_SEEDS = (11, 23, 37, 41)
FIRST_HELDOUT_SEEDS = (5, 17, 29, 53, 61, 73)
FRESH_HELDOUT_SEEDS = (83, 89, 97, 107, 113, 127)
SESSION4_HELDOUT_SEEDS = (151, 157, 163, 167, 173, 179)
SESSION6_HELDOUT_SEEDS = (191, 193, 197, 199, 211, 223)
HELDOUT_SEEDS = FIRST_HELDOUT_SEEDS + FRESH_HELDOUT_SEEDS + SESSION4_HELDOUT_SEEDS + SESSION6_HELDOUT_SEEDS
ALL_SEEDS = INVESTIGATION_SEEDS + HELDOUT_SEEDS
SEED_GROUPS = {"investigation": INVESTIGATION_SEEDS, "held-out 12-16 (seen since)": FIRST_HELDOUT_SEEDS,
               "held-out 12-17 (seen since)": FRESH_HELDOUT_SEEDS,
               "held-out session 4 (seen since)": SESSION4_HELDOUT_SEEDS,
               "fresh held-out": SESSION6_HELDOUT_SEEDS}
QUICK_SEEDS = (11, 23)


@dataclass
class CellScore:
    """Recall of true obstacles and false lethal share on one set of cells."""

    cells: int
    obstacle_cells: int
    free_cells: int
    recall: float
    false_lethal: float


@dataclass
class WorldRow:
    """One world with one segmenter: scores on both cell sets, the miss breakdown and the plan."""

    seed: int
    segmenter: str
    heldout: bool
    lidar: CellScore
    lidar_camera: CellScore
    misses: dict[str, int] = field(default_factory=dict)
    false_lethal_causes: dict[str, int] = field(default_factory=dict)
    miss_kinds: dict = field(default_factory=dict)  # worlds_misses.classify_misses on the L+C cells
    plan: dict = field(default_factory=dict)
    seconds: float = 0.0
    group: str = ""  # the seed group it belongs to (SEED_GROUPS), "" for none


def truth_on_grid(truth, grid, heights: Optional[np.ndarray] = None) -> dict[str, np.ndarray]:
    """The truth rasters at the map's cell centres (nearest node): lethal, cost, class id, cause (0 free,
    1 class, 2 step, 3 slope), step (m), slope (deg) and, with the world's node ``heights``, height."""
    from hybridtrav.evaluation.scoring import cell_centres

    x, y = cell_centres(grid)
    rows, cols = truth.cost.shape
    col = np.clip(np.rint((x - truth.origin[0]) / truth.resolution).astype(int), 0, cols - 1)
    row = np.clip(np.rint((y - truth.origin[1]) / truth.resolution).astype(int), 0, rows - 1)
    limits = truth.limits
    cause = np.where(truth.semantic_cost >= 1.0, 1, np.where(truth.step_m > limits.max_step_m, 2,
                     np.where(truth.slope_deg > limits.max_slope_deg, 3, 0)))
    out = {"lethal": truth.lethal[row, col], "cost": truth.cost[row, col], "class_id": truth.class_id[row, col],
           "cause": cause[row, col], "step": truth.step_m[row, col], "slope": truth.slope_deg[row, col],
           "row": row, "col": col}
    if heights is not None:
        out["height"] = np.asarray(heights)[row, col]
    return out


def _dilate(mask: np.ndarray, cells: int) -> np.ndarray:
    from hybridtrav.evaluation.scoring import _dilate as dilate

    return dilate(mask, cells)


def score_cells(map_lethal: np.ndarray, true_lethal: np.ndarray, near_true: np.ndarray, cells: np.ndarray,
                margin_cells: int) -> CellScore:
    """Recall and false lethal on the boolean set ``cells`` (see the module docstring)."""
    obstacle = cells & true_lethal
    free = cells & ~near_true
    covered = obstacle & _dilate(map_lethal, margin_cells)
    n_obstacle, n_free = int(obstacle.sum()), int(free.sum())
    return CellScore(cells=int(cells.sum()), obstacle_cells=n_obstacle, free_cells=n_free,
                     recall=float(covered.sum() / n_obstacle) if n_obstacle else float("nan"),
                     false_lethal=float((free & map_lethal).sum() / n_free) if n_free else float("nan"))


_TRUTH_CAUSES = {1: "class", 2: "step", 3: "slope"}


def _class_name(raw_id: int) -> str:
    from hybridtrav.semantics.ontology import by_raw_id

    try:
        return by_raw_id(int(raw_id)).name
    except (KeyError, ValueError):
        return f"id{int(raw_id)}"


def _count(keys: np.ndarray, labels: np.ndarray) -> dict[str, int]:
    out: dict[str, int] = {}
    for cls, lab in zip(keys.tolist(), labels.tolist()):
        name = f"{_class_name(cls)}/{lab}"
        out[name] = out.get(name, 0) + 1
    return dict(sorted(out.items(), key=lambda kv: -kv[1]))


def map_causes(grid, geometric) -> np.ndarray:
    """Why each map cell is lethal: 'semantic', 'step', 'slope', 'roughness' (first that holds) or ''."""
    with np.errstate(invalid="ignore"):
        tests = (("semantic", np.array(grid["semantic_cost"]) >= 1.0),
                 ("step", np.array(grid["step_height"]) > geometric.critical_step),
                 ("slope", np.array(grid["slope"]) > geometric.critical_slope),
                 ("roughness", np.array(grid["roughness"]) > geometric.critical_roughness))
    cause = np.full(grid.shape, "", dtype=object)
    for name, mask in reversed(tests):
        cause[mask] = name
    return cause


def score_world(grid, on_grid: dict, camera_seen: np.ndarray, geometric, margin: float = 0.2,
                limits=None) -> dict:
    """Both cell sets' scores plus the miss and false-lethal breakdowns (on the LIDAR cells) and, when
    ``on_grid`` has the true heights and ``limits`` (the truth's RobotLimits) is given, the miss kinds
    on the LIDAR + camera cells."""
    margin_cells = int(round(margin / grid.resolution))
    fused = np.array(grid["fused_cost"])
    lidar = np.isfinite(np.array(grid["geometric_cost"]))
    with np.errstate(invalid="ignore"):
        map_lethal = lidar & (fused >= 1.0)
    true_lethal = on_grid["lethal"]
    near = _dilate(true_lethal, margin_cells)
    scores = {"lidar": score_cells(map_lethal, true_lethal, near, lidar, margin_cells),
              "lidar_camera": score_cells(map_lethal, true_lethal, near, lidar & camera_seen, margin_cells)}
    missed = lidar & true_lethal & ~_dilate(map_lethal, margin_cells)
    false = lidar & ~near & map_lethal
    causes = map_causes(grid, geometric)
    scores["misses"] = _count(on_grid["class_id"][missed],
                              np.vectorize(_TRUTH_CAUSES.get)(on_grid["cause"][missed]) if missed.any() else np.array([]))
    scores["false_lethal_causes"] = _count(on_grid["class_id"][false], causes[false])
    if "height" in on_grid and limits is not None:
        from hybridtrav.evaluation.worlds_misses import classify_misses
        from hybridtrav.sim.ground_truth import window_half_width

        half = window_half_width(geometric.step_first_radius, grid.resolution)
        known = np.isfinite(np.array(grid["elevation"]))
        scores["miss_kinds"] = classify_misses(missed & camera_seen, on_grid, known, limits, half)
    return scores


def evaluate_worlds(seeds: Sequence[int], segmenters: Sequence[str] = SEGMENTERS, frames: int = 60,
                    out_dir: Optional[str | Path] = None, cache_dir: str | Path = DEFAULT_CACHE,
                    heldout: Sequence[int] = HELDOUT_SEEDS, robot: str = "warthog",
                    plan: Optional[Callable] = None, progress: Optional[Callable[[str], None]] = None,
                    segmenter_seeds: Optional[dict[str, Sequence[int]]] = None,
                    groups: Optional[dict[str, Sequence[int]]] = None):
    """Evaluate every segmenter on every world; returns ``WorldsResults`` (written to ``out_dir`` when given).

    ``plan`` is the planning function (``worlds_planning.footprint_planner`` by default; swap in
    another planner with the same signature). ``heldout`` lists the seeds marked held-out in the tables.
    ``segmenter_seeds`` restricts a segmenter to some of the seeds (e.g. ERFNet, which costs 5-30 s
    per frame on a loaded 2-core machine, to the worlds whose masks are cached); the tables say how
    many worlds each aggregate covers. ``groups`` names groups of seeds aggregated apart in the tables
    (``SEED_GROUPS`` by default).
    """
    from hybridtrav.evaluation.worlds_planning import footprint_planner, plan_world
    from hybridtrav.evaluation.worlds_report import WorldsResults

    seeds = [int(s) for s in seeds]
    if not seeds:
        raise ValueError("evaluate_worlds needs at least one seed")
    if len(set(seeds)) != len(seeds):
        raise ValueError(f"seeds must be distinct, got {seeds}")
    segmenters = list(segmenters)
    for name in segmenters:
        if name not in SEGMENTERS:
            raise ValueError(f"segmenter must be one of {SEGMENTERS}, got {name!r}")
    # camera visibility comes from the oracle's run: run it first
    segmenters.sort(key=lambda s: (s != "oracle", s == "none"))
    say = progress or (lambda message: log.info("%s", message))
    group_of = {int(s): name for name, members in (SEED_GROUPS if groups is None else groups).items() for s in members}
    rows: list[WorldRow] = []
    started = time.perf_counter()
    for seed in seeds:
        t_world = time.perf_counter()
        sequence = sequence_for(seed, frames, Path(cache_dir))
        truth, heights = world_truth(seed, robot)
        camera_seen = None
        for name in segmenters:
            if segmenter_seeds and name in segmenter_seeds and seed not in segmenter_seeds[name]:
                continue
            t = time.perf_counter()
            grid, pose, config = run_drive(sequence, name, robot)
            geometric = config.robot_preset().geometric
            on_grid = truth_on_grid(truth, grid, heights)
            if camera_seen is None and name != "none":
                camera_seen = np.isfinite(np.array(grid["semantic_cost"]))
            seen = camera_seen if camera_seen is not None else np.zeros(grid.shape, dtype=bool)
            scores = score_world(grid, on_grid, seen, geometric, limits=truth.limits)
            planner = plan or footprint_planner(config)
            plan_row = plan_world(grid, pose, on_grid, truth, config, planner)
            rows.append(WorldRow(seed, name, seed in heldout, scores["lidar"], scores["lidar_camera"],
                                 scores["misses"], scores["false_lethal_causes"], scores.get("miss_kinds", {}),
                                 plan_row, time.perf_counter() - t, group_of.get(seed, "")))
            row = rows[-1]
            say(f"world {seed} {name}: recall {row.lidar_camera.recall:.3f} (LIDAR cells {row.lidar.recall:.3f}), "
                f"false lethal {row.lidar_camera.false_lethal:.4f} ({row.lidar.false_lethal:.4f}), "
                f"plan {plan_row.get('status')}, {row.seconds:.0f} s")
        say(f"world {seed} done in {time.perf_counter() - t_world:.0f} s")
    results = WorldsResults(rows=rows, frames=frames, robot=robot, seconds=time.perf_counter() - started)
    if out_dir is not None:
        results.write(Path(out_dir))
    return results


def row_dict(row: WorldRow) -> dict:
    """A JSON-ready dict of a row."""
    return asdict(row)
