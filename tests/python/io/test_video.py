"""The drive video: written frame by frame, at the data's real rate whatever the picture spacing."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.io.video import VideoWriter, probe_video

pytest.importorskip("imageio_ffmpeg")


def picture(level: int) -> np.ndarray:
    return np.full((60, 80, 3), level, np.uint8)


def test_pictures_are_held_until_the_next_stamp(tmp_path):
    path = tmp_path / "drive.mp4"
    with VideoWriter(path, fps=10) as video:
        # 10 Hz, then a picture only every 0.5 s (every 5th frame), then a 1 h jump (cut to 5 s)
        for i, stamp in enumerate([100.0, 100.1, 100.2, 100.7, 3700.7]):
            video.add(picture(40 * i), stamp)
    # 1 + 1 + 5 video frames between the first four stamps, 50 for the cut gap, 1 for the last picture
    assert video.frames_written == 58
    count, fps, size = probe_video(path)
    assert (count, fps, size) == (58, 10.0, (80, 60))
    assert not list(tmp_path.glob(".*tmp*"))


def test_stamps_that_do_not_advance_get_one_frame_each(tmp_path):
    video = VideoWriter(tmp_path / "d.mp4", fps=5)
    for _ in range(4):
        video.add(picture(0), 0.0)
    video.close()
    assert video.frames_written == 4


def test_bad_pictures_and_paths_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"\.mp4"):
        VideoWriter(tmp_path / "d.gif")
    video = VideoWriter(tmp_path / "d.mp4")
    with pytest.raises(ValueError, match="uint8"):
        video.add(np.zeros((60, 80, 3), np.float32), 0.0)
    with pytest.raises(ValueError, match="even"):
        video.add(np.zeros((61, 80, 3), np.uint8), 0.0)
    video.add(picture(0), 0.0)
    with pytest.raises(ValueError, match="every video picture must be 80x60"):
        video.add(np.zeros((62, 80, 3), np.uint8), 0.1)
    video.abort()
    assert not list(tmp_path.iterdir())
