"""Ground-truth traversability per raster cell: the reference the cost-map pipeline is scored against.

Definition (all on the world's node raster, cell = node, spacing ``res``):

* **semantic cost** ``c_sem``: the cost of the cell's true class (``World.class_raster``: an obstacle
  in the robot's height band, else the ground class) from ``config/semantic_costs.yaml``.
* **slope**: the angle of the plane through the true heights at the cell's neighbours
  ``slope_window_m / 2`` away along x and y (central differences), in degrees.
* **step**: the largest minus the smallest true node height within a square window of side
  ``step_window_m`` centred on the cell (what a wheel straddling it has to climb).
* **lethal** where ``c_sem == 1`` (tree, fence, log, rubble, water, person, vehicle, ...), or
  ``slope > max_slope_deg``, or ``step > max_step_m``.
* **cost** = 1.0 where lethal, else ``c_sem`` (0 free .. <1), the traversability the fused map
  should approach. Cells outside the map do not exist (no NaN in the truth); within half a
  window of the raster border the neighbours are edge-replicated, which flattens slope there.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from hybridtrav.sim.semantics import cost_of
from hybridtrav.sim.world import World


@dataclass(frozen=True)
class RobotLimits:
    """What the robot can climb: slope (deg) over ``slope_window_m``, step (m) within ``step_window_m``."""

    max_slope_deg: float = 30.0
    max_step_m: float = 0.25
    slope_window_m: float = 0.6
    step_window_m: float = 0.3

    def __post_init__(self) -> None:
        for name in ("max_slope_deg", "max_step_m", "slope_window_m", "step_window_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RobotLimits.{name} must be > 0, got {getattr(self, name)}")


@dataclass
class TraversabilityTruth:
    """Rasters on the world's node lattice (ny, nx): cost float32, lethal bool, slope_deg, step_m,
    semantic_cost float32, class_id uint8; plus the lattice ``origin`` and ``resolution``."""

    cost: np.ndarray
    lethal: np.ndarray
    slope_deg: np.ndarray
    step_m: np.ndarray
    semantic_cost: np.ndarray
    class_id: np.ndarray
    origin: tuple[float, float]
    resolution: float
    limits: RobotLimits

    def at(self, x, y) -> np.ndarray:
        """Truth cost at world points (x, y): the value of the nearest cell (NaN outside the map)."""
        ny, nx = self.cost.shape
        i = np.rint((np.asarray(x, dtype=np.float64) - self.origin[0]) / self.resolution)
        j = np.rint((np.asarray(y, dtype=np.float64) - self.origin[1]) / self.resolution)
        ok = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        out = np.full(np.shape(i), np.nan, dtype=np.float32)
        out[ok] = self.cost[j[ok].astype(np.intp), i[ok].astype(np.intp)]
        return out


def semantic_cost_raster(class_id: np.ndarray) -> np.ndarray:
    """Per-cell semantic cost from the cost table; classes without a cost (void, sky) give 0."""
    lut = np.zeros(256, dtype=np.float32)
    for c in np.unique(class_id):
        cost = cost_of(int(c))
        lut[c] = 0.0 if np.isnan(cost) else cost
    return lut[class_id]


def traversability_truth(world: World, limits: RobotLimits = RobotLimits()) -> TraversabilityTruth:
    """Compute the ground-truth traversability rasters of ``world`` for a robot with ``limits``."""
    t = world.terrain
    h = t.heights.astype(np.float64)
    res = t.resolution
    k = max(1, round(limits.slope_window_m / 2 / res))
    padded = np.pad(h, k, mode="edge")
    gx = (padded[k:-k, 2 * k :] - padded[k:-k, : -2 * k]) / (2 * k * res)
    gy = (padded[2 * k :, k:-k] - padded[: -2 * k, k:-k]) / (2 * k * res)
    slope = np.degrees(np.arctan(np.hypot(gx, gy))).astype(np.float32)
    w = max(1, round(limits.step_window_m / res)) | 1  # odd window width in nodes
    kernel = np.ones((w, w), np.uint8)
    hf = t.heights
    step = (
        cv2.dilate(hf, kernel, borderType=cv2.BORDER_REPLICATE)
        - cv2.erode(hf, kernel, borderType=cv2.BORDER_REPLICATE)
    ).astype(np.float32)
    classes = world.class_raster()
    sem = semantic_cost_raster(classes)
    lethal = (sem >= 1.0) | (slope > limits.max_slope_deg) | (step > limits.max_step_m)
    cost = np.where(lethal, 1.0, sem).astype(np.float32)
    return TraversabilityTruth(cost, lethal, slope, step, sem, classes, t.origin, res, limits)
