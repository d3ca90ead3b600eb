"""Pictures of the cost map in the style of the seed paper's Fig. 4, and a GIF of frame pictures.

A frame picture shows the camera image (top left), the semantic mask in the ontology's colours with a
legend of the classes it holds (bottom left) and the fused cost map around the robot (right: light =
traversable, dark = costly, black = lethal, grey = unknown), with a key for the robot (arrow), the
start (circle), the goal (star) and the planned path. Without an image and a mask (the `plan`
picture) only the cost map is drawn. ``draw_frame`` gives the RGB pixels (for the video writer,
io/video.py), ``render_frame`` writes them to a PNG atomically.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from hybridtrav.io.atomic import atomic_write
from hybridtrav.semantics import ontology

FRAME_SIZE = (1200, 600)  # pixels of a picture with the side panels (even, as video encoders need)
MAP_ONLY_SIZE = (800, 600)
ROBOT_COLOUR, PATH_COLOUR = "#1b7837", "#2166ac"
# the cost colours (io/video_frame.py draws with the same ones): stops evenly spaced from cost 0 to 1
COST_STOPS = ("#f7f7f2", "#d9ef8b", "#fee08b", "#fc8d59", "#b2182b", "#4d0000")
LETHAL_COLOUR, UNKNOWN_COLOUR = "black", "#9e9e9e"


@dataclass
class CostMapView:
    """A cost layer with its geometry: ``cost[row, col]``, col along x, row along y, and the extent
    (x_min, x_max, y_min, y_max) in metres of the cells' outer edges."""

    cost: np.ndarray
    extent: tuple[float, float, float, float]


def _write_bytes(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(path, "wb") as handle:
        handle.write(data)


def cost_colormap():
    """The cost colour map: white (0, free) through yellow/orange/red to dark red, black for lethal."""
    from matplotlib.colors import LinearSegmentedColormap

    cmap = LinearSegmentedColormap.from_list("hybridtrav_cost", list(COST_STOPS))
    return cmap.with_extremes(over=LETHAL_COLOUR, bad=UNKNOWN_COLOUR)


def _mask_legend(ax, mask: np.ndarray) -> None:
    """A legend of the classes present in the mask, in their colours (the most frequent first)."""
    from matplotlib.patches import Patch

    ids, counts = np.unique(np.asarray(mask), return_counts=True)
    known = {c.raw_id: c for c in ontology.CLASSES}
    order = [int(i) for i in ids[np.argsort(-counts)] if int(i) in known][:10]
    handles = [Patch(facecolor=np.array(known[i].rgb) / 255.0, edgecolor="black", linewidth=0.3,
                     label=known[i].name) for i in order]
    if handles:
        ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7, frameon=False)


def _figure(side_panels: bool):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    width, height = FRAME_SIZE if side_panels else MAP_ONLY_SIZE
    fig = plt.figure(figsize=(width / 100, height / 100), dpi=100)
    # a fixed layout: tight_layout would cost a third of the drawing time of every frame
    if not side_panels:
        fig.subplots_adjust(left=0.1, right=0.9, bottom=0.09, top=0.94)
        return fig, None, None, fig.add_subplot(1, 1, 1)
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 1.3], left=0.01, right=0.93, bottom=0.08, top=0.95,
                            wspace=0.3, hspace=0.12)
    return fig, fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[:, 1])


def draw_frame(
    view: CostMapView,
    image: Optional[np.ndarray] = None,
    mask: Optional[np.ndarray] = None,
    robot_pose: Optional[tuple[float, float, float]] = None,
    path_xy: Optional[np.ndarray] = None,
    goal_xy: Optional[tuple[float, float]] = None,
    title: str = "",
    start_xy: Optional[tuple[float, float]] = None,
    side_panels: Optional[bool] = None,
) -> np.ndarray:
    """The picture as (H, W, 3) uint8 RGB. ``mask`` holds raw class ids. ``side_panels`` (default:
    whether an image or a mask is given) fixes the layout, so every frame of a video has one size."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    if side_panels is None:
        side_panels = image is not None or mask is not None
    fig, ax_image, ax_mask, ax_cost = _figure(side_panels)
    if side_panels:
        for ax, picture, label in ((ax_image, image, "camera"), (ax_mask, mask, "semantic mask")):
            ax.set_axis_off()
            ax.set_title(label if picture is not None else f"{label}: none in this frame", fontsize=9)
            if picture is not None:
                ax.imshow(ontology.colorize(picture) if picture.ndim == 2 else picture)
        if mask is not None:
            _mask_legend(ax_mask, mask)
    cost = np.ma.masked_invalid(view.cost)
    shown = np.where(cost >= 1.0, 1.01, cost)  # lethal drawn with the "over" colour
    im = ax_cost.imshow(shown, origin="lower", extent=view.extent, cmap=cost_colormap(), vmin=0.0, vmax=1.0,
                        interpolation="nearest")
    fig.colorbar(im, ax=ax_cost, fraction=0.046, pad=0.02, label="fused cost (black: lethal, grey: unknown)")
    key = []
    if path_xy is not None and len(path_xy):
        ax_cost.plot(path_xy[:, 0], path_xy[:, 1], color=PATH_COLOUR, linewidth=2.0)
        key.append(Line2D([], [], color=PATH_COLOUR, linewidth=2.0, label="planned path"))
    if start_xy is not None:
        ax_cost.plot(*start_xy, marker="o", markersize=9, color=PATH_COLOUR, markeredgecolor="white")
        key.append(Line2D([], [], marker="o", linestyle="", color=PATH_COLOUR, markeredgecolor="white",
                          markersize=9, label="start"))
    if goal_xy is not None:
        ax_cost.plot(*goal_xy, marker="*", markersize=14, color=PATH_COLOUR, markeredgecolor="white")
        key.append(Line2D([], [], marker="*", linestyle="", color=PATH_COLOUR, markeredgecolor="white",
                          markersize=14, label="goal"))
    if robot_pose is not None:
        x, y, yaw = robot_pose
        ax_cost.arrow(x, y, 1.5 * np.cos(yaw), 1.5 * np.sin(yaw), width=0.25, color=ROBOT_COLOUR, zorder=5)
        key.append(Line2D([], [], marker=">", linestyle="", color=ROBOT_COLOUR, markersize=10,
                          label="robot (heading)"))
    if key:
        ax_cost.legend(handles=key, loc="upper right", fontsize=8, framealpha=0.85)
    ax_cost.set_xlabel("x [m] (map frame)")
    ax_cost.set_ylabel("y [m]")
    ax_cost.set_title(title or "traversability cost map", fontsize=10)
    fig.canvas.draw()
    pixels = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
    plt.close(fig)
    return pixels


def write_png(out_path: Path, pixels: np.ndarray) -> Path:
    """Write (H, W, 3) uint8 pixels as a PNG, atomically."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="PNG")
    out_path = Path(out_path)
    _write_bytes(out_path, buffer.getvalue())
    return out_path


def render_frame(out_path: Path, view: CostMapView, image: Optional[np.ndarray] = None,
                 mask: Optional[np.ndarray] = None, robot_pose: Optional[tuple[float, float, float]] = None,
                 path_xy: Optional[np.ndarray] = None, goal_xy: Optional[tuple[float, float]] = None,
                 title: str = "", start_xy: Optional[tuple[float, float]] = None,
                 side_panels: Optional[bool] = None) -> Path:
    """Draw one picture (see ``draw_frame``) to ``out_path`` (PNG)."""
    return write_png(out_path, draw_frame(view, image, mask, robot_pose, path_xy, goal_xy, title, start_xy,
                                          side_panels))


def write_animation(frame_paths: Sequence[Path], out_path: Path, fps: float = 10.0) -> Path:
    """Join frame pictures into an animated GIF (atomically). Runs use the video (io/video.py)."""
    from PIL import Image

    if not frame_paths:
        raise ValueError("write_animation needs at least one frame picture")
    frames = [Image.open(p).convert("P", palette=Image.Palette.ADAPTIVE, colors=128) for p in frame_paths]
    buffer = io.BytesIO()
    frames[0].save(buffer, format="GIF", save_all=True, append_images=frames[1:],
                   duration=int(1000 / fps), loop=0, optimize=True)
    out_path = Path(out_path)
    _write_bytes(out_path, buffer.getvalue())
    return out_path


def frame_title(index: int, stamp: float, first_stamp: float) -> str:
    """'frame 12, t = 1.2 s' with the time since the run's first frame (not a raw Unix stamp)."""
    return f"frame {index}, t = {stamp - first_stamp:.1f} s"
