"""All layers of a GridMap plus its geometry in one .npz file, and the loader that rebuilds it.

Contents (no pickled objects, so `np.load(allow_pickle=False)` reads it): `layers` (L, rows, cols)
float32 in hybridtrav's order (row along y, col along x, [0, 0] = smallest x and y, NaN unknown),
`layer_names` (L,) str, `resolution` (m/cell), `center` (x, y), `length` (lx, ly), `origin_index`
(kx, ky: cell (0, 0) has centre (kx, ky) * resolution), `frame_id`, `stamp` (s), `format_version`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hybridtrav.io.atomic import atomic_write

FORMAT_VERSION = 1
_KEYS = (
    "layers",
    "layer_names",
    "resolution",
    "center",
    "length",
    "origin_index",
    "frame_id",
    "stamp",
    "format_version",
)


@dataclass
class LoadedGrid:
    """A GridMap read back from .npz, with the frame and stamp it was saved with."""

    grid: Any
    frame_id: str
    stamp: float


def save_grid_npz(
    path: str | os.PathLike[str],
    grid: Any,
    frame_id: str = "map",
    stamp: float = 0.0,
    layers: list[str] | None = None,
    compress: bool = True,
) -> Path:
    """Write `layers` (default: all) of `grid` and its geometry to `path` atomically."""
    names = list(grid.layers if layers is None else layers)
    for name in names:
        if name not in grid:
            raise KeyError(f"GridMap has no layer '{name}'; layers are {grid.layers}")
    rows, cols = grid.shape
    stack = np.empty((len(names), rows, cols), dtype=np.float32)
    for i, name in enumerate(names):
        stack[i] = grid[name]
    arrays = dict(
        layers=stack,
        layer_names=np.array(names, dtype=str),
        resolution=np.float64(grid.resolution),
        center=np.array(grid.center, dtype=np.float64),
        length=np.array(grid.length, dtype=np.float64),
        origin_index=np.array(grid.origin_index, dtype=np.int64),
        frame_id=np.array(frame_id),
        stamp=np.float64(stamp),
        format_version=np.int64(FORMAT_VERSION),
    )
    save = np.savez_compressed if compress else np.savez
    with atomic_write(path, "wb") as handle:
        save(handle, **arrays)
    return Path(path)


def load_grid_npz(path: str | os.PathLike[str]) -> LoadedGrid:
    """Rebuild the GridMap saved by `save_grid_npz`; ValueError naming the problem if bad."""
    from hybridtrav import GridMap

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no grid archive at {path}")
    try:
        archive = np.load(path, allow_pickle=False)
    except Exception as error:  # not a zip, truncated, or a pickle: numpy raises several kinds
        raise ValueError(f"cannot read grid archive {path}: {error}") from error
    if not hasattr(archive, "files"):
        raise ValueError(f"{path} is a single .npy array, not a hybridtrav grid archive (.npz)")
    with archive:
        missing = [key for key in _KEYS if key not in archive.files]
        if missing:
            raise ValueError(f"{path} is not a hybridtrav grid archive: missing {missing}")
        try:
            data = {key: archive[key] for key in _KEYS}
        except Exception as error:  # a damaged member (zlib / zipfile errors)
            raise ValueError(f"cannot read grid archive {path}: {error}") from error
    # numpy hands back raw bytes for a member that is not a .npy file
    not_arrays = [key for key, value in data.items() if not isinstance(value, np.ndarray)]
    if not_arrays:
        raise ValueError(f"{path} is not a hybridtrav grid archive: members {not_arrays} are not arrays")
    try:
        return _rebuild(path, data)
    except (TypeError, IndexError) as error:  # members of the wrong shape or kind
        raise ValueError(f"{path}: malformed grid archive member: {error}") from None


def _rebuild(path: Path, data: dict) -> LoadedGrid:
    from hybridtrav import GridMap

    if int(data["format_version"]) != FORMAT_VERSION:
        raise ValueError(
            f"{path} has format version {int(data['format_version'])}, expected {FORMAT_VERSION}"
        )
    resolution = float(data["resolution"])
    grid = GridMap(
        length=tuple(data["length"]), resolution=resolution, center=tuple(data["center"])
    )
    if grid.origin_index != tuple(int(v) for v in data["origin_index"]):
        raise ValueError(
            f"{path}: the stored centre and origin index disagree; the file is corrupt"
        )
    layers, names = data["layers"], [str(n) for n in data["layer_names"]]
    if layers.shape != (len(names), *grid.shape) or layers.dtype != np.float32:
        raise ValueError(
            f"{path}: layers have shape {layers.shape} {layers.dtype}, expected "
            f"{(len(names), *grid.shape)} float32"
        )
    for name, values in zip(names, layers):
        grid.add_layer(name)
        grid[name] = np.ascontiguousarray(values)
    return LoadedGrid(grid=grid, frame_id=str(data["frame_id"]), stamp=float(data["stamp"]))
