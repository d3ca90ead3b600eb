"""nav2 map_server maps: a YAML file plus an image, written atomically, and a reader for checks.

The cost layer is first turned into OccupancyGrid values v (-1 unknown, 0 free, 1..99, 100 lethal;
see `ros_maps`). Then, as map_server's loader will read them back:
- `trinary` (PGM): v >= 100 * occupied_thresh -> black (0, occupied), v <= 100 * free_thresh ->
  254 (free), anything else (unknown or in between) -> 205 (unknown). The loader gives 100 / 0 / -1.
- `scale` (PNG with alpha): unknown cells are transparent; every other v is written as the grey
  level that the loader's formula maps back to exactly v (occ = free + v/100 * (occupied - free)),
  which needs occupied_thresh - free_thresh >= 100/255 for 8-bit exactness.
Geometry: `origin` is the lower-left corner of the lower-left cell with yaw 0, and image row 0 is
the top of the map (largest y), so the layer is flipped vertically on the way out and back in.
"""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from hybridtrav.io.atomic import atomic_write
from hybridtrav.io.ros_maps import UNKNOWN, cost_to_occupancy
from hybridtrav.layers import FUSED_COST

MODES = ("trinary", "scale")


@dataclass
class Nav2Map:
    """A map as map_server loads it: OccupancyGrid values (rows along y, row 0 = smallest y)."""

    occupancy: np.ndarray  # int8 (rows, cols): -1, 0..100
    resolution: float
    origin: tuple[float, float, float]  # lower-left corner x, y and yaw
    mode: str


def _check_thresholds(occupied_thresh: float, free_thresh: float, mode: str) -> None:
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}, got {mode!r}")
    if not 0.0 <= free_thresh < occupied_thresh <= 1.0:
        raise ValueError(
            f"need 0 <= free_thresh < occupied_thresh <= 1, got {free_thresh}, {occupied_thresh}"
        )
    if mode == "trinary" and not (1 / 255 < free_thresh and occupied_thresh < 1.0):
        raise ValueError(
            "trinary mode needs free_thresh > 1/255 and occupied_thresh < 1 for its grey levels"
        )
    if mode == "scale" and occupied_thresh - free_thresh <= 100 / 255:
        raise ValueError(
            "scale mode needs occupied_thresh - free_thresh > 100/255 to store every value exactly"
        )


def _occupancy_to_pixels(v: np.ndarray, mode: str, occupied: float, free: float) -> np.ndarray:
    """Image pixels (before negation) that map_server reads back as the intended values."""
    if mode == "trinary":
        # 205 is map_saver's unknown grey; use mid-grey where the thresholds would read 205 as free.
        unknown = (
            205
            if free <= 1 - 205 / 255 <= occupied
            else int(round(255 * (1 - (free + occupied) / 2)))
        )
        pixels = np.full(v.shape, unknown, dtype=np.uint8)
        pixels[(v >= 0) & (v <= 100 * free)] = 254
        pixels[v >= 100 * occupied] = 0
        return pixels
    occ = free + np.maximum(v, 0).astype(np.float64) / 100.0 * (occupied - free)
    grey = np.rint((1.0 - occ) * 255.0).astype(np.uint8)
    alpha = np.where(v == UNKNOWN, 0, 255).astype(np.uint8)
    return np.stack([grey, grey, grey, alpha], axis=-1)  # BGRA: OpenCV writes no grey+alpha PNG


def write_nav2_map(
    yaml_path: str | os.PathLike[str],
    grid: Any,
    layer: str = FUSED_COST,
    mode: str = "trinary",
    occupied_thresh: float = 0.65,
    free_thresh: float = 0.196,
    negate: bool = False,
) -> tuple[Path, Path]:
    """Write `layer` of `grid` as a map_server YAML + image (PGM for trinary, PNG for scale).

    Both files are written to temporary names and renamed only when both are complete, image
    first, so an interrupted run leaves the previous map intact. Returns (yaml path, image path).
    """
    import cv2

    _check_thresholds(occupied_thresh, free_thresh, mode)
    if layer not in grid:
        raise KeyError(f"GridMap has no layer '{layer}'; layers are {grid.layers}")
    yaml_path = Path(yaml_path)
    image_path = yaml_path.with_suffix(".pgm" if mode == "trinary" else ".png")
    values = cost_to_occupancy(np.asarray(grid[layer]))[::-1]  # image row 0 = top = largest y
    pixels = _occupancy_to_pixels(values, mode, occupied_thresh, free_thresh)
    if negate and pixels.ndim == 3:
        pixels[..., :3] = 255 - pixels[..., :3]
    elif negate:
        pixels = 255 - pixels
    ok, encoded = cv2.imencode(image_path.suffix, np.ascontiguousarray(pixels))
    if not ok:
        raise ValueError(f"OpenCV could not encode the map image as {image_path.suffix}")
    x0, y0 = grid.position_of(0, 0)
    half = grid.resolution / 2
    document = {
        "image": image_path.name,
        "mode": mode,
        "resolution": float(grid.resolution),
        "origin": [float(x0 - half), float(y0 - half), 0.0],
        "negate": int(bool(negate)),
        "occupied_thresh": float(occupied_thresh),
        "free_thresh": float(free_thresh),
    }
    with (
        contextlib.ExitStack() as stack
    ):  # exits in reverse: the image is published before the YAML
        yaml_file = stack.enter_context(atomic_write(yaml_path, "w"))
        image_file = stack.enter_context(atomic_write(image_path, "wb"))
        image_file.write(encoded.tobytes())
        yaml.safe_dump(document, yaml_file, sort_keys=False)
    return yaml_path, image_path


def _occupancy_from_pixels(
    image: np.ndarray, mode: str, negate: bool, occupied: float, free: float
) -> np.ndarray:
    """map_server's loader: shade -> occ -> value, per pixel."""
    channels = image.reshape(*image.shape[:2], -1).astype(np.float64)
    has_alpha = channels.shape[2] in (2, 4)
    colour = channels[..., :-1] if has_alpha else channels
    shade = (channels if mode == "trinary" else colour).mean(axis=2) / 255.0
    occ = shade if negate else 1.0 - shade
    values = np.full(occ.shape, UNKNOWN, dtype=np.int8)
    values[occ < free] = 0
    values[occ > occupied] = 100
    if mode == "scale":
        between = (occ >= free) & (occ <= occupied)
        values[between] = np.rint((occ[between] - free) / (occupied - free) * 100).astype(np.int8)
        if has_alpha:
            values[channels[..., -1] < 255] = UNKNOWN
    return values


def _number(document: dict, key: str, yaml_path: Path) -> float:
    """A finite number from the map YAML, or ValueError naming the key (fuzzing found text here)."""
    try:
        value = float(document[key])
    except (TypeError, ValueError):
        value = float("nan")
    if not np.isfinite(value):
        raise ValueError(f"{yaml_path}: {key} must be a finite number, got {document[key]!r}")
    return value


def read_nav2_map(yaml_path: str | os.PathLike[str]) -> Nav2Map:
    """Load a map_server YAML + image the way nav2's loader does (trinary and scale modes)."""
    import cv2

    yaml_path = Path(yaml_path)
    if not yaml_path.is_file():
        raise FileNotFoundError(f"no map YAML at {yaml_path}")
    try:
        document = yaml.safe_load(yaml_path.read_text())
    except yaml.YAMLError as error:
        raise ValueError(f"{yaml_path} is not valid YAML: {error}") from None
    if not isinstance(document, dict):
        raise ValueError(f"{yaml_path} is not a map_server YAML mapping")
    missing = [
        k
        for k in ("image", "resolution", "origin", "occupied_thresh", "free_thresh")
        if k not in document
    ]
    if missing:
        raise ValueError(f"{yaml_path} lacks the key(s) {missing}")
    mode = document.get("mode", "trinary")
    occupied, free, resolution = (
        _number(document, key, yaml_path) for key in ("occupied_thresh", "free_thresh", "resolution")
    )
    if not resolution > 0.0:
        raise ValueError(f"{yaml_path}: resolution must be a positive number of metres, got {resolution}")
    if mode not in MODES:
        raise ValueError(f"{yaml_path}: mode {mode!r} is not supported; expected one of {MODES}")
    try:
        origin = [float(v) for v in document["origin"]]
    except (TypeError, ValueError):
        origin = []
    if len(origin) != 3 or not np.isfinite(origin).all():
        raise ValueError(f"{yaml_path}: origin must be [x, y, yaw], got {document['origin']}")
    if not isinstance(document["image"], str) or not document["image"]:
        raise ValueError(f"{yaml_path}: image must be a file name, got {document['image']!r}")
    image_path = Path(document["image"])
    image_path = image_path if image_path.is_absolute() else yaml_path.parent / image_path
    image = cv2.imread(str(image_path), cv2.IMREAD_UNCHANGED)
    if image is None:
        raise FileNotFoundError(
            f"map image {image_path} (named in {yaml_path}) is missing or unreadable"
        )
    values = _occupancy_from_pixels(image, mode, bool(document.get("negate", 0)), occupied, free)
    return Nav2Map(
        occupancy=np.ascontiguousarray(values[::-1]),
        resolution=resolution,
        origin=(origin[0], origin[1], origin[2]),
        mode=mode,
    )
