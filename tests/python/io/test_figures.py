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


def test_plan_picture_has_one_panel_and_a_key(tmp_path):
    from hybridtrav.io.figures import MAP_ONLY_SIZE, PATH_COLOUR, draw_frame

    view = CostMapView(cost=np.zeros((20, 20), np.float32), extent=(-5.0, 5.0, -5.0, 5.0))
    pixels = draw_frame(view, path_xy=np.array([[-3.0, -3.0], [3.0, 3.0]]), goal_xy=(3.0, 3.0), start_xy=(-3.0, -3.0))
    assert pixels.shape == (MAP_ONLY_SIZE[1], MAP_ONLY_SIZE[0], 3)  # no empty camera/mask panels
    blue = np.array([int(PATH_COLOUR[i:i + 2], 16) for i in (1, 3, 5)])
    assert (np.abs(pixels.astype(int) - blue).sum(axis=2) < 10).sum() > 200  # path, start, goal and key


def test_mask_legend_names_the_classes_present(monkeypatch):
    import matplotlib.axes

    from hybridtrav.io.figures import draw_frame

    labels = []
    original = matplotlib.axes.Axes.legend

    def spy(self, *args, **kwargs):
        labels.append([h.get_label() for h in kwargs.get("handles", [])])
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.axes.Axes, "legend", spy)
    mask = np.full((40, 64), 3, np.uint8)  # grass
    mask[:10] = 7  # sky
    draw_frame(CostMapView(np.zeros((4, 4), np.float32), (0, 1, 0, 1)), np.zeros((40, 64, 3), np.uint8), mask,
               robot_pose=(0.5, 0.5, 0.0))
    assert ["grass", "sky"] in labels
    assert ["robot (heading)"] in labels


def test_frame_titles_count_seconds_from_the_first_frame():
    from hybridtrav.io.figures import frame_title

    assert frame_title(12, 1_700_000_001.25, 1_700_000_000.0) == "frame 12, t = 1.2 s"
