"""Frame pictures and the drive video, drawn off the pipeline's path in a background worker.

Drawing a Fig. 4 picture costs 0.3-0.4 s on one core, several times the pipeline's own work per
frame, so the run only hands each frame's arrays (cost layer, camera image and mask shrunk to panel
size, pose, title, stamp) to a bounded queue; a worker draws them, writes the PNG (when asked for that
frame) and appends the picture to the video (io/video.py). Memory stays flat: at most ``queue_size``
frames wait, the video is encoded as it goes.

Policy when the queue is full (``RenderSettings.when_busy``):
- ``drop`` (the default for `run`): the frame is not drawn; the run never waits for drawing. The video
  still plays at the data's real rate (each picture is shown until the next one's stamp), it only
  shows fewer distinct pictures; the number dropped is reported.
- ``wait`` (`demo`): the run waits for a free slot, so every frame asked for is drawn.

The worker is a process (``kind: process``, the default: drawing holds the GIL, a process leaves the
pipeline its own core), or a thread (``thread``, cheaper to start; for tests and small runs).
"""

from __future__ import annotations

import logging
import multiprocessing
import queue
import signal
import threading
from pathlib import Path
from typing import Any, Optional

import numpy as np

log = logging.getLogger(__name__)
PANEL_WIDTH = 640  # pixels: camera images and masks are shrunk to at most this width before queueing


def shrink(picture: Optional[np.ndarray], width: int = PANEL_WIDTH) -> Optional[np.ndarray]:
    """Every k-th pixel of ``picture`` so that it is at most ``width`` wide (None stays None)."""
    if picture is None:
        return None
    step = max(1, int(np.ceil(picture.shape[1] / width)))
    return np.ascontiguousarray(picture[::step, ::step])


def _draw_jobs(jobs, results, video_path: Optional[str], fps: float, video_style: str = "fast") -> None:
    """The worker's loop: draw each job, write its PNG and/or video frame, until the None job."""
    from hybridtrav.io.figures import CostMapView, draw_frame, write_png
    from hybridtrav.io.video_frame import compose_video_frame

    video = None
    report: dict[str, Any] = {"pictures": 0, "video_pictures": 0, "video": None, "error": None}
    try:
        while True:
            job = jobs.get()
            if job is None:
                break
            if report["error"] is not None:
                continue  # keep emptying the queue so the run never blocks on a failed worker
            try:
                view, pixels = CostMapView(job["cost"], job["extent"]), None
                if job["picture"] is not None or video_style == "figure":
                    pixels = draw_frame(view, job["image"], job["mask"], job["pose"], title=job["title"],
                                        side_panels=job["side_panels"])
                if job["picture"] is not None:
                    write_png(Path(job["picture"]), pixels)
                    report["pictures"] += 1
                if job["video"] and video_path is not None:
                    if video_style == "fast":  # io/video_frame.py: the same content, ~1/50 of the time
                        pixels = compose_video_frame(view, job["image"], job["mask"], job["pose"], job["title"])
                    if video is None:
                        from hybridtrav.io.video import VideoWriter

                        video = VideoWriter(video_path, fps=fps)
                    video.add(pixels, job["stamp"])
                    report["video_pictures"] += 1
            except Exception as error:  # reported by close(); the run's other outputs go on
                report["error"] = f"{type(error).__name__}: {error}"
                if video is not None:
                    video.abort()
                    video = None
        if video is not None:
            report["video"] = str(video.close())
    finally:
        results.put(report)


class RenderWorker:
    """A bounded queue of frames to draw and the worker that draws them (see the module docstring)."""

    def __init__(self, video_path: Optional[Path], fps: float = 10.0, queue_size: int = 4,
                 when_busy: str = "drop", kind: str = "process", video_style: str = "fast"):
        if when_busy not in ("drop", "wait"):
            raise ValueError(f"when_busy must be 'drop' or 'wait', got {when_busy!r}")
        if kind not in ("process", "thread"):
            raise ValueError(f"render worker kind must be 'process' or 'thread', got {kind!r}")
        if queue_size < 1:
            raise ValueError(f"queue_size must be at least 1, got {queue_size}")
        if video_style not in ("fast", "figure"):
            raise ValueError(f"video_style must be 'fast' or 'figure', got {video_style!r}")
        self.when_busy, self.dropped, self.submitted = when_busy, 0, 0
        args_video = str(video_path) if video_path is not None else None
        if kind == "process":
            context = multiprocessing.get_context("spawn")
            self._jobs, self._results = context.Queue(queue_size), context.Queue()
        else:
            self._jobs, self._results = queue.Queue(queue_size), queue.Queue()
        args = (self._jobs, self._results, args_video, fps, video_style)
        worker = context.Process if kind == "process" else threading.Thread
        self._worker = worker(target=_draw_jobs, args=args, name="hybridtrav-render", daemon=True)
        self._start_ignoring_ctrl_c()
        self._closed = False

    def _start_ignoring_ctrl_c(self) -> None:
        """Start the worker with SIGINT ignored (a process inherits that from its start on): Ctrl-C
        reaches the whole process group, but the run decides when to stop (it finishes the frame in
        hand and closes the video); the worker ends on the None job only."""
        if isinstance(self._worker, threading.Thread) or threading.current_thread() is not threading.main_thread():
            self._worker.start()
            return
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            self._worker.start()
        finally:
            signal.signal(signal.SIGINT, previous)

    def submit(self, job: dict) -> bool:
        """Queue one frame (keys as ``frame_job`` makes them); False if it was dropped (queue full)."""
        if self.when_busy == "wait":
            if not self._put_while_alive(job):
                self.dropped += 1
                return False
        else:
            try:
                self._jobs.put_nowait(job)
            except queue.Full:
                self.dropped += 1
                return False
        self.submitted += 1
        return True

    def _put_while_alive(self, item) -> bool:
        """Queue ``item``, waiting for a free slot only while the worker lives (False: it died)."""
        while True:
            try:
                self._jobs.put(item, timeout=1.0)
                return True
            except queue.Full:
                if not self._worker.is_alive():
                    return False

    def close(self, timeout: float = 600.0) -> dict:
        """Draw what is queued, finish the video; returns the worker's report (with ``dropped``)."""
        if self._closed:
            return {}
        self._closed = True
        self._put_while_alive(None)
        report = None
        waited = 0.0
        while report is None and waited < timeout:  # a worker that died does not keep the run waiting
            try:
                report = self._results.get(timeout=1.0)
            except queue.Empty:
                waited += 1.0
                if not self._worker.is_alive():
                    report = {"error": "the render worker stopped unexpectedly", "video": None}
        if report is None:
            report = {"error": f"the render worker did not finish within {timeout:.0f} s", "video": None}
        self._worker.join(timeout=10.0)
        self._forget_queued()
        report["dropped"] = self.dropped
        if report.get("error"):
            log.warning("pictures/video stopped: %s", report["error"])
        if self.dropped:
            log.info("render worker busy: %d of %d frames not drawn (policy 'drop')", self.dropped,
                     self.dropped + self.submitted)
        return report

    def abort(self) -> None:
        """Stop without waiting for the queue (an interrupted or failed run keeps what was written)."""
        if self._closed:
            return
        self._closed = True
        if isinstance(self._worker, threading.Thread):
            self._jobs.put(None)
        else:
            self._worker.terminate()
        self._worker.join(timeout=10.0)
        self._forget_queued()

    def _forget_queued(self) -> None:
        """Jobs a dead worker process never read stay in the queue's pipe; without this the
        interpreter would wait for them at exit (multiprocessing joins the queue's feeder thread)."""
        if not self._worker.is_alive() and hasattr(self._jobs, "cancel_join_thread"):
            self._jobs.cancel_join_thread()


def frame_job(result, image: Optional[np.ndarray], title: str, picture: Optional[Path], video: bool,
              side_panels: bool, layer: str) -> dict:
    """The arrays the worker needs for one frame (copies, shrunk: the pipeline may reuse its buffers)."""
    grid = result.grid
    (cx, cy), (lx, ly) = grid.center, grid.length
    return {"cost": np.array(grid[layer], dtype=np.float32), "extent": (cx - lx / 2, cx + lx / 2, cy - ly / 2, cy + ly / 2),
            "image": shrink(image), "mask": shrink(result.mask),
            "pose": tuple(float(v) for v in result.robot_pose()),  # the body's heading (planning/heading.py)
            "title": title, "stamp": float(result.stamp), "picture": str(picture) if picture else None,
            "video": video, "side_panels": side_panels}
