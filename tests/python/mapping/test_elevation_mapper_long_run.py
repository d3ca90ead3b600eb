"""Short version of benchmarks/bench_long_run.py: 300 scans, a map move each, 300 m driven.

The same scans at the origin and 14 km away must give bit-identical maps (the mapper keeps cell
values relative to the map, so nothing depends on how far from the origin it is), the map must hold
the ground it saw, and resident memory must not grow once warmed up.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

BENCH = Path(__file__).resolve().parents[3] / "benchmarks" / "bench_long_run.py"


def _bench():
    spec = importlib.util.spec_from_file_location("bench_long_run", BENCH)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def result():
    bench = _bench()
    return bench, bench.long_run(300, checkpoints=(100, 200, 300))


def test_far_run_is_bit_identical_to_origin_run(result):
    bench, run = result
    origin, far = run["maps"]["origin"], run["maps"]["far"]
    assert far.center[0] - origin.center[0] == pytest.approx(bench.OFFSET[0], abs=1e-6)
    assert far.center[1] - origin.center[1] == pytest.approx(bench.OFFSET[1], abs=1e-6)
    assert bench.compare_maps(origin, far) == {"identical": True, "max_abs_difference": 0.0}


def test_map_holds_the_ground_it_saw(result):
    bench, run = result
    grid = run["maps"]["origin"]
    elevation = grid["elevation"]
    known = np.argwhere(~np.isnan(elevation))
    assert len(known) > 0.3 * elevation.size  # the 8 m scan disc covers ~half of the 20 m map
    xy = np.array([grid.position_of(int(rc[0]), int(rc[1])) for rc in known[::50]])
    truth = bench.ground_height(xy[:, 0], xy[:, 1])
    measured = elevation[tuple(known[::50].T)]
    # a 0.2 m cell spans up to ~0.03 m of this ground's slope; fusion averages over the cell
    assert np.max(np.abs(measured - truth)) < 0.06


def test_resident_memory_flat_after_warm_up(result):
    _, run = result
    rss = run["rss"]
    assert rss[300] - rss[100] < 2.0  # MiB; a leak of one 20 m map per scan would be ~4 MiB here
