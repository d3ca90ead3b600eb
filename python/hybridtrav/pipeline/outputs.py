"""Everything a run writes, each file atomically, into one output folder; sized for long recordings.

Per frame: the cost map in the bags (``cost_map.bag`` for ROS 1, ``cost_map_ros2/`` for ROS 2:
nav_msgs/OccupancyGrid and grid_map_msgs/GridMap, every ``bag_every``-th frame, streamed to disk by
the bag writers), the frame handed to the background render worker (pipeline/render_worker.py) for
the drive video ``drive.mp4`` (at the data's real rate) and, when ``pictures`` is on, a Fig. 4 style
picture ``frames/NNNNNN.png`` every ``pictures_every``-th frame; with ``rerun: true`` the recording
``run.rrd``. At the end: the nav2 map_server map of the last frame (``cost_map.yaml`` + image), all
layers of the last frame (``layers.npz``), the picture with the planned path (``cost_map.png``) and the
whole drive (``global_map/`` tile set, ``whole_drive.npz``, nav2 ``whole_drive.yaml``). A bag is
published only when the run ends normally or is interrupted cleanly; files written for finished
frames stay readable whatever happens later. Memory does not grow with the run's length.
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
VIDEO_NAME = "drive.mp4"


def robot_pose_2d(T_map_lidar: np.ndarray) -> tuple[float, float, float]:
    """(x, y, yaw) of a 4x4 pose."""
    return float(T_map_lidar[0, 3]), float(T_map_lidar[1, 3]), float(np.arctan2(T_map_lidar[1, 0], T_map_lidar[0, 0]))


def cost_view(grid, layer: str = FUSED_COST):
    """The figures' view of a layer: the array and its metric extent."""
    from hybridtrav.io.figures import CostMapView

    (cx, cy), (lx, ly) = grid.center, grid.length
    return CostMapView(cost=np.array(grid[layer]), extent=(cx - lx / 2, cx + lx / 2, cy - ly / 2, cy + ly / 2))


class RunOutputs:
    """Writes a run's outputs into ``folder`` (created if needed; refused clearly if unwritable).

    ``global_map`` (a WholeDriveMap, usually the pipeline's) is written out by ``finish``."""

    def __init__(self, folder: str | Path, settings: OutputSettings, global_map=None):
        self.folder = Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise PermissionError(f"cannot create output folder {self.folder}: {error}") from None
        check_output_folder(self.folder)
        self.settings = settings
        self.global_map = global_map
        self._bags = []
        self.last: Optional[PipelineResult] = None
        self._frames = 0
        self._last_in_bags = -1
        self._rerun = None
        self._render = None
        self._render_wanted = settings.pictures or settings.animation
        self._first_stamp: Optional[float] = None
        self._side_panels: Optional[bool] = None
        self.render_report: dict = {}

    def __enter__(self) -> "RunOutputs":
        from hybridtrav.io.bag_writer import CostMapBagWriter

        if self.settings.rerun:
            from hybridtrav.io.rerun_log import RerunRecording

            self._rerun = RerunRecording(self.folder / "run.rrd")
        for kind in self.settings.bags:
            path = self.folder / ("cost_map.bag" if kind == "ros1" else "cost_map_ros2")
            try:
                self._bags.append(CostMapBagWriter(path, grid_map_layers=list(self.settings.bag_layers),
                                                   compress=self.settings.bag_compression).__enter__())
            except ImportError as error:
                log.warning("not writing %s: %s", path.name, error)
        if self._render_wanted:  # started now, so that it is ready (imports done) by the first frame
            self._start_render()
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is not None:
            self.abort()

    def _start_render(self) -> None:
        from hybridtrav.pipeline.render_worker import RenderWorker

        video = None
        if self.settings.animation:
            from hybridtrav.io.video import require_imageio_ffmpeg

            try:
                require_imageio_ffmpeg()
                video = self.folder / VIDEO_NAME
            except ImportError as error:
                log.warning("not writing %s: %s", VIDEO_NAME, error)
        if video is None and not self.settings.pictures:
            self._render_wanted = False
            return
        self._render = RenderWorker(video, fps=self.settings.video_fps, queue_size=self.settings.render_queue,
                                    when_busy=self.settings.render_when_busy, kind=self.settings.render_worker,
                                    video_style=self.settings.video_style)

    def _hand_to_renderer(self, index: int, result: PipelineResult, image: Optional[np.ndarray]) -> None:
        from hybridtrav.io.figures import frame_title
        from hybridtrav.pipeline.render_worker import frame_job

        count = self._frames
        picture = self.settings.pictures and count % self.settings.pictures_every == 0
        video = self.settings.animation and count % self.settings.animation_every == 0
        if not (picture or video) or self._render is None:
            return
        if self._first_stamp is None:  # one layout for the whole run: every video frame has one size
            self._first_stamp = result.stamp
            self._side_panels = image is not None or result.mask is not None
        job = frame_job(result, image, frame_title(index, result.stamp, self._first_stamp),
                        self.folder / "frames" / f"{index:06d}.png" if picture else None, video,
                        self._side_panels, FUSED_COST)
        self._render.submit(job)

    def add_frame(self, index: int, result: PipelineResult, image: Optional[np.ndarray]) -> None:
        """Record one generated map: bags (every ``bag_every``-th frame), picture and video frame."""
        if self._frames % self.settings.bag_every == 0:
            for bag in self._bags:
                bag.write(result.grid, result.stamp)
            self._last_in_bags = self._frames
        if self._render_wanted:
            self._hand_to_renderer(index, result, image)
        self._frames += 1
        self.last = result
        if self._rerun is not None:
            self._rerun.log(index, result, image)

    def finish(self, path_xy: Optional[np.ndarray] = None, goal_xy=None, image=None,
               plan_status: Optional[str] = None) -> dict[str, Path]:
        """Close the bags and the video, write the end-of-run files; returns what was written."""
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
        if self._render is not None:
            self.render_report = self._render.close()
            self._render = None
            if self.render_report.get("video"):
                written["animation"] = Path(self.render_report["video"])
            if self.render_report.get("pictures"):
                written["frame pictures"] = self.folder / "frames"
        if self.last is None:
            return written
        from hybridtrav.io.figures import render_frame
        from hybridtrav.io.npz import save_grid_npz

        grid = self.last.grid
        written["nav2 map"] = self._nav2(self.folder / "cost_map.yaml", grid)
        written["layers"] = save_grid_npz(self.folder / "layers.npz", grid, frame_id="map", stamp=self.last.stamp)
        written["picture"] = render_frame(self.folder / "cost_map.png", cost_view(grid), image=image,
                                          mask=self.last.mask, robot_pose=self.last.robot_pose(),
                                          path_xy=path_xy, goal_xy=goal_xy,
                                          title="fused traversability cost; " + (plan_status or (
                                              "planned path" if path_xy is not None else "no path planned")))
        if self.global_map is not None:
            written.update(self._whole_drive())
        return written

    def _nav2(self, path: Path, grid) -> Path:
        from hybridtrav.io.nav2 import write_nav2_map

        return write_nav2_map(path, grid, layer=FUSED_COST, mode=self.settings.nav2_mode,
                              occupied_thresh=self.settings.occupied_thresh, free_thresh=self.settings.free_thresh)

    def _whole_drive(self) -> dict[str, Path]:
        """The whole drive: the tile set, an npz of every kept layer and a nav2 map of the fused cost."""
        from hybridtrav.pipeline.whole_drive_files import write_whole_drive

        return write_whole_drive(self.global_map, self.folder, self.last.stamp, self.settings)

    def abort(self) -> None:
        """Drop unfinished bags and the unfinished video (earlier outputs are left as they were)."""
        for bag in self._bags:
            bag.abort()
        self._bags.clear()
        if self._rerun is not None:
            self._rerun.abort()
            self._rerun = None
        if self._render is not None:
            self._render.abort()
            self._render = None
            for leftover in self.folder.glob(f".{Path(VIDEO_NAME).stem}.tmp-*.mp4"):
                leftover.unlink(missing_ok=True)
