"""The hybrid traversability pipeline, written once: the CLI, the live mode and the ROS node call it.

One time step (`Pipeline.process(frame)`, deterministic replay) runs the seed paper's three modules:

1. **elevation mapping**: motion update with the pose covariance, the map follows the robot, the
   LIDAR cloud is integrated (C++, GIL released);
2. **semantic segmentation**: the image becomes a class mask of raw RELLIS-3D ids (TorchScript
   ERFNet, or the ground-truth labels for the oracle);
3. **traversability-map generation**: a consistent copy of the elevation map gets the geometric
   layers (slope, roughness, step height, t_g), the newest mask is projected into it (t_t, with
   occlusion and per-cell class fusion), and eq. 5 fuses both into ``fused_cost``; the generated
   window's layers are absorbed into the whole-drive map (``global_map``), when enabled.

The three modules and eq. 5 are those of "Hybrid Terrain Traversability Analysis in Off-road
Environments" (the seed paper, cited in the README).

The three steps are separate methods so that `LivePipeline` (live.py) can run them asynchronously
(mapping and segmentation on arrival, generation on a timer from the latest map and mask) without
a second copy of the logic. Either sensor may be missing in a frame.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from hybridtrav.config.settings import PipelineConfig
from hybridtrav.layers import FUSED_COST, GEOMETRIC_COST, SEMANTIC_COST, SEMANTIC_MAP_LAYERS
from hybridtrav.pipeline.frame import CameraCalibration, Frame


@dataclass
class SemanticObservation:
    """A class mask with what is needed to project into it: the camera pose and calibration."""

    mask: np.ndarray
    T_camera_map: np.ndarray
    camera: CameraCalibration
    stamp: float
    probabilities: Optional[np.ndarray] = None  # (h, w, K) float32 class probabilities (risk mode)
    channel_ids: tuple = ()                     # raw class id of each probability channel


@dataclass
class PipelineResult:
    """The traversability map after one generation, with the robot pose and per-stage times (s)."""

    grid: object
    stamp: float
    T_map_lidar: np.ndarray
    mask: Optional[np.ndarray] = None
    timings: dict[str, float] = field(default_factory=dict)
    forward: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))  # body x in the LIDAR frame
    T_body_lidar: Optional[np.ndarray] = None

    def robot_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the robot body in the map (planning/heading.py): the goal ahead and the arrow."""
        from hybridtrav.planning.heading import robot_pose_2d

        return robot_pose_2d(self.T_map_lidar, self.forward, self.T_body_lidar)


class Pipeline:
    """Elevation mapping + segmentation + traversability-map generation (see the module docstring)."""

    def __init__(self, config: Optional[PipelineConfig] = None, segmenter=None):
        from hybridtrav.pipeline.build import make_geometry, make_mapper, make_segmenter

        self.config = config or PipelineConfig()
        self.mapper = make_mapper(self.config)
        self.geometry = make_geometry(self.config)
        self.segmenter = segmenter if segmenter is not None else make_segmenter(self.config)
        self._risk = None
        if self.config.fusion.mode == "risk":
            from hybridtrav.pipeline.build import make_risk_fusion
            from hybridtrav.segmentation.probabilities import has_probabilities

            if not has_probabilities(self.segmenter):
                raise ValueError(f"fusion.mode 'risk' needs class probabilities, and the segmenter "
                                 f"{type(self.segmenter).__name__} has no probability output (segment_probabilities); "
                                 "use fusion.mode eq5 or a segmenter with one")
            self._risk = make_risk_fusion(self.config)
        self._projector = None  # owns the per-cell class evidence across frames
        self._projector_key: Optional[tuple] = None
        self._pending: Optional[SemanticObservation] = None
        self._lock = threading.Lock()  # guards the projector and the pending observation
        self.last_pose: Optional[np.ndarray] = None
        self.forward = np.array([1.0, 0.0, 0.0])  # the robot's forward direction in the LIDAR frame
        self.T_body_lidar: Optional[np.ndarray] = None
        self.last_stamp = 0.0
        self.global_map = None  # the whole drive (mapping/global_map.py), fed by generate()
        if self.config.global_map.enabled:
            from hybridtrav.mapping.global_map import WholeDriveMap

            self.global_map = WholeDriveMap(self.config.global_map, self.config.mapper.resolution)

    # --- 1. elevation mapping ----------------------------------------------------------------
    def map_step(self, frame: Frame) -> float:
        """Motion update, map move and cloud integration for one frame; returns the time taken."""
        start = time.perf_counter()
        position = frame.T_map_lidar[:3, 3]
        self.mapper.move_to(float(position[0]), float(position[1]))
        if frame.points is not None and len(frame.points):
            # integrate() runs the motion update from the covariance itself, before fusing the scan
            self.mapper.integrate(frame.points, frame.T_map_lidar, frame.pose_covariance, frame.stamp)
        elif frame.pose_covariance is not None:
            self.mapper.predict(frame.pose_covariance, frame.stamp)
        self.last_pose, self.last_stamp = frame.T_map_lidar, frame.stamp
        self._remember_heading(frame)
        return time.perf_counter() - start

    def _remember_heading(self, frame: Frame) -> None:
        from hybridtrav.planning.heading import forward_in_lidar

        if frame.T_body_lidar is not None:
            self.T_body_lidar = frame.T_body_lidar
            self.forward = forward_in_lidar(T_body_lidar=frame.T_body_lidar)
        elif frame.camera is not None and self.T_body_lidar is None:
            self.forward = forward_in_lidar(T_camera_lidar=frame.camera.T_camera_lidar)

    # --- 2. semantic segmentation ------------------------------------------------------------
    def segment_step(self, frame: Frame) -> Optional[SemanticObservation]:
        """The class mask of the frame's image (None without an image or segmenter), handed to the
        next generation."""
        observation = self.segment_observation(frame)
        if observation is not None:
            self.hand_over(observation)
        return observation

    def hand_over(self, observation: SemanticObservation) -> None:
        """Make ``observation`` the mask the next generation projects."""
        with self._lock:
            self._pending = observation

    def segment_observation(self, frame: Frame) -> Optional[SemanticObservation]:
        """Segment the frame's image without touching the pipeline's state: the part that may run in
        another thread, ahead of the frame's mapping (pipeline/segment_ahead.py)."""
        if frame.image is None or frame.camera is None:
            return None
        size = tuple(self.config.segmentation.mask_size)
        probabilities, channel_ids = None, ()
        try:
            if self._risk is not None:
                result = self.segmenter.segment_probabilities(frame.image, output_size=size, labels=frame.labels)
                mask = None if result is None else result.mask
                if result is not None:
                    probabilities, channel_ids = result.probabilities, result.channel_ids
            else:
                mask = self.segmenter.segment(frame.image, output_size=size, labels=frame.labels)
        except ValueError as error:
            raise ValueError(f"frame {frame.index}: {error}") from None
        if mask is None:
            return None
        T_camera_map = frame.camera.T_camera_lidar @ np.linalg.inv(frame.T_map_lidar)
        return SemanticObservation(np.ascontiguousarray(mask, dtype=np.uint8), T_camera_map, frame.camera,
                                   frame.stamp, probabilities, channel_ids)

    # --- 3. traversability-map generation ----------------------------------------------------
    def generate(self) -> PipelineResult:
        """Build the traversability map from the latest elevation map and the newest mask."""
        from hybridtrav.semantics.fusion import fuse_costs

        timings: dict[str, float] = {}
        start = time.perf_counter()
        grid = self.mapper.map  # a consistent copy
        timings["snapshot"] = time.perf_counter() - start
        t = time.perf_counter()
        self.geometry.compute(grid)
        timings["geometry"] = time.perf_counter() - t
        t = time.perf_counter()
        with self._lock:
            observation, self._pending = self._pending, None
            self._semantic_layers(grid, observation)
        timings["semantics"] = time.perf_counter() - t
        t = time.perf_counter()
        fusion = self.config.fusion
        if FUSED_COST not in grid:
            grid.add_layer(FUSED_COST)
        grid[FUSED_COST] = fuse_costs(grid[SEMANTIC_COST], grid[GEOMETRIC_COST], fusion.alpha, fusion.beta,
                                      one_known=fusion.one_known)
        if self._risk is not None:  # the risk layers beside eq. 5 (docs/risk.md; the geometric uncertainty included)
            self._risk.compute(grid, self._projector.evidence if self._projector is not None else None)
        timings["fusion"] = time.perf_counter() - t
        if self.global_map is not None:  # before the next move takes cells out of the window
            t = time.perf_counter()
            self.global_map.absorb(grid)
            timings["global_map"] = time.perf_counter() - t
        timings["generation"] = time.perf_counter() - start
        pose = self.last_pose if self.last_pose is not None else np.eye(4)
        return PipelineResult(grid=grid, stamp=self.last_stamp, T_map_lidar=pose,
                              mask=observation.mask if observation else None, timings=timings,
                              forward=self.forward.copy(), T_body_lidar=self.T_body_lidar)

    def _semantic_layers(self, grid, observation: Optional[SemanticObservation]) -> None:
        """Write the semantic layers: the projector fuses the new mask (if any) into its evidence."""
        if observation is not None and observation.probabilities is not None:
            height, width = observation.probabilities.shape[:2]
            self._projector_for(observation.camera, (width, height)).project_into(
                grid, T_camera_map=observation.T_camera_map, probabilities=observation.probabilities,
                channel_ids=observation.channel_ids)
        elif observation is not None:
            self._projector_for(observation.camera).project_into(grid, observation.mask, observation.T_camera_map)
        elif self._projector is not None:
            self._projector.project_into(grid)
        else:  # no camera seen yet: the semantic layers are unknown
            for name in SEMANTIC_MAP_LAYERS:
                if name not in grid:
                    grid.add_layer(name)

    def _projector_for(self, camera: CameraCalibration, size: Optional[tuple[int, int]] = None):
        from hybridtrav.pipeline.build import make_projector

        key = (camera.K.tobytes(), camera.distortion.tobytes(), camera.width, camera.height, size)
        if key != self._projector_key:
            projector = make_projector(self.config, camera, size)
            if self._projector is not None:
                projector.evidence = self._projector.evidence  # the evidence outlives a camera change
            self._projector, self._projector_key = projector, key
        return self._projector

    # --- one step, in order ------------------------------------------------------------------
    def process(self, frame: Frame, segmented: Optional[tuple[Optional[SemanticObservation], float]] = None
                ) -> PipelineResult:
        """Run mapping, segmentation and generation for one frame (deterministic replay).

        ``segmented``: (observation, seconds) of this frame's segmentation when it was already done
        (``segment_observation`` in another thread); the map is the same either way."""
        map_time = self.map_step(frame)
        if segmented is None:
            t = time.perf_counter()
            self.segment_step(frame)
            segment_time = time.perf_counter() - t
        else:
            observation, segment_time = segmented
            if observation is not None:
                self.hand_over(observation)
        result = self.generate()
        result.timings = {"mapping": map_time, "segmentation": segment_time, **result.timings}
        return result
