"""The drive as an MP4 video, written frame by frame (nothing held in memory), at the data's real rate.

Encoding goes through imageio-ffmpeg, whose wheel ships its own ffmpeg binary (no system ffmpeg, no
network): ``pip install 'hybridtrav[video]'`` (or ``pip install imageio-ffmpeg``). The video has a
fixed frame rate; each picture is given with its stamp and shown until the next picture's stamp, so
10 Hz data plays in real time even when pictures were skipped (every N-th frame, or dropped by a busy
render worker): video frame k shows the latest picture stamped at or before ``k / fps`` s after the
first. A stamp that does not advance gets one video frame; a gap is filled for at most
``max_gap_s`` so that a stamp jump cannot make the file explode. The file is encoded under a temporary
name beside the target and renamed into place by ``close()``; ``abort()`` removes it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import numpy as np

INSTALL_HINT = "the video needs imageio-ffmpeg: pip install 'hybridtrav[video]' (or pip install imageio-ffmpeg)"


def require_imageio_ffmpeg():
    """The imageio_ffmpeg module, or ImportError saying what to install."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise ImportError(INSTALL_HINT) from None
    return imageio_ffmpeg


class VideoWriter:
    """Append (H, W, 3) uint8 RGB pictures with their stamps; ``close()`` publishes ``path``."""

    # quality 5 = x264 CRF 25 (imageio-ffmpeg maps 0..10 to CRF 51..0): a long recording's video at about
    # 45 KB per distinct picture instead of 75 KB at 6 (CRF 20), the cost map's cells still sharp
    def __init__(self, path: str | os.PathLike[str], fps: float = 10.0, max_gap_s: float = 5.0, quality: int = 5):
        if fps <= 0 or max_gap_s <= 0:
            raise ValueError(f"fps and max_gap_s must be positive, got {fps}, {max_gap_s}")
        self._ffmpeg = require_imageio_ffmpeg()
        self.path = Path(path)
        if self.path.suffix.lower() != ".mp4":
            raise ValueError(f"the video path must end in .mp4, got {self.path}")
        self.fps, self.max_gap_s, self.quality = float(fps), float(max_gap_s), quality
        self._temp = self.path.with_name(f".{self.path.stem}.tmp-{os.getpid()}.mp4")
        self._encoder = None
        self._size: Optional[tuple[int, int]] = None
        self._pending: Optional[np.ndarray] = None
        self._pending_time = 0.0
        self._first_stamp: Optional[float] = None
        self._shift = 0.0  # seconds of stamp time cut from gaps (or added for stamps that did not advance)
        self.frames_written = 0  # video frames (pictures repeated to keep the real rate included)
        self.pictures = 0

    def _start(self, width: int, height: int) -> None:
        if width % 2 or height % 2:
            raise ValueError(f"video pictures need an even width and height, got {width}x{height}")
        self._size = (width, height)
        self._temp.parent.mkdir(parents=True, exist_ok=True)
        # x264's "veryfast" preset: 1.7 s of CPU per 100 frames of 1200 x 600 instead of 4.3 s with the
        # default "medium" (measured on a 2-core AVX2 EPYC), at about the same size: the encoder runs
        # beside the pipeline on the same cores, so its CPU is the run's
        self._encoder = self._ffmpeg.write_frames(str(self._temp), (width, height), fps=self.fps,
                                                  quality=self.quality, macro_block_size=2,
                                                  output_params=["-preset", "veryfast"])
        self._encoder.send(None)  # start ffmpeg

    def _emit(self, until_time: float) -> None:
        """Write the pending picture (at least once) up to the video frame nearest ``until_time``
        (rounded: stamps far from zero carry float noise of a few microseconds)."""
        data = self._pending.tobytes()
        for _ in range(max(1, round(until_time * self.fps) - self.frames_written)):
            self._encoder.send(data)
            self.frames_written += 1

    def add(self, pixels: np.ndarray, stamp: float) -> None:
        """Append one picture taken at ``stamp`` seconds (any origin: only differences count)."""
        pixels = np.asarray(pixels)
        if pixels.ndim != 3 or pixels.shape[2] != 3 or pixels.dtype != np.uint8:
            raise ValueError(f"video pictures must be (H, W, 3) uint8, got {pixels.shape} {pixels.dtype}")
        height, width = pixels.shape[:2]
        if self._encoder is None:
            self._start(width, height)
            self._first_stamp = float(stamp)
        elif (width, height) != self._size:
            raise ValueError(f"every video picture must be {self._size[0]}x{self._size[1]}, got {width}x{height}")
        time = float(stamp) - self._first_stamp - self._shift
        if self._pending is not None:
            # a stamp that does not advance still gets one frame; a long gap is cut to max_gap_s; the
            # difference shifts the clock for the pictures after it, so the rest plays at the real rate
            wanted = min(max(time, self._pending_time + 1.0 / self.fps), self._pending_time + self.max_gap_s)
            self._shift += time - wanted
            self._emit(wanted)
            time = max(wanted, self.frames_written / self.fps)
        self._pending, self._pending_time = np.ascontiguousarray(pixels), time
        self.pictures += 1

    def close(self) -> Optional[Path]:
        """Finish the video and move it to ``path``; returns it (None when no picture was added)."""
        if self._encoder is None:
            return None
        self._emit(self._pending_time + 1.0 / self.fps)
        self._encoder.close()
        self._encoder = None
        os.replace(self._temp, self.path)
        return self.path

    def abort(self) -> None:
        """Stop encoding and remove the unfinished file."""
        if self._encoder is not None:
            try:
                self._encoder.close()
            except Exception:  # the file is thrown away; a failing ffmpeg must not hide the first error
                pass
            self._encoder = None
        self._temp.unlink(missing_ok=True)

    def __enter__(self) -> "VideoWriter":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


def probe_video(path: str | os.PathLike[str]) -> tuple[int, float, tuple[int, int]]:
    """(frame count, fps, (width, height)) of a video, read back through ffmpeg (for checks)."""
    ffmpeg = require_imageio_ffmpeg()
    reader = ffmpeg.read_frames(str(path))
    meta = reader.__next__()
    count = sum(1 for _ in reader)
    return count, float(meta["fps"]), tuple(meta["size"])
