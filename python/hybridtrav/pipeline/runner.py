"""Replay a source through the pipeline into a run folder, plan ahead of the robot, stop cleanly on signals.

``replay`` is the whole offline run (`hybridtrav run`, `hybridtrav demo`, the tests and examples call
it, no command line needed): frames are processed in order with `Pipeline.process`, each result goes
to `RunOutputs`, a path is planned on the last map towards a goal ahead of the robot, and the
end-of-run files are written. SIGINT/SIGTERM are caught for the whole run: the current frame is
finished, the outputs of finished frames are closed and published, and the run reports that it was
interrupted (and by which signal, so the command line can exit 128 + signal). The output folder
holds this run's files only (pipeline/run_folder.py).
"""

from __future__ import annotations

import logging
import signal
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Optional

import numpy as np

from hybridtrav.config.settings import PipelineConfig, load_pipeline_config
from hybridtrav.pipeline.frame import Frame
from hybridtrav.pipeline.heap import TRIM_EVERY, release_free_heap
from hybridtrav.pipeline.outputs import RunOutputs
from hybridtrav.pipeline.pipeline import Pipeline, PipelineResult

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
    signal: int = 0  # the signal that stopped the run (SIGINT, SIGTERM), 0 if none


@contextmanager
def stop_on_signals() -> Iterator[Callable[[], int]]:
    """Yield a function giving the signal that arrived (SIGINT or SIGTERM; 0, false: none yet);
    restores the handlers after."""
    received: list[int] = []

    def handler(signum, _frame) -> None:
        log.warning("signal %d received: finishing the current frame, then stopping", signum)
        received.append(signum)

    previous = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield lambda: received[0] if received else 0
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def run_frames(
    frames: Iterable[Frame],
    pipeline: Pipeline,
    outputs: Optional[RunOutputs] = None,
    max_frames: Optional[int] = None,
    on_frame: Optional[Callable[[int, PipelineResult], None]] = None,
    stopped: Optional[Callable[[], int]] = None,
) -> RunSummary:
    """Process ``frames`` in order (at most ``max_frames``), handing each map to ``outputs``.

    ``stopped`` tells whether a signal arrived (from the caller's ``stop_on_signals``); without it the
    signals are caught for the duration of this call.
    """
    if stopped is None:
        with stop_on_signals() as stopped:
            return run_frames(frames, pipeline, outputs, max_frames, on_frame, stopped)
    summary = RunSummary()
    totals: dict[str, float] = {}
    start = time.perf_counter()
    for frame, segmented, load_time in _frames_in_order(frames, pipeline, max_frames):
        result = pipeline.process(frame, segmented)
        result.timings = {"load": load_time, **result.timings}
        if outputs is not None:
            t = time.perf_counter()
            outputs.add_frame(frame.index, result, frame.image)
            result.timings["outputs"] = time.perf_counter() - t
        for stage, seconds in result.timings.items():
            totals[stage] = totals.get(stage, 0.0) + seconds
        summary.frames += 1
        summary.last, summary.last_image = result, frame.image
        if summary.frames % TRIM_EVERY == 0:  # memory flat over hours (pipeline/heap.py)
            release_free_heap()
        if on_frame is not None:
            on_frame(summary.frames, result)
        if stopped():
            summary.interrupted, summary.signal = True, int(stopped())
            break
    summary.wall_time = time.perf_counter() - start
    summary.stage_times = {k: v / max(summary.frames, 1) for k, v in totals.items()}
    return summary


def _frames_in_order(frames: Iterable[Frame], pipeline: Pipeline, max_frames: Optional[int]):
    """(frame, segmented or None, load seconds) in order: segmented one frame ahead in a thread
    (pipeline/segment_ahead.py) when ``segmentation.ahead`` is on, else loaded here and segmented by
    ``Pipeline.process``."""
    if pipeline.config.segmentation.ahead:
        from hybridtrav.pipeline.segment_ahead import segment_ahead

        yield from segment_ahead(frames, pipeline, max_frames)
        return
    iterator = iter(frames)
    count = 0
    while max_frames is None or count < max_frames:
        t = time.perf_counter()
        try:
            frame = next(iterator)
        except StopIteration:
            return
        count += 1
        yield frame, None, time.perf_counter() - t


def frame_count(frames: Any, max_frames: Optional[int]) -> Optional[int]:
    """How many frames a run over ``frames`` will process, when the source knows its length."""
    if not hasattr(frames, "__len__"):
        return max_frames
    return min(len(frames), max_frames) if max_frames else len(frames)


def plan_ahead(last: PipelineResult, config: PipelineConfig, goal_distance: float):
    """(PlanOutcome, goal or None) on the last map: the footprint lattice planner towards the reachable
    known cell nearest to ``goal_distance`` m ahead of the robot body (planning/goal.py)."""
    from hybridtrav.planning.goal import goal_ahead

    goal, outcome = goal_ahead(last.grid, last.robot_pose(), goal_distance, config.planner, layer=config.planner.cost_layer)
    if not outcome.ok:
        log.info("no path planned: %s", outcome.message)  # the caller reports it (cli: PlanOutcome.summary)
    return outcome, goal


def _plan_title(outcome) -> str:
    """What the end-of-run picture's title says about planning."""
    if outcome is None:
        return "no path planned"
    if outcome.ok:
        return f"planned path ({outcome.length:.1f} m)"
    return f"no path: {outcome.status.replace('_', ' ')}" + (
        f" ({outcome.block_reason.replace('_', ' ')})" if outcome.block_reason != "none" else "")


def replay(source_path: Path, out: Path, config: PipelineConfig | Path | None = None, overrides: Optional[dict] = None,
           max_frames: Optional[int] = None, goal_distance: float = 15.0, topics: Optional[dict] = None,
           on_start: Optional[Callable[[Optional[int]], None]] = None,
           on_frame: Optional[Callable[[int, PipelineResult], None]] = None,
           overwrite: bool = False, keep: Iterable[str] = ()):
    """Run the pipeline over a source into ``out``, plan ahead of the robot, write everything.

    ``config`` is a PipelineConfig, or the path of a pipeline YAML (None: the defaults), with
    ``overrides`` on top. ``on_start(total)`` hears the number of frames (None if unknown) before the
    first one, ``on_frame(count, result)`` after each. ``out`` must be new or empty, or (``overwrite``)
    an earlier run's folder, emptied first (pipeline/run_folder.py; ``keep``: entries of this run already
    there). Returns (RunSummary, PlanOutcome (None without frames), goal or None).
    """
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.pipeline.run_folder import RunFolder

    if max_frames is not None and max_frames < 1:
        raise ValueError(f"max_frames must be at least 1 (None: every frame), got {max_frames}")
    if not isinstance(config, PipelineConfig):
        config = load_pipeline_config(config, overrides)
    frames = open_source(source_path, topics)
    folder = RunFolder(out, overwrite, keep)  # refused before the slow model load, emptied only after it
    if config.segmentation.kind == "torchscript":
        log.info("loading the segmentation model %s ...", config.segmentation.model or "(the shipped demo model)")
    pipeline = Pipeline(config)
    from hybridtrav.segmentation.domain_warning import warn_if_out_of_domain

    warn_if_out_of_domain(pipeline.segmenter, source_path)  # the shipped synthetic model on real data
    folder.claim(source_path)
    outputs = RunOutputs(out, config.outputs, global_map=pipeline.global_map)
    if on_start is not None:
        on_start(frame_count(frames, max_frames))
    # signals stay caught until the end-of-run files are written (run_frames reports the interrupt)
    with stop_on_signals() as stopped, outputs:
        summary = run_frames(frames, pipeline, outputs, max_frames, on_frame, stopped)
        path = goal = None
        if summary.last is not None:
            path, goal = plan_ahead(summary.last, config, goal_distance)
        summary.written = outputs.finish(path.positions if path is not None and path.ok else None, goal,
                                         summary.last_image, plan_status=_plan_title(path))
        folder.close(summary.frames, summary.interrupted, summary.written)
    return summary, path, goal
