"""Multi-world evaluation: scoring by hand on tiny masks, bad input, and the quick mode end to end."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hybridtrav.evaluation.worlds import evaluate_worlds, score_cells, sequence_for
from hybridtrav.evaluation.worlds_planning import true_cost_of_poses


def test_score_cells_by_hand():
    true_lethal = np.zeros((10, 10), bool)
    true_lethal[2, 2] = true_lethal[7, 7] = True
    near = true_lethal.copy()  # margin 0: the band is the lethal cells themselves
    map_lethal = np.zeros((10, 10), bool)
    map_lethal[2, 3] = True    # next to the first obstacle: covers it with a 1-cell margin
    map_lethal[5, 5] = True    # on free ground
    cells = np.ones((10, 10), bool)
    cells[7, 7] = False        # the second obstacle was never seen
    score = score_cells(map_lethal, true_lethal, near, cells, margin_cells=1)
    assert (score.cells, score.obstacle_cells, score.free_cells) == (99, 1, 98)
    assert score.recall == 1.0
    assert score.false_lethal == pytest.approx(2 / 98)  # (2, 3) is free at margin 0, and (5, 5)
    strict = score_cells(map_lethal, true_lethal, near, cells, margin_cells=0)
    assert strict.recall == 0.0
    empty = score_cells(map_lethal, true_lethal, near, np.zeros((10, 10), bool), 1)
    assert empty.cells == 0 and math.isnan(empty.recall) and math.isnan(empty.false_lethal)


def test_true_cost_of_a_path_by_hand():
    positions = np.array([[0.0, 0.0], [0.1, 0.1], [0.2, 0.1]])
    means = np.array([0.1, 0.5, 0.1])  # mean true cost under the footprint at each pose
    # diagonal 0.1 sqrt(2) m into a 0.5 pose, then 0.1 m into a 0.1 pose, weight 10
    expected = 0.1 * math.sqrt(2) * (1 + 10 * 0.5) + 0.1 * (1 + 10 * 0.1)
    assert true_cost_of_poses(positions, means, 10.0) == pytest.approx(expected)


@pytest.mark.parametrize("kwargs, match", [
    ({"seeds": [0]}, "seed 0"),
    ({"seeds": []}, "at least one seed"),
    ({"seeds": [11, 11]}, "distinct"),
    ({"seeds": [11], "segmenters": ["magic"]}, "segmenter"),
])
def test_bad_input_is_refused(kwargs, match, tmp_path):
    with pytest.raises(ValueError, match=match):
        evaluate_worlds(**{"segmenters": ("none",), "frames": 1, "cache_dir": tmp_path, **kwargs})


def test_sequence_for_refuses_bad_frames(tmp_path):
    with pytest.raises(ValueError, match="frames"):
        sequence_for(11, 0, tmp_path)
    with pytest.raises(ValueError, match="seeds"):
        sequence_for(-3, 10, tmp_path)


@pytest.mark.slow
def test_quick_mode_tables_are_consistent(tmp_path):
    """2 worlds x 10 frames, oracle and geometry only (the benchmark's --quick)."""
    results = evaluate_worlds((11, 23), ("none", "oracle"), frames=10, out_dir=tmp_path / "out",
                              cache_dir=tmp_path / "cache", heldout=(23,))
    assert [(r.seed, r.segmenter) for r in results.rows] == [(11, "oracle"), (11, "none"),
                                                            (23, "oracle"), (23, "none")]
    for seed in (11, 23):
        oracle, none = (r for r in results.rows if r.seed == seed)
        # the same cells for every segmenter of a world
        for cells in ("lidar", "lidar_camera"):
            a, b = getattr(oracle, cells), getattr(none, cells)
            assert (a.cells, a.obstacle_cells, a.free_cells) == (b.cells, b.obstacle_cells, b.free_cells)
        assert 0 < oracle.lidar_camera.cells < oracle.lidar.cells
        assert oracle.plan["goal_xy"] == none.plan["goal_xy"]
        for row in (oracle, none):
            for s in (row.lidar, row.lidar_camera):
                assert s.obstacle_cells + s.free_cells <= s.cells
                for value in (s.recall, s.false_lethal):
                    assert math.isnan(value) or 0.0 <= value <= 1.0
            assert sum(row.misses.values()) <= row.lidar.obstacle_cells
            assert all("/" in key for key in row.misses)
        assert oracle.heldout is (seed == 23)
    summary = json.loads((tmp_path / "out" / "worlds.json").read_text())["summary"]
    assert summary["heldout"] == [23] and summary["oracle"]["all"]["worlds"] == 2
    table = (tmp_path / "out" / "worlds.md").read_text()
    assert "| 23* |" in table and "| 11 |" in table
    assert (tmp_path / "out" / "worlds.png").read_bytes()[:4] == b"\x89PNG"
    # the second run finds the cached drives
    marker = tmp_path / "cache" / "seed011_f10" / ".complete"
    stamp = marker.stat().st_mtime
    evaluate_worlds((11,), ("none",), frames=10, cache_dir=tmp_path / "cache")
    assert marker.stat().st_mtime == stamp


def test_masks_are_cached_per_image(tmp_path):
    from hybridtrav.evaluation.worlds import CachingSegmenter, cached_masks

    class Counting:
        calls = 0

        def segment(self, image, output_size=None, *, labels=None):
            Counting.calls += 1
            return np.full((output_size[1], output_size[0]), image[0, 0, 0], np.uint8)

    seg = CachingSegmenter(Counting(), tmp_path / "masks_x")
    a = np.zeros((20, 30, 3), np.uint8)
    b = np.full((20, 30, 3), 3, np.uint8)
    first = seg.segment(a, output_size=(16, 10))
    again = seg.segment(a, output_size=(16, 10))
    other = seg.segment(b, output_size=(16, 10))
    assert Counting.calls == 2 and np.array_equal(first, again) and other[0, 0] == 3 and first.shape == (10, 16)
    assert cached_masks(tmp_path) == 2
