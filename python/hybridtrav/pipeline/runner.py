"""Replay a source through the pipeline into a run folder, plan ahead of the robot, stop cleanly on signals.

``replay`` is the whole offline run (`hybridtrav run`, `hybridtrav demo`, the tests and examples call
it, no command line needed): frames are processed in order with `Pipeline.process`, each result goes
to `RunOutputs`, a path is planned on the last map towards a goal ahead of the robot, and the
end-of-run files are written. SIGINT/SIGTERM are caught for the whole run: the current frame is
finished, the outputs of finished frames are closed and published, and the run reports that it was
interrupted.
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
from hybridtrav.pipeline.outputs import RunOutputs, robot_pose_2d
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
    stopped: Optional[Callable[[], bool]] = None,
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


def frame_count(frames: Any, max_frames: Optional[int]) -> Optional[int]:
    """How many frames a run over ``frames`` will process, when the source knows its length."""
    if not hasattr(frames, "__len__"):
        return max_frames
    return min(len(frames), max_frames) if max_frames else len(frames)


def plan_ahead(last: PipelineResult, config: PipelineConfig, goal_distance: float):
    """(path, goal) on the last map: A* towards the reachable cell ``goal_distance`` m ahead of the robot."""
    from hybridtrav.pipeline.build import make_footprint_checker
    from hybridtrav.planning.goal import footprint_predicate, goal_ahead, plan_on_grid

    grid, pose = last.grid, robot_pose_2d(last.T_map_lidar)
    checker = make_footprint_checker(config)
    ok = footprint_predicate(grid, checker)
    goal_cell = goal_ahead(grid, pose, goal_distance, config.planner, acceptable=lambda r, c: ok(r, c, pose[2]))
    if goal_cell is None:
        return None, None
    goal = grid.position_of(*goal_cell)
    try:
        return plan_on_grid(grid, pose[:2], goal_cell, config.planner, checker), goal
    except ValueError as error:  # the robot left the map, say
        log.warning("no plan: %s", error)
        return None, goal


def replay(source_path: Path, out: Path, config: PipelineConfig | Path | None = None, overrides: Optional[dict] = None,
           max_frames: Optional[int] = None, goal_distance: float = 15.0, topics: Optional[dict] = None,
           on_start: Optional[Callable[[Optional[int]], None]] = None,
           on_frame: Optional[Callable[[int, PipelineResult], None]] = None):
    """Run the pipeline over a source into ``out``, plan ahead of the robot, write everything.

    ``config`` is a PipelineConfig, or the path of a pipeline YAML (None: the defaults), with
    ``overrides`` on top. ``on_start(total)`` hears the number of frames (None if unknown) before the
    first one, ``on_frame(count, result)`` after each. Returns (RunSummary, PlannedPath or None, goal).
    """
    from hybridtrav.datasets.sources import open_source

    if not isinstance(config, PipelineConfig):
        config = load_pipeline_config(config, overrides)
    frames = open_source(source_path, topics)
    pipeline = Pipeline(config)
    outputs = RunOutputs(out, config.outputs, global_map=pipeline.global_map)
    if on_start is not None:
        on_start(frame_count(frames, max_frames))
    # signals stay caught until the end-of-run files are written (run_frames reports the interrupt)
    with stop_on_signals() as stopped, outputs:
        summary = run_frames(frames, pipeline, outputs, max_frames, on_frame, stopped)
        path = goal = None
        if summary.last is not None:
            path, goal = plan_ahead(summary.last, config, goal_distance)
        summary.written = outputs.finish(path.positions if path is not None else None, goal, summary.last_image)
    return summary, path, goal
