"""Freed heap memory goes back to the system during long runs (glibc's malloc_trim)."""

import platform
import threading
import types

import numpy as np
import pytest

from hybridtrav.pipeline import heap
from hybridtrav.pipeline.runner import run_frames


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="malloc_trim is glibc's")
def test_the_heap_is_trimmed_on_glibc():
    made = []
    worker = threading.Thread(target=lambda: made.extend(np.ones(40_000) for _ in range(200)))
    worker.start()
    worker.join()
    made.clear()  # freed here, allocated on the other thread: what segmenting ahead does
    assert heap.release_free_heap() is True


def test_a_long_run_trims_every_hundred_frames(monkeypatch):
    calls = []
    monkeypatch.setattr("hybridtrav.pipeline.runner.release_free_heap", lambda: calls.append(1) or True)
    pipeline = types.SimpleNamespace(config=types.SimpleNamespace(segmentation=types.SimpleNamespace(ahead=False)),
                                     process=lambda frame, segmented=None: types.SimpleNamespace(timings={}))
    frames = (types.SimpleNamespace(index=i, image=None) for i in range(2 * heap.TRIM_EVERY + 5))
    assert run_frames(frames, pipeline).frames == 2 * heap.TRIM_EVERY + 5
    assert len(calls) == 2
