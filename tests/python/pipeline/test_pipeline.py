"""The whole pipeline against ground truth: a simulated drive and the real RELLIS-3D frame.

Definitions of the scores are in hybridtrav/evaluation/scoring.py. The drive is simulated once per session
(world seed 0, 30 frames at 640x400, the demo's scene), with the oracle segmenter so that the
network's errors do not mask the rest of the system's.
"""

from __future__ import annotations

import collections

import numpy as np
import pytest

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.datasets.rellis3d import read_ouster_bin, read_point_labels
from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
from hybridtrav.evaluation.scoring import GroundTruth, path_crosses_lethal, score_lethal
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.pipeline.runner import plan_ahead, run_frames

ORACLE = {"segmentation": {"kind": "oracle"}}


@pytest.fixture(scope="session")
def drive(tmp_path_factory):
    """A simulated 30-frame drive in the RELLIS-3D layout (the demo's world and path)."""
    from hybridtrav.sim import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("drive") / "sequence"
    simulate_sequence(folder, SimConfig(seed=0, frames=30))
    return folder


@pytest.fixture(scope="session")
def drive_result(drive):
    config = load_pipeline_config(overrides=ORACLE, use_environment=False)
    summary = run_frames(Rellis3DSequence(drive), Pipeline(config))
    return config, summary


def test_lethal_cells_match_the_truth(drive, drive_result):
    _, summary = drive_result
    assert summary.frames == 30
    score = score_lethal(summary.last.grid, GroundTruth.load(drive / "ground_truth.npz"))
    # the scene has both (90 obstacle cells under the definition of lethal of docs/lethal.md)
    assert score.obstacle_cells > 50 and score.free_cells > 5000
    assert score.coverage >= 0.95
    assert score.false_lethal <= 0.05


def test_planned_path_never_crosses_true_lethal(drive, drive_result):
    config, summary = drive_result
    grid = summary.last.grid
    path, goal = plan_ahead(summary.last, config, 15.0)
    assert path.ok, path.message
    assert path.length > 10.0
    assert path_crosses_lethal(path.positions, GroundTruth.load(drive / "ground_truth.npz")) == 0
    fused = np.array(grid["fused_cost"])
    assert all(not fused[r, c] >= 1.0 for r, c in path.cells)
    # the goal lies ahead of the robot body (the simulated LIDAR looks forward: T_body_lidar has no yaw)
    x, y, yaw = summary.last.robot_pose()
    ahead = (goal[0] - x) * np.cos(yaw) + (goal[1] - y) * np.sin(yaw)
    assert ahead > 10.0


def test_plan_from_the_robots_own_cell(drive_result):
    """The robot stands on ground its LIDAR cannot see below itself; planning from its own pose must
    work as well as from a point 2 m away (it once failed with a bare "no drivable path")."""
    from hybridtrav.planning.planner import plan_on_grid

    config, summary = drive_result
    grid = summary.last.grid
    x, y, yaw = summary.last.robot_pose()
    goal = (x + 6.0 * np.cos(yaw), y + 6.0 * np.sin(yaw))
    own = plan_on_grid(grid, "fused_cost", (x, y, yaw), goal, config.planner)
    assert own.ok, own.message
    assert np.hypot(*(own.positions[0] - (x, y))) <= grid.resolution  # starts at the robot's cell
    back = (x - 2.0 * np.cos(yaw), y - 2.0 * np.sin(yaw), yaw)
    assert plan_on_grid(grid, "fused_cost", back, goal, config.planner).ok


def test_elevation_close_to_true_height(drive, drive_result):
    _, summary = drive_result
    grid = summary.last.grid
    truth = GroundTruth.load(drive / "ground_truth.npz")
    from hybridtrav.evaluation.scoring import _dilate, cell_centres

    x, y = cell_centres(grid)
    elevation = np.array(grid["elevation"])
    # Ground cells away from obstacles (0.5 m), where the surface is the ground itself.
    clear = ~truth.sample(_dilate(truth.class_id_obstacle(), 5), x, y) & np.isfinite(elevation)
    error = elevation[clear] - truth.sample(truth.height, x, y)[clear]
    assert clear.sum() > 20000
    assert np.sqrt(np.mean(error**2)) < 0.05


def test_rellis_sample_classes_agree_with_point_labels(rellis_sample_dir):
    """One real frame, oracle masks: the map cells' classes against the labels of the Ouster points
    in them (majority label per cell). Measured: 72 % of 1,747 cells (the published lidar/image
    label agreement of the dataset itself is about 77 %)."""
    pipeline = Pipeline(load_pipeline_config(overrides=ORACLE, use_environment=False))
    result = pipeline.process(Rellis3DSequence(rellis_sample_dir)[0])
    grid = result.grid
    points = read_ouster_bin(rellis_sample_dir / "000104.bin")[:, :3]
    labels = read_point_labels(rellis_sample_dir / "000104.label")
    keep = (labels != 0) & np.any(points != 0, axis=1)
    semantic = np.array(grid["semantic_class"])
    votes: dict[tuple[int, int], collections.Counter] = collections.defaultdict(collections.Counter)
    for (x, y, _), label in zip(points[keep], labels[keep]):
        if grid.contains_position(float(x), float(y)):
            votes[grid.index_of(float(x), float(y))][int(label)] += 1
    judged = [(cell, c) for cell, c in votes.items() if np.isfinite(semantic[cell])]
    agree = sum(c.most_common(1)[0][0] == int(semantic[cell]) for cell, c in judged)
    assert len(judged) > 1000
    assert agree / len(judged) > 0.65


def test_frames_without_one_sensor(drive):
    pipeline = Pipeline(load_pipeline_config(overrides=ORACLE, use_environment=False))
    frames = Rellis3DSequence(drive)
    first, second = frames[0], frames[1]
    first.image = first.camera = first.labels = None  # LIDAR only
    result = pipeline.process(first)
    assert np.isfinite(result.grid["geometric_cost"]).sum() > 1000
    assert not np.isfinite(result.grid["semantic_cost"]).any()
    second.points = None  # camera only: the elevation map from the first frame gets the classes
    result = pipeline.process(second)
    assert np.isfinite(result.grid["semantic_cost"]).sum() > 500
