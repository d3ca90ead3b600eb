"""Give the C library's free heap memory back to the system during a long run.

Segmenting one frame ahead in a thread (pipeline/segment_ahead.py) makes arrays of a few hundred KB
on one thread that the other frees. glibc keeps such freed memory in its heaps instead of returning it,
so over a long recording the process's resident memory grew about 75 KB per frame (417 MiB over 5,400
frames of the long-recording benchmark) although nothing was leaked: ``malloc_trim(0)`` every 100
frames brought it back to flat (measured: +39 MiB over 400 frames without, +4 MiB with, the growth of
the whole-drive tiles included). Elsewhere than glibc this does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import functools

__all__ = ["TRIM_EVERY", "release_free_heap"]

TRIM_EVERY = 100  # frames; a trim costs a few milliseconds


@functools.lru_cache(maxsize=1)
def _malloc_trim():
    name = ctypes.util.find_library("c")
    try:
        trim = ctypes.CDLL(name).malloc_trim if name else None
    except (OSError, AttributeError):  # not glibc (musl, macOS): nothing to do
        return None
    if trim is not None:
        trim.argtypes, trim.restype = [ctypes.c_size_t], ctypes.c_int
    return trim


def release_free_heap() -> bool:
    """Return the heap's free memory to the system where the C library can (glibc); True if it ran."""
    trim = _malloc_trim()
    if trim is None:
        return False
    trim(0)
    return True
