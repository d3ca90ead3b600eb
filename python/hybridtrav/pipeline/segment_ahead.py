"""Replay with the next frame's image segmented while the current frame is mapped.

On a CPU the network is most of a hybrid frame's time (ERFNet: ~85-110 ms of ~140 ms on 2 AVX2
cores) and the rest (mapping, geometry, projection, fusion: C++ that releases the GIL) needs no
mask until the projection. Segmentation of frame i+1 depends only on frame i+1's image, camera and
pose, so a background thread can run it while the main thread maps and generates frame i: the two
halves then share the cores instead of taking turns. The maps are the same as in order (the masks are
handed over in frame order; a test compares the layers), and an error in a frame's segmentation is
raised when that frame comes up, with the same message.

Loading the frame from the source (image decode, cloud read) happens in the same thread, so it is
hidden as well. At most one frame is in flight; at the end, or when the run stops early, the thread
finishes the frame in hand (one segmentation) and is joined.
"""

from __future__ import annotations

import time
from concurrent.futures import ThreadPoolExecutor
from typing import Iterable, Iterator, Optional

from hybridtrav.pipeline.frame import Frame

__all__ = ["SegmentedFrame", "segment_ahead"]

SegmentedFrame = tuple[Frame, tuple, float]  # (frame, (observation, segment seconds), load seconds)


def _load_and_segment(iterator: Iterator[Frame], pipeline) -> Optional[SegmentedFrame]:
    start = time.perf_counter()
    try:
        frame = next(iterator)
    except StopIteration:
        return None
    loaded = time.perf_counter()
    observation = pipeline.segment_observation(frame)
    return frame, (observation, time.perf_counter() - loaded), loaded - start


def segment_ahead(frames: Iterable[Frame], pipeline, limit: Optional[int] = None) -> Iterator[SegmentedFrame]:
    """Yield (frame, (observation, seconds), load seconds) for at most ``limit`` frames, each one's
    segmentation done in a background thread while the caller works on the one before."""
    iterator = iter(frames)
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="hybridtrav-segment") as pool:
        pending = pool.submit(_load_and_segment, iterator, pipeline) if limit is None or limit > 0 else None
        handed = 0
        while pending is not None:
            item = pending.result()  # re-raises the frame's error here, in frame order
            if item is None:
                return
            handed += 1
            more = limit is None or handed < limit
            pending = pool.submit(_load_and_segment, iterator, pipeline) if more else None
            yield item
