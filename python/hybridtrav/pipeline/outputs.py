"""Everything a run writes, each file atomically, into one output folder.

Per frame: a Fig. 4 style picture (``frames/NNNNNN.png``), the cost map in the bags
(``cost_map.bag`` for ROS 1, ``cost_map_ros2/`` for ROS 2: nav_msgs/OccupancyGrid and
grid_map_msgs/GridMap) and, with ``rerun: true``, the rerun recording ``run.rrd``. At the end: the
nav2 map_server map of the last frame (``cost_map.yaml`` + image), all layers of the last frame
(``layers.npz``) and the animation (``drive.gif``). A bag is published only when the run ends
normally or is interrupted cleanly; files written for finished frames stay readable whatever
happens later.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Optional

import numpy as np

from hybridtrav.config.settings import OutputSettings
from hybridtrav.io.atomic import check_output_folder
from hybridtrav.layers import FUSED_COST
from hybridtrav.pipeline.pipeline import PipelineResult

log = logging.getLogger(__name__)


def robot_pose_2d(T_map_lidar: np.ndarray) -> tuple[float, float, float]:
    """(x, y, yaw) of a 4x4 pose."""
    return float(T_map_lidar[0, 3]), float(T_map_lidar[1, 3]), float(np.arctan2(T_map_lidar[1, 0], T_map_lidar[0, 0]))


def cost_view(grid, layer: str = FUSED_COST):
    """The figures' view of a layer: the array and its metric extent."""
    from hybridtrav.io.figures import CostMapView

    (cx, cy), (lx, ly) = grid.center, grid.length
    return CostMapView(cost=np.array(grid[layer]), extent=(cx - lx / 2, cx + lx / 2, cy - ly / 2, cy + ly / 2))


class RunOutputs:
    """Writes a run's outputs into ``folder`` (created if needed; refused clearly if unwritable)."""

    def __init__(self, folder: str | Path, settings: OutputSettings):
        self.folder = Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise PermissionError(f"cannot create output folder {self.folder}: {error}") from None
        check_output_folder(self.folder)
        self.settings = settings
        self.frame_pictures: list[Path] = []
        self._bags = []
        self.last: Optional[PipelineResult] = None
        self._frames = 0
        self._last_in_bags = -1
        self._rerun = None

    def __enter__(self) -> "RunOutputs":
        from hybridtrav.io.bag_writer import CostMapBagWriter

        if self.settings.rerun:
            from hybridtrav.io.rerun_log import RerunRecording

            self._rerun = RerunRecording(self.folder / "run.rrd")
        for kind in self.settings.bags:
            path = self.folder / ("cost_map.bag" if kind == "ros1" else "cost_map_ros2")
            try:
                self._bags.append(CostMapBagWriter(path, grid_map_layers=list(self.settings.bag_layers)).__enter__())
            except ImportError as error:
                log.warning("not writing %s: %s", path.name, error)
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.abort()

    def add_frame(self, index: int, result: PipelineResult, image: Optional[np.ndarray]) -> None:
        """Record one generated map: bags (every ``bag_every``-th frame), and the frame's picture."""
        if self._frames % self.settings.bag_every == 0:
            for bag in self._bags:
                bag.write(result.grid, result.stamp)
            self._last_in_bags = self._frames
        self._frames += 1
        self.last = result
        if self._rerun is not None:
            self._rerun.log(index, result, image)
        if self.settings.pictures:
            from hybridtrav.io.figures import render_frame

            picture = render_frame(self.folder / "frames" / f"{index:06d}.png", cost_view(result.grid), image=image,
                                   mask=result.mask, robot_pose=result.robot_pose(),
                                   title=f"frame {index}, t = {result.stamp:.1f} s")
            self.frame_pictures.append(picture)

    def finish(self, path_xy: Optional[np.ndarray] = None, goal_xy=None, image=None,
               plan_status: Optional[str] = None) -> dict[str, Path]:
        """Close the bags and write the end-of-run files; returns what was written."""
        written: dict[str, Path] = {}
        if self.last is not None and self._last_in_bags != self._frames - 1:
            for bag in self._bags:
                bag.write(self.last.grid, self.last.stamp)
        for bag in self._bags:
            written[bag.path.name] = bag.close()
        self._bags.clear()
        if self._rerun is not None:
            written["rerun recording"] = self._rerun.close()
            self._rerun = None
        if self.last is None:
            return written
        from hybridtrav.io.figures import render_frame, write_animation
        from hybridtrav.io.nav2 import write_nav2_map
        from hybridtrav.io.npz import save_grid_npz

        grid = self.last.grid
        written["nav2 map"] = write_nav2_map(self.folder / "cost_map.yaml", grid, layer=FUSED_COST,
                                             mode=self.settings.nav2_mode,
                                             occupied_thresh=self.settings.occupied_thresh,
                                             free_thresh=self.settings.free_thresh)
        written["layers"] = save_grid_npz(self.folder / "layers.npz", grid, frame_id="map", stamp=self.last.stamp)
        written["picture"] = render_frame(self.folder / "cost_map.png", cost_view(grid), image=image,
                                          mask=self.last.mask, robot_pose=self.last.robot_pose(),
                                          path_xy=path_xy, goal_xy=goal_xy,
                                          title="fused traversability cost; " + (plan_status or (
                                              "planned path" if path_xy is not None else "no path planned")))
        if self.settings.animation and self.frame_pictures:
            written["animation"] = write_animation(self.frame_pictures, self.folder / "drive.gif")
        return written

    def abort(self) -> None:
        """Drop unfinished bags (earlier outputs are left as they were)."""
        for bag in self._bags:
            bag.abort()
        self._bags.clear()
        if self._rerun is not None:
            self._rerun.abort()
            self._rerun = None
