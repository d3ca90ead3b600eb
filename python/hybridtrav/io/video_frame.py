"""A drive-video picture drawn with array operations: the Fig. 4 layout in about 1/50 of matplotlib's time.

The frame pictures (io/figures.py) are drawn with matplotlib: 0.3-0.4 s each on one core, which the
render worker can afford for a PNG every few frames but which, for the video of a long recording, takes
a core away from the pipeline (on 2 cores the segmenter and the mapper need both). The video does not
need axes ticks or anti-aliased text; it needs the same content in the same place: the camera image
(top left), the semantic mask in the ontology's colours with the classes it holds named (bottom
left), the cost map with the same colours as the pictures (light = free, dark red = costly, black =
lethal, grey = unknown), the robot's arrow and the title. Everything here is a lookup table, a
nearest-neighbour resize and a few OpenCV primitives: about 5 ms per 1200 x 600 picture.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from hybridtrav.io.figures import COST_STOPS, FRAME_SIZE, ROBOT_COLOUR, UNKNOWN_COLOUR, CostMapView
from hybridtrav.semantics import ontology


def _rgb(hex_colour: str) -> tuple[int, int, int]:
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


UNKNOWN_RGB, LETHAL_RGB, ROBOT_RGB = _rgb(UNKNOWN_COLOUR), (0, 0, 0), _rgb(ROBOT_COLOUR)
BACKGROUND, TEXT_RGB = 255, (20, 20, 20)
LEFT_WIDTH, TITLE_HEIGHT, MARGIN = 480, 34, 8
CLASSES_NAMED = 6  # the most frequent classes of the mask get a swatch and a name


def cost_lut() -> np.ndarray:
    """(256, 3) uint8: the colour of cost k / 255, linear between io.figures' stops as matplotlib's
    ``LinearSegmentedColormap.from_list`` interpolates them."""
    stops = np.array([_rgb(c) for c in COST_STOPS], np.float64)
    positions = np.linspace(0.0, 1.0, len(stops))
    levels = np.linspace(0.0, 1.0, 256)
    return np.stack([np.interp(levels, positions, stops[:, ch]) for ch in range(3)], axis=1).round().astype(np.uint8)


_COST_LUT = cost_lut()
_CLASSES = {c.raw_id: c for c in ontology.CLASSES}


def colour_cost(cost: np.ndarray) -> np.ndarray:
    """(rows, cols) cost -> (rows, cols, 3) uint8 with row 0 at the top = the largest y (origin lower)."""
    cost = np.asarray(cost, np.float32)[::-1]
    index = np.clip(np.nan_to_num(cost, nan=0.0) * 255.0 + 0.5, 0, 255).astype(np.uint8)
    pixels = _COST_LUT[index]
    pixels[cost >= 1.0] = LETHAL_RGB
    pixels[~np.isfinite(cost)] = UNKNOWN_RGB
    return pixels


def _fit(picture: np.ndarray, width: int, height: int) -> tuple[np.ndarray, tuple[int, int, int, int]]:
    """``picture`` resized (nearest neighbour, aspect kept) and centred on a white (height, width) panel;
    with the box (x0, y0, w, h) it fills."""
    import cv2

    panel = np.full((height, width, 3), BACKGROUND, np.uint8)
    scale = min(width / picture.shape[1], height / picture.shape[0])
    w, h = max(1, int(picture.shape[1] * scale)), max(1, int(picture.shape[0] * scale))
    x0, y0 = (width - w) // 2, (height - h) // 2
    panel[y0:y0 + h, x0:x0 + w] = cv2.resize(np.ascontiguousarray(picture), (w, h), interpolation=cv2.INTER_NEAREST)
    return panel, (x0, y0, w, h)


def _text(canvas: np.ndarray, text: str, x: int, y: int, scale: float = 0.5, colour=TEXT_RGB) -> None:
    import cv2

    cv2.putText(canvas, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv2.LINE_AA)


def _class_key(panel: np.ndarray, mask: np.ndarray) -> None:
    """Swatches and names of the mask's most frequent classes, along the panel's bottom edge."""
    counts = np.bincount(np.asarray(mask, np.uint8).ravel(), minlength=256)
    order = [int(i) for i in np.argsort(-counts, kind="stable") if counts[i] and int(i) in _CLASSES][:CLASSES_NAMED]
    x, y = 4, panel.shape[0] - 6
    for raw in order:
        name = _CLASSES[raw].name
        width = 16 + 7 * len(name)
        if x + width > panel.shape[1]:
            break
        panel[y - 11:y + 1, x:x + 12] = _CLASSES[raw].rgb
        panel[y - 11:y + 1, x + 13:x + width] = BACKGROUND
        _text(panel, name, x + 14, y - 1, 0.38)
        x += width + 6


def _robot(panel: np.ndarray, pose: tuple[float, float, float], extent, box: tuple[int, int, int, int]) -> None:
    import cv2

    x0, y0, w, h = box
    xmin, xmax, ymin, ymax = extent
    x, y, yaw = pose
    px, py = x0 + (x - xmin) / (xmax - xmin) * w, y0 + (ymax - y) / (ymax - ymin) * h
    metres = w / (xmax - xmin)
    tip = (px + 1.5 * metres * np.cos(yaw), py - 1.5 * metres * np.sin(yaw))
    cv2.arrowedLine(panel, (int(round(px)), int(round(py))), (int(round(tip[0])), int(round(tip[1]))),
                    ROBOT_RGB, 3, cv2.LINE_AA, tipLength=0.4)


def compose_video_frame(view: CostMapView, image: Optional[np.ndarray] = None, mask: Optional[np.ndarray] = None,
                        robot_pose: Optional[tuple[float, float, float]] = None, title: str = "") -> np.ndarray:
    """The (600, 1200, 3) uint8 RGB video picture (layout in the module docstring; the size of
    io.figures.FRAME_SIZE, so a run's video has one size whichever drawer made its frames)."""
    width, height = FRAME_SIZE
    canvas = np.full((height, width, 3), BACKGROUND, np.uint8)
    half = height // 2
    for row, picture, label in ((0, image, "camera"), (1, mask, "semantic mask")):
        top = row * half
        if picture is None:
            _text(canvas, f"{label}: none in this frame", 12, top + half // 2)
            continue
        shown = ontology.colorize(picture) if picture.ndim == 2 else picture[..., :3]
        panel, _ = _fit(shown, LEFT_WIDTH, half - 2)
        if picture.ndim == 2:
            _class_key(panel, picture)
        canvas[top:top + half - 2, :LEFT_WIDTH] = panel
    side = min(width - LEFT_WIDTH - 3 * MARGIN - 40, height - TITLE_HEIGHT - 2 * MARGIN)
    x0, y0 = LEFT_WIDTH + 2 * MARGIN, TITLE_HEIGHT + MARGIN
    cost = colour_cost(view.cost)
    canvas[y0:y0 + side, x0:x0 + side], (bx, by, bw, bh) = _fit(cost, side, side)
    if robot_pose is not None:
        _robot(canvas, robot_pose, view.extent, (x0 + bx, y0 + by, bw, bh))
    bar_x = x0 + side + MARGIN  # the colour key: free at the bottom, lethal (black) on top
    canvas[y0:y0 + side, bar_x:bar_x + 14] = _COST_LUT[np.linspace(255, 0, side).astype(np.uint8)][:, None]
    canvas[y0:y0 + 10, bar_x:bar_x + 14] = LETHAL_RGB
    for label, y in (("lethal", y0 + 10), ("1", y0 + 24), ("0", y0 + side)):
        _text(canvas, label, bar_x + 18, y, 0.4)
    _text(canvas, title or "traversability cost map", x0, TITLE_HEIGHT - 10, 0.6)
    return canvas
