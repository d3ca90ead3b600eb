"""Ground-truth traversability per raster cell: the reference the cost-map pipeline is scored against.

The definition of *lethal* is written once, in ``docs/lethal.md``; this module implements the truth
side of it (the geometric filter, ``geometric_traversability.cpp``, is the map side). In short, on
the world's node raster (cell = node, spacing ``res``), for the robot's limits (``RobotLimits``,
taken from the same robot preset the geometric filter uses, ``RobotLimits.from_robot``):

* **semantic cost** ``c_sem``: the cost of the cell's true class (``World.class_raster``: an obstacle
  in the robot's height band, else the ground class) from ``config/semantic_costs.yaml``.
* **slope**: the inclination of the ground *under* the cell. Per axis, the two one-sided differences
  over ``slope_window_m / 2`` (towards +x and towards -x, resp. y) are compared; where both lean the
  same way the gentler one is the gradient, where they disagree (a crest, a trough) it is 0. On a
  smooth incline both agree and this is the central difference; across a step or a kink only one
  side is steep, and a step is judged by the step rule, not smeared into a band of "slope" on the
  flat ground beside it (see docs/lethal.md, the seed-23 ledge).
* **step**: the largest minus the smallest true node height within a square window of side
  ``step_window_m`` centred on the cell (what a wheel on the cell has to climb).
* **lethal** where ``c_sem == 1`` (tree, fence, log, rubble, water, person, vehicle, ...), or
  ``slope > max_slope_deg``, or ``step > max_step_m``.
* **cost** = 1.0 where lethal, else ``c_sem`` (0 free .. <1), the traversability the fused map
  should approach. Cells outside the map do not exist (no NaN in the truth); within half a
  window of the raster border the neighbours are edge-replicated, which flattens slope there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import cv2
import numpy as np
import yaml

from hybridtrav.sim.semantics import cost_of
from hybridtrav.sim.world import World

DEFAULT_ROBOT = "warthog"


def window_half_width(radius: float, resolution: float) -> int:
    """Half-width (cells) of the square window the geometric filter uses for a disc of ``radius``:
    the odd square with the disc's area, at least 3 x 3 (the C++ ``window_half_width``)."""
    return max(1, int(math.floor((math.sqrt(math.pi) * radius / resolution - 1.0) / 2.0 + 0.5)))


@dataclass(frozen=True)
class RobotLimits:
    """What the robot can climb: slope (deg) over ``slope_window_m``, step (m) within ``step_window_m``.

    The defaults are the Warthog preset's at 0.1 m (``RobotLimits.from_robot("warthog")``).
    """

    max_slope_deg: float = 30.0
    max_step_m: float = 0.20
    slope_window_m: float = 0.8
    step_window_m: float = 0.3

    def __post_init__(self) -> None:
        for name in ("max_slope_deg", "max_step_m", "slope_window_m", "step_window_m"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"RobotLimits.{name} must be a finite number > 0, got {value!r}")
        if self.max_slope_deg >= 90.0:
            raise ValueError(f"RobotLimits.max_slope_deg must be below 90, got {self.max_slope_deg}")

    @classmethod
    def from_robot(cls, robot: str | Path = DEFAULT_ROBOT, resolution: float = 0.1) -> "RobotLimits":
        """The limits and windows of a robot preset (``config/robots/<robot>.yaml`` or a YAML path), as
        the geometric filter applies them at ``resolution``: critical slope and step; the slope
        window spans the plane-fit window (2 h cells between its outer cells), the step window is
        the first step window (2 h1 + 1 cells)."""
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"resolution must be > 0, got {resolution}")
        path = Path(str(robot))
        if not path.suffix:
            path = Path(str(resources.files("hybridtrav") / "config" / "robots" / f"{robot}.yaml"))
        if not path.is_file():
            raise FileNotFoundError(f"robot preset {str(robot)!r} not found (looked for {path})")
        data = yaml.safe_load(path.read_text())
        geometric = data.get("geometric") if isinstance(data, dict) else None
        if not isinstance(geometric, dict):
            raise ValueError(f"robot preset {path} has no 'geometric' mapping")
        try:
            slope = float(geometric["critical_slope"])
            step = float(geometric["critical_step"])
            fit = window_half_width(float(geometric["plane_fit_radius"]), resolution)
            first = window_half_width(float(geometric["step_first_radius"]), resolution)
        except KeyError as error:
            raise KeyError(f"robot preset {path}: geometric.{error.args[0]} is missing") from None
        return cls(max_slope_deg=math.degrees(slope), max_step_m=step,
                   slope_window_m=2 * fit * resolution, step_window_m=(2 * first + 1) * resolution)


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


def _gentler(forward: np.ndarray, backward: np.ndarray) -> np.ndarray:
    """The one-sided gradient of smaller magnitude where both have the same sign, else 0."""
    agree = forward * backward > 0
    return np.where(agree, np.sign(forward) * np.minimum(np.abs(forward), np.abs(backward)), 0.0)


def ground_slope_deg(heights: np.ndarray, resolution: float, window_m: float) -> np.ndarray:
    """Slope (degrees) of the ground under each node: per axis the gentler of the two one-sided
    differences over ``window_m / 2`` (0 where they disagree in sign); see the module docstring."""
    k = max(1, round(window_m / 2 / resolution))
    h = heights.astype(np.float64)
    padded = np.pad(h, k, mode="edge")
    centre = padded[k:-k, k:-k]
    run = k * resolution
    gx = _gentler((padded[k:-k, 2 * k :] - centre) / run, (centre - padded[k:-k, : -2 * k]) / run)
    gy = _gentler((padded[2 * k :, k:-k] - centre) / run, (centre - padded[: -2 * k, k:-k]) / run)
    return np.degrees(np.arctan(np.hypot(gx, gy))).astype(np.float32)


def ground_step_m(heights: np.ndarray, resolution: float, window_m: float) -> np.ndarray:
    """Max minus min node height within the odd square window of side ``window_m`` around each node."""
    w = max(1, round(window_m / resolution)) | 1  # odd window width in nodes
    kernel = np.ones((w, w), np.uint8)
    hf = heights.astype(np.float32)
    return (
        cv2.dilate(hf, kernel, borderType=cv2.BORDER_REPLICATE)
        - cv2.erode(hf, kernel, borderType=cv2.BORDER_REPLICATE)
    ).astype(np.float32)


def traversability_truth(world: World, limits: RobotLimits = RobotLimits()) -> TraversabilityTruth:
    """Compute the ground-truth traversability rasters of ``world`` for a robot with ``limits``."""
    t = world.terrain
    res = t.resolution
    slope = ground_slope_deg(t.heights, res, limits.slope_window_m)
    step = ground_step_m(t.heights, res, limits.step_window_m)
    classes = world.class_raster()
    sem = semantic_cost_raster(classes)
    lethal = (sem >= 1.0) | (slope > limits.max_slope_deg) | (step > limits.max_step_m)
    cost = np.where(lethal, 1.0, sem).astype(np.float32)
    return TraversabilityTruth(cost, lethal, slope, step, sem, classes, t.origin, res, limits)
