"""Segmenting one frame ahead in a thread gives the same maps, in order, and the same errors."""

from __future__ import annotations

import threading
import types

import numpy as np
import pytest

from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.pipeline.pipeline import Pipeline
from hybridtrav.pipeline.runner import run_frames
from hybridtrav.pipeline.segment_ahead import segment_ahead

FRAMES = 5


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("seq")
    simulate_sequence(folder, SimConfig(size=60, frames=FRAMES, width=160, height=100, workers=1))
    return list(open_source(folder))


def _final_layers(frames, ahead: bool) -> dict[str, np.ndarray]:
    config = load_pipeline_config(None, {"segmentation": {"kind": "oracle", "ahead": ahead, "mask_size": [160, 100]},
                                         "global_map": {"enabled": False}}, use_environment=False)
    summary = run_frames(frames, Pipeline(config))
    assert summary.frames == FRAMES
    grid = summary.last.grid
    return {name: np.array(grid[name]) for name in grid.layers}


def test_the_maps_are_the_same_with_and_without_segmenting_ahead(frames):
    inline, ahead = _final_layers(frames, False), _final_layers(frames, True)
    assert inline.keys() == ahead.keys() and "semantic_cost" in ahead
    assert np.isfinite(ahead["semantic_cost"]).sum() > 100  # the masks did reach the map
    for name in inline:
        np.testing.assert_array_equal(inline[name], ahead[name], err_msg=name)


def _stub_pipeline(fail_at=None):
    seen = {"segmented": [], "processed": [], "threads": set()}

    def segment_observation(frame):
        seen["threads"].add(threading.current_thread().name)
        if frame.index == fail_at:
            raise ValueError(f"frame {frame.index}: image is 10x10, the camera is 160x100")
        seen["segmented"].append(frame.index)
        return f"mask {frame.index}"

    def process(frame, segmented=None):
        assert segmented[0] == f"mask {frame.index}"  # each frame gets its own mask
        seen["processed"].append(frame.index)
        return types.SimpleNamespace(timings={})

    pipeline = types.SimpleNamespace(config=types.SimpleNamespace(segmentation=types.SimpleNamespace(ahead=True)),
                                     segment_observation=segment_observation, process=process)
    return pipeline, seen


def _source(count, pulled):
    for index in range(count):
        pulled.append(index)
        yield types.SimpleNamespace(index=index, image=None)


def test_segmentation_runs_in_the_background_thread_in_frame_order():
    pipeline, seen = _stub_pipeline()
    summary = run_frames(_source(6, []), pipeline)
    assert summary.frames == 6 and seen["processed"] == seen["segmented"] == list(range(6))
    assert all(name.startswith("hybridtrav-segment") for name in seen["threads"])


def test_an_error_is_raised_when_its_frame_comes_up():
    pipeline, seen = _stub_pipeline(fail_at=2)
    with pytest.raises(ValueError, match="frame 2: image is 10x10"):
        run_frames(_source(6, []), pipeline)
    assert seen["processed"] == [0, 1]


def test_no_frame_is_loaded_beyond_the_limit():
    pipeline, _ = _stub_pipeline()
    pulled = []
    items = list(segment_ahead(_source(10, pulled), pipeline, limit=3))
    assert [frame.index for frame, _, _ in items] == [0, 1, 2] and pulled == [0, 1, 2]
    assert list(segment_ahead(_source(10, pulled), pipeline, limit=0)) == []
