"""Live mode: the seed paper's asynchronous design on top of the one Pipeline.

Clouds and images arrive on their own threads' queues: a mapping worker integrates clouds as they
come, a segmentation worker turns images into masks, and a timer triggers traversability-map
generation from the latest elevation map and mask every ``generation_period`` seconds. The queues
are short and drop their oldest entry when full (a burst of clouds faster than the mapper), and the
drops are counted, so the map always reflects the newest data. The C++ core releases the GIL, so
the workers really run in parallel with Python code.
"""

from __future__ import annotations

import logging
import queue
import threading
import time
from dataclasses import dataclass
from typing import Callable, Optional

from hybridtrav.pipeline.frame import Frame
from hybridtrav.pipeline.pipeline import Pipeline, PipelineResult

log = logging.getLogger(__name__)


@dataclass
class LiveStats:
    """Counters of the live mode: inputs taken, inputs dropped because a worker was behind, maps made."""

    clouds: int = 0
    images: int = 0
    dropped_clouds: int = 0
    dropped_images: int = 0
    generations: int = 0
    errors: int = 0


class _DropOldestQueue:
    def __init__(self, depth: int):
        self._queue: queue.Queue = queue.Queue(maxsize=depth)

    def put(self, item) -> bool:
        """Put ``item``; returns False when the oldest entry had to be dropped for it."""
        dropped = False
        while True:
            try:
                self._queue.put_nowait(item)
                return not dropped
            except queue.Full:
                try:
                    self._queue.get_nowait()
                    dropped = True
                except queue.Empty:
                    pass

    def get(self, timeout: float):
        return self._queue.get(timeout=timeout)


class LivePipeline:
    """Run a Pipeline asynchronously; ``on_map(result)`` is called with every generated map."""

    def __init__(self, pipeline: Pipeline, on_map: Callable[[PipelineResult], None]):
        self.pipeline = pipeline
        self.on_map = on_map
        settings = pipeline.config.live
        self.period = settings.generation_period
        self._clouds = _DropOldestQueue(settings.cloud_queue)
        self._images = _DropOldestQueue(settings.image_queue)
        self._stop = threading.Event()
        self._new_data = threading.Event()
        self.stats = LiveStats()
        self._threads: list[threading.Thread] = []

    def submit(self, frame: Frame) -> None:
        """Hand a frame to the workers (its cloud to mapping, its image to segmentation)."""
        if frame.points is not None or frame.image is None:
            self.stats.clouds += 1
            if not self._clouds.put(frame):
                self.stats.dropped_clouds += 1
                log.warning("mapper behind: dropped the oldest cloud (%d so far)", self.stats.dropped_clouds)
        if frame.image is not None:
            self.stats.images += 1
            if not self._images.put(frame):
                self.stats.dropped_images += 1

    def start(self) -> "LivePipeline":
        for target, name in ((self._mapping, "mapping"), (self._segmentation, "segmentation"), (self._timer, "generation")):
            thread = threading.Thread(target=target, name=f"hybridtrav-{name}", daemon=True)
            thread.start()
            self._threads.append(thread)
        return self

    def stop(self, timeout: float = 5.0) -> None:
        """Stop the workers (after their current item) and wait for them."""
        self._stop.set()
        for thread in self._threads:
            thread.join(timeout)
        self._threads.clear()

    def __enter__(self) -> "LivePipeline":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()

    def _worker(self, source: _DropOldestQueue, step: Callable[[Frame], object]) -> None:
        while not self._stop.is_set():
            try:
                frame = source.get(timeout=0.05)
            except queue.Empty:
                continue
            try:
                step(frame)
                self._new_data.set()
            except Exception:  # a bad message must not kill the worker: log and go on
                self.stats.errors += 1
                log.exception("live pipeline: frame %s failed", getattr(frame, "index", "?"))

    def _mapping(self) -> None:
        # Only this thread moves and integrates the map; generation reads the mapper's consistent copy.
        self._worker(self._clouds, self.pipeline.map_step)

    def _segmentation(self) -> None:
        self._worker(self._images, self.pipeline.segment_step)

    def _timer(self) -> None:
        next_time = time.monotonic() + self.period
        while not self._stop.wait(max(0.0, next_time - time.monotonic())):
            next_time += self.period
            if not self._new_data.is_set():
                continue
            self._new_data.clear()
            try:
                result = self.pipeline.generate()
                self.stats.generations += 1
                self.on_map(result)
            except Exception:
                self.stats.errors += 1
                log.exception("live pipeline: map generation failed")
