"""Fig. 4 style pictures and the drive animation are written, atomically, with the expected content."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from hybridtrav.io.figures import CostMapView, render_frame, write_animation


def test_render_frame_and_animation(tmp_path):
    cost = np.linspace(0, 1, 400, dtype=np.float32).reshape(20, 20)
    cost[5:8, 5:8] = np.nan
    view = CostMapView(cost=cost, extent=(-5.0, 5.0, -5.0, 5.0))
    image = np.zeros((40, 64, 3), np.uint8)
    mask = np.full((40, 64), 3, np.uint8)  # grass
    paths = []
    for i in range(2):
        paths.append(render_frame(tmp_path / f"f{i}.png", view, image, mask, robot_pose=(0.0, 0.0, 0.5 * i),
                                  path_xy=np.array([[0.0, 0.0], [3.0, 2.0]]), goal_xy=(3.0, 2.0)))
    picture = np.asarray(Image.open(paths[0]).convert("RGB"))
    assert picture.shape == (600, 1200, 3)
    # The mask panel is grass green (0, 102, 0) somewhere in the lower left quarter.
    lower_left = picture[300:, :500].reshape(-1, 3)
    assert (np.abs(lower_left.astype(int) - (0, 102, 0)).sum(axis=1) < 10).any()
    gif = write_animation(paths, tmp_path / "drive.gif")
    with Image.open(gif) as animation:
        assert animation.n_frames == 2
    assert not list(tmp_path.glob(".*.tmp"))  # no temp files left behind


def test_animation_needs_frames(tmp_path):
    with pytest.raises(ValueError, match="at least one frame"):
        write_animation([], tmp_path / "x.gif")
