"""Pictures of the cost map in the style of the seed paper's Fig. 4, and an animation of a drive.

Each frame picture shows the camera image (top left), the semantic mask in the ontology's colours
(bottom left) and the fused cost map around the robot (right: light = traversable, dark = costly,
black = lethal, grey hatching = unknown), with the robot's pose and, when given, the planned path.
Files are written atomically.
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from hybridtrav.io.atomic import atomic_write
from hybridtrav.semantics import ontology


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

    cmap = LinearSegmentedColormap.from_list(
        "hybridtrav_cost", ["#f7f7f2", "#d9ef8b", "#fee08b", "#fc8d59", "#b2182b", "#4d0000"]
    )
    return cmap.with_extremes(over="black", bad="#9e9e9e")


def render_frame(
    out_path: Path,
    view: CostMapView,
    image: Optional[np.ndarray] = None,
    mask: Optional[np.ndarray] = None,
    robot_pose: Optional[tuple[float, float, float]] = None,
    path_xy: Optional[np.ndarray] = None,
    goal_xy: Optional[tuple[float, float]] = None,
    title: str = "",
) -> Path:
    """Draw one Fig. 4 style picture to ``out_path`` (PNG). ``mask`` holds raw class ids."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(12, 6), dpi=100)
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 1.3])
    ax_image = fig.add_subplot(grid[0, 0])
    ax_mask = fig.add_subplot(grid[1, 0])
    ax_cost = fig.add_subplot(grid[:, 1])
    for ax, picture, label in ((ax_image, image, "camera"), (ax_mask, mask, "semantic mask")):
        ax.set_axis_off()
        ax.set_title(label, fontsize=9)
        if picture is not None:
            ax.imshow(ontology.colorize(picture) if picture.ndim == 2 else picture)
    cost = np.ma.masked_invalid(view.cost)
    shown = np.where(cost >= 1.0, 1.01, cost)  # lethal drawn with the "over" colour
    im = ax_cost.imshow(shown, origin="lower", extent=view.extent, cmap=cost_colormap(), vmin=0.0, vmax=1.0,
                        interpolation="nearest")
    fig.colorbar(im, ax=ax_cost, fraction=0.046, pad=0.02, label="fused cost (black: lethal, grey: unknown)")
    if path_xy is not None and len(path_xy):
        ax_cost.plot(path_xy[:, 0], path_xy[:, 1], color="#2166ac", linewidth=2.0, label="planned path")
    if goal_xy is not None:
        ax_cost.plot(*goal_xy, marker="*", markersize=14, color="#2166ac", markeredgecolor="white")
    if robot_pose is not None:
        x, y, yaw = robot_pose
        ax_cost.arrow(x, y, 1.5 * np.cos(yaw), 1.5 * np.sin(yaw), width=0.25, color="#1b7837", zorder=5)
    ax_cost.set_xlabel("x [m] (map frame)")
    ax_cost.set_ylabel("y [m]")
    ax_cost.set_title(title or "traversability cost map", fontsize=10)
    buffer = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    out_path = Path(out_path)
    _write_bytes(out_path, buffer.getvalue())
    return out_path


def write_animation(frame_paths: Sequence[Path], out_path: Path, fps: float = 5.0) -> Path:
    """Join frame pictures into an animated GIF (atomically)."""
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
