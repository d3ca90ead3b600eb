"""Replay a source through the pipeline into a run folder, stopping cleanly on SIGINT/SIGTERM.

Used by `hybridtrav run` and `hybridtrav demo` (and the examples): frames are processed in order
with `Pipeline.process`, each result goes to `RunOutputs`; on an interrupt the current frame is
finished, the outputs of finished frames are closed and published, and the run reports that it
was interrupted.
"""

from __future__ import annotations

import logging
import signal
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Iterator, Optional

import numpy as np

from hybridtrav.frame import Frame
from hybridtrav.outputs import RunOutputs
from hybridtrav.pipeline import Pipeline, PipelineResult

log = logging.getLogger(__name__)


@dataclass
class RunSummary:
    """What a run did: frames processed, whether it was interrupted, mean stage times, the last map."""

    frames: int = 0
    interrupted: bool = False
    wall_time: float = 0.0
    stage_times: dict[str, float] = field(default_factory=dict)
    last: Optional[PipelineResult] = None
    last_image: Optional[np.ndarray] = None
    written: dict[str, Path] = field(default_factory=dict)


@contextmanager
def stop_on_signals() -> Iterator[Callable[[], bool]]:
    """Yield a function telling whether SIGINT or SIGTERM arrived; restores the handlers after."""
    received: list[int] = []

    def handler(signum, _frame) -> None:
        log.warning("signal %d received: finishing the current frame, then stopping", signum)
        received.append(signum)

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield lambda: bool(received)
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def run_frames(
    frames: Iterable[Frame],
    pipeline: Pipeline,
    outputs: Optional[RunOutputs] = None,
    max_frames: Optional[int] = None,
    on_frame: Optional[Callable[[int, PipelineResult], None]] = None,
) -> RunSummary:
    """Process ``frames`` in order (at most ``max_frames``), handing each map to ``outputs``."""
    summary = RunSummary()
    totals: dict[str, float] = {}
    start = time.perf_counter()
    with stop_on_signals() as stopped:
        iterator = iter(frames)
        while max_frames is None or summary.frames < max_frames:
            t = time.perf_counter()
            try:
                frame = next(iterator)
            except StopIteration:
                break
            load_time = time.perf_counter() - t
            result = pipeline.process(frame)
            result.timings = {"load": load_time, **result.timings}
            if outputs is not None:
                t = time.perf_counter()
                outputs.add_frame(frame.index, result, frame.image)
                result.timings["outputs"] = time.perf_counter() - t
            for stage, seconds in result.timings.items():
                totals[stage] = totals.get(stage, 0.0) + seconds
            summary.frames += 1
            summary.last, summary.last_image = result, frame.image
            if on_frame is not None:
                on_frame(summary.frames, result)
            if stopped():
                summary.interrupted = True
                break
    summary.wall_time = time.perf_counter() - start
    summary.stage_times = {k: v / max(summary.frames, 1) for k, v in totals.items()}
    return summary
