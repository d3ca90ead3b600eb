"""Recompute config/class_prior.yaml: the class prior of cells the camera has not seen (docs/risk.md).

The fusion takes class and geometry as independent, so the prior is the class distribution of ground
that the LIDAR sees as traversable: on simulated worlds (seeds 1-30 by default; never 0, the demo's,
nor the calibration worlds 101-104 and 131-149), every node within 20 m of the drive path that no
obstacle stands on (standing trees, fences, bushes, vehicles are priced by their shape: counting them
here too would price them twice) and that is not lethal by the truth's step or slope. Conditioned on
the ground's **slope** (the least-squares plane over the robot's plane-fit window, as the map's
`slope` layer), because water is level: a level cell is far more likely water than a 5-degree one.
Bins (degrees): [0, 1), [1, 3), [3, 10), [10, 90]. About 5 s a world.
    PYTHONPATH=python nice -n 10 python benchmarks/risk_prior.py [--seeds 1 2 ...] [--write]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np

from hybridtrav.semantics import ontology
from hybridtrav.semantics.costs import default_cost_table

SEEDS = tuple(range(1, 31))
RADIUS_M = 20.0
SLOPE_EDGES_DEG = (1.0, 3.0, 10.0)  # upper edges of the first bins; the last is open
PRIOR_PATH = Path(__file__).resolve().parents[1] / "python" / "hybridtrav" / "config" / "class_prior.yaml"


def plane_fit_slope_deg(heights: np.ndarray, resolution: float, half: int) -> np.ndarray:
    """Slope of the least-squares plane over the (2 half + 1)^2 window of each node (full window:
    the gradient is sum(x z) / sum(x^2) per axis)."""
    x = np.arange(-half, half + 1) * resolution
    kx = np.tile(x, (2 * half + 1, 1)).astype(np.float32)
    sxx = float((kx**2).sum())
    h = heights.astype(np.float32)
    gx = cv2.filter2D(h, -1, kx[:, ::-1].copy(), borderType=cv2.BORDER_REPLICATE) / sxx
    gy = cv2.filter2D(h, -1, kx.T[::-1, :].copy(), borderType=cv2.BORDER_REPLICATE) / sxx
    return np.degrees(np.arctan(np.hypot(gx, gy)))


def world_counts(seed: int) -> np.ndarray:
    """(bins, 256) counts of ground classes by slope bin (see the module docstring)."""
    from hybridtrav.sim.ground_truth import RobotLimits, traversability_truth, window_half_width
    from hybridtrav.sim.world_gen import generate_world

    world = generate_world(seed)
    terrain = world.terrain
    limits = RobotLimits.from_robot("warthog", terrain.resolution)
    truth = traversability_truth(world, limits)
    s0, s1 = world.path.s_range()
    xy = np.array([world.path.point(s) for s in np.linspace(s0, s1, 400)])[:, :2]
    pixels = ((xy - np.asarray(terrain.origin)) / terrain.resolution).astype(np.int32)
    near = np.zeros(truth.class_id.shape, np.uint8)
    cv2.polylines(near, [pixels.reshape(-1, 1, 2)], False, 1, thickness=int(2 * RADIUS_M / terrain.resolution))
    ground = (near > 0) & (world.obstacle_class == 0) & (truth.slope_deg <= limits.max_slope_deg) \
        & (truth.step_m <= limits.max_step_m)
    slope = plane_fit_slope_deg(terrain.heights, terrain.resolution, window_half_width(0.5, terrain.resolution))
    bins = np.digitize(slope, SLOPE_EDGES_DEG)
    counts = np.zeros((len(SLOPE_EDGES_DEG) + 1, 256), np.int64)
    for b in range(counts.shape[0]):
        counts[b] = np.bincount(terrain.classes[ground & (bins == b)].ravel(), minlength=256)
    return counts


def frequencies(counts: np.ndarray) -> dict[str, float]:
    table = default_cost_table()
    named = {ontology.by_raw_id(i).name: int(n) for i, n in enumerate(counts)
             if n and ontology.by_raw_id(i).name in table.costs}
    total = sum(named.values())
    return {name: n / total for name, n in sorted(named.items(), key=lambda kv: -kv[1])}


def prior_yaml(counts: np.ndarray, seeds) -> str:
    costs = default_cost_table().costs
    pooled = frequencies(counts.sum(axis=0))
    lethal = sum(v for k, v in pooled.items() if costs[k] >= 1.0)
    lines = ["# Class prior of the risk fusion (semantics/risk.py, docs/risk.md): the probability of each class for a",
             "# cell the camera has not seen, by the slope of its ground (the map's `slope` layer). Ground the LIDAR",
             f"# sees as traversable on simulated worlds {seeds[0]}-{seeds[-1]}: nodes within 20 m of the drive path with no",
             "# obstacle on them and not lethal by step or slope (benchmarks/risk_prior.py). Classes left out: 0.",
             f"# {int(counts.sum())} nodes; lethal classes {lethal:.2%} in all. Set your own per site (fusion.prior: <path>);",
             "# each table must sum to 1 (within 1e-3); `by_slope` is optional (then `frequencies` is used everywhere).",
             "# Made by: python benchmarks/risk_prior.py --write.",
             f"source: simulated worlds {seeds[0]}-{seeds[-1]}, traversable ground within 20 m of the path", "frequencies:"]
    lines += [f"  {k}: {v:.5f}   # cost {costs[k]}" for k, v in pooled.items()]
    lines.append("by_slope:  # upper slope edge in degrees (the last bin is open) -> frequencies")
    for b, edge in enumerate(list(SLOPE_EDGES_DEG) + [90.0]):
        table = frequencies(counts[b])
        share = sum(v for k, v in table.items() if costs[k] >= 1.0)
        lines.append(f"  - below_deg: {edge}   # {int(counts[b].sum())} nodes, lethal {share:.2%}")
        lines.append("    frequencies: {" + ", ".join(f"{k}: {v:.5f}" for k, v in table.items()) + "}")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS))
    parser.add_argument("--write", action="store_true", help=f"write {PRIOR_PATH.name} (else print it)")
    args = parser.parse_args()
    if 0 in args.seeds or any(100 < s < 150 for s in args.seeds):
        raise SystemExit("seed 0 is the demo's world and 101-149 are the calibration worlds; choose others")
    counts = sum(world_counts(seed) for seed in args.seeds)
    text = prior_yaml(counts, sorted(args.seeds))
    if args.write:
        PRIOR_PATH.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
