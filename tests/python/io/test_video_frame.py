"""The array-drawn video picture: colours as the matplotlib pictures, content where it belongs."""

import numpy as np
import pytest

from hybridtrav.io.figures import FRAME_SIZE, CostMapView, cost_colormap
from hybridtrav.io.video_frame import (
    LEFT_WIDTH,
    MARGIN,
    ROBOT_RGB,
    TITLE_HEIGHT,
    colour_cost,
    compose_video_frame,
    cost_lut,
)


def test_cost_colours_match_the_picture_colour_map():
    reference = (cost_colormap()(np.linspace(0.0, 1.0, 256))[:, :3] * 255.0).round()
    assert np.abs(cost_lut().astype(float) - reference).max() <= 1.0


def test_lethal_unknown_and_free_cells_and_the_row_order():
    cost = np.array([[0.0, 1.0], [np.nan, 0.5]], np.float32)  # row 0 = smallest y
    pixels = colour_cost(cost)
    assert tuple(pixels[1, 0]) == (0xF7, 0xF7, 0xF2)  # free, drawn in the bottom row
    assert tuple(pixels[1, 1]) == (0, 0, 0)  # lethal is black
    assert tuple(pixels[0, 0]) == (158, 158, 158)  # unknown is grey, top row = largest y
    assert tuple(pixels[0, 1]) == tuple(cost_lut()[128])  # 0.5 * 255 + 0.5 rounds to level 128


def _map_box():
    width, height = FRAME_SIZE
    side = min(width - LEFT_WIDTH - 3 * MARGIN - 40, height - TITLE_HEIGHT - 2 * MARGIN)
    return LEFT_WIDTH + 2 * MARGIN, TITLE_HEIGHT + MARGIN, side


def test_a_lethal_block_and_the_robot_land_where_the_map_puts_them():
    cost = np.zeros((400, 400), np.float32)
    cost[300:340, 40:80] = 1.0  # x in [-16, -12) m, y in [10, 14) m on a 40 m map centred at 0
    picture = compose_video_frame(CostMapView(cost, (-20.0, 20.0, -20.0, 20.0)), robot_pose=(5.0, -5.0, 0.0))
    assert picture.shape == (FRAME_SIZE[1], FRAME_SIZE[0], 3) and picture.dtype == np.uint8
    x0, y0, side = _map_box()
    scale = side / 40.0

    def pixel(x, y):
        return picture[int(y0 + (20.0 - y) * scale), int(x0 + (x + 20.0) * scale)]

    assert tuple(pixel(-14.0, 12.0)) == (0, 0, 0)
    assert tuple(pixel(-10.0, 12.0)) == (0xF7, 0xF7, 0xF2)
    # the arrow points along +x from (5, -5): its shaft is robot green 1 m ahead, nothing behind
    assert tuple(pixel(6.0, -5.0)) == ROBOT_RGB
    assert tuple(pixel(4.0, -5.0)) == (0xF7, 0xF7, 0xF2)
    turned = compose_video_frame(CostMapView(cost, (-20.0, 20.0, -20.0, 20.0)), robot_pose=(5.0, -5.0, np.pi / 2))
    assert tuple(turned[int(y0 + 24.0 * scale), int(x0 + 25.0 * scale)]) == ROBOT_RGB  # (5, -4): +y is up


def test_camera_and_mask_panels_with_the_mask_classes_named():
    image = np.full((400, 640, 3), (10, 200, 30), np.uint8)
    mask = np.full((400, 640), 3, np.uint8)  # grass
    mask[:, :100] = 17  # person
    picture = compose_video_frame(CostMapView(np.zeros((10, 10), np.float32), (0, 1, 0, 1)), image, mask)
    assert tuple(picture[150, 240]) == (10, 200, 30)  # the camera panel, top left, fills 480 x 300
    from hybridtrav.semantics import ontology

    grass = next(c for c in ontology.CLASSES if c.raw_id == 3)
    assert tuple(picture[420, 300]) == tuple(grass.rgb)
    key_row = picture[FRAME_SIZE[1] // 2 + 280: FRAME_SIZE[1] // 2 + 292, :LEFT_WIDTH].reshape(-1, 3)
    assert (key_row == grass.rgb).all(axis=1).any()  # a swatch in the key (most frequent class first)


def test_missing_panels_are_labelled_not_left_black():
    picture = compose_video_frame(CostMapView(np.zeros((10, 10), np.float32), (0, 1, 0, 1)))
    left = picture[:, :LEFT_WIDTH]
    assert (left == 255).mean() > 0.95 and (left < 100).any()  # white panels with the "none" text


@pytest.mark.parametrize("style", ["fast", "figure"])
def test_the_render_worker_writes_a_video_with_either_style(tmp_path, style):
    pytest.importorskip("imageio_ffmpeg")
    from hybridtrav.io.video import probe_video
    from hybridtrav.pipeline.render_worker import RenderWorker

    worker = RenderWorker(tmp_path / "v.mp4", fps=10.0, when_busy="wait", kind="thread", video_style=style)
    for i in range(3):
        worker.submit({"cost": np.zeros((20, 20), np.float32), "extent": (0, 2, 0, 2), "image": None, "mask": None,
                       "pose": (1.0, 1.0, 0.0), "title": f"frame {i}", "stamp": 0.1 * i, "picture": None,
                       "video": True, "side_panels": True})
    report = worker.close()
    assert report["error"] is None and report["video_pictures"] == 3
    frames, _fps, size = probe_video(tmp_path / "v.mp4")
    assert frames == 3 and size == FRAME_SIZE


def test_an_unknown_video_style_is_refused():
    from hybridtrav.pipeline.render_worker import RenderWorker

    with pytest.raises(ValueError, match="video_style"):
        RenderWorker(None, kind="thread", video_style="pretty")
