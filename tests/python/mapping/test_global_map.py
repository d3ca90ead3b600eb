"""The whole-drive map: after a drive it holds, for every cell any generated window knew, the value of
the latest window that knew it (checked cell by cell on the world lattice); its files load back and the
planner reads a saved tile set."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.mapping.global_map import GlobalMapSettings, WholeDriveMap, planning_grid

LAYERS = ["elevation", "fused_cost"]


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("seq")
    simulate_sequence(folder, SimConfig(size=60, frames=8, width=160, height=100, workers=1))
    return folder


def lattice(grid) -> tuple[np.ndarray, np.ndarray]:
    """World lattice indices (kx per column, ky per row) of a grid's cells (centres at k * resolution)."""
    (cx, cy), (lx, ly), res = grid.center, grid.length, grid.resolution
    rows, cols = grid.shape
    kx = np.rint((cx - lx / 2 + (np.arange(cols) + 0.5) * res) / res).astype(np.int64)
    ky = np.rint((cy - ly / 2 + (np.arange(rows) + 0.5) * res) / res).astype(np.int64)
    return kx, ky


def test_whole_drive_holds_the_latest_known_value_of_every_cell(sequence, tmp_path):
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.pipeline.pipeline import Pipeline

    # a 10 m window, so that cells leave it during the 8-frame drive
    config = load_pipeline_config(None, {"segmentation": {"kind": "oracle"}, "global_map": {"layers": LAYERS},
                                         "mapper": {"length_x": 10.0, "length_y": 10.0}}, use_environment=False)
    pipeline = Pipeline(config)
    latest: dict[str, dict[tuple[int, int], float]] = {name: {} for name in LAYERS}
    centers, known_now = [], set()
    for frame in open_source(sequence):
        window = pipeline.process(frame).grid
        centers.append(window.center)
        kx, ky = lattice(window)
        for name in LAYERS:
            values = np.array(window[name])
            rows, cols = np.nonzero(~np.isnan(values))
            latest[name].update(zip(zip(kx[cols].tolist(), ky[rows].tolist()), values[rows, cols].tolist()))
        known_now = {(int(kx[c]), int(ky[r])) for r, c in zip(*np.nonzero(~np.isnan(np.array(window[LAYERS[1]]))))}
    assert np.ptp(np.array(centers)[:, 0]) + np.ptp(np.array(centers)[:, 1]) > 1.0  # the window moved
    assert len(latest[LAYERS[1]].keys() - known_now) > 100  # cells the last window no longer knows are kept
    whole = pipeline.global_map.extract_known(LAYERS)
    kx, ky = lattice(whole)
    for name in LAYERS:
        values = np.array(whole[name])
        rows, cols = np.nonzero(~np.isnan(values))
        stored = dict(zip(zip(kx[cols].tolist(), ky[rows].tolist()), values[rows, cols].tolist()))
        assert stored.keys() == latest[name].keys()
        keys = sorted(stored)
        np.testing.assert_array_equal(np.array([stored[k] for k in keys], np.float32),
                                      np.array([latest[name][k] for k in keys], np.float32))
    # the tile set saves and loads back with the same cells
    saved = pipeline.global_map.save(tmp_path / "global_map")
    from hybridtrav import _core

    again = _core.GlobalMap.load(str(saved)).extract_known(LAYERS)
    np.testing.assert_array_equal(np.array(again["fused_cost"]), np.array(whole["fused_cost"]))


def filled(length: float, layer: str, value: float):
    from hybridtrav import GridMap

    grid = GridMap(length=(length, length), resolution=0.5)
    grid.add_layer(layer)
    grid[layer] = np.full(grid.shape, value, np.float32)
    return grid


def test_absorb_every_and_missing_layers():
    whole = WholeDriveMap(GlobalMapSettings(layers=["fused_cost"], absorb_every=3), resolution=0.5)
    grid = filled(4.0, "fused_cost", 0.25)
    assert [whole.absorb(grid) for _ in range(4)] == [True, False, False, True]
    assert whole.extract_known() is not None
    other = filled(4.0, "elevation", 1.0)
    with pytest.raises(ValueError, match="none of the global_map layers"):
        WholeDriveMap(GlobalMapSettings(layers=["fused_cost"]), 0.5).absorb(other)
    with pytest.raises(ValueError, match="distinct"):
        GlobalMapSettings(layers=["fused_cost", "fused_cost"])


def test_planning_grid_from_a_tile_set(tmp_path):
    whole = WholeDriveMap(GlobalMapSettings(layers=["fused_cost"]), resolution=0.5)
    whole.absorb(filled(10.0, "fused_cost", 0.1))
    folder = whole.save(tmp_path / "global_map")
    extracted = planning_grid(folder, (-3.0, -3.0), (3.0, 3.0), margin=1.0)
    assert extracted.length[0] == pytest.approx(8.0, abs=0.5)
    value = np.array(extracted["fused_cost"])[extracted.index_of(0.0, 0.0)]
    assert value == pytest.approx(0.1)
    with pytest.raises(FileNotFoundError, match="global_map.txt"):
        planning_grid(tmp_path, (0, 0), (1, 1))
