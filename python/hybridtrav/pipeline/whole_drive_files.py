"""The whole drive's files, written once for every front end: `run`/`demo` (pipeline/outputs.py) at the
end of a replay, the ROS node (ros/core.py) at shutdown when ``~whole_drive_dir`` is set.

What is written (docs/global_map.md): the tile set ``global_map/`` (``global_map.save_tiles``; loadable
with `WholeDriveMap.load` and plannable with `planning_grid`), ``whole_drive.npz`` with every kept layer
over the known box and ``whole_drive.yaml``/``.pgm``, a nav2 map of the fused cost
(``global_map.save_npz``, skipped with a warning above ``npz_max_cells``, the tile set still written).
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

from hybridtrav.layers import FUSED_COST

log = logging.getLogger(__name__)

__all__ = ["write_whole_drive"]


def write_whole_drive(global_map, folder: Path, stamp: float, outputs) -> dict[str, Path]:
    """Write ``global_map`` (a WholeDriveMap) into ``folder``; ``outputs`` (OutputSettings) gives the
    nav2 thresholds. Returns {what: path} of the files written."""
    from hybridtrav.io.nav2 import write_nav2_map
    from hybridtrav.io.npz import save_grid_npz

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    settings, written = global_map.settings, {}
    if settings.save_tiles:
        written["whole drive tiles"] = global_map.save(folder / "global_map")
    cells = global_map.known_cell_count()
    if settings.save_npz and cells > settings.npz_max_cells:
        log.warning("the whole drive spans %d cells (more than global_map.npz_max_cells = %d): writing the "
                    "tile set only, not whole_drive.npz/.yaml", cells, settings.npz_max_cells)
    elif settings.save_npz:
        whole = global_map.extract_known()
        if whole is not None:
            written["whole drive layers"] = save_grid_npz(folder / "whole_drive.npz", whole, frame_id="map",
                                                          stamp=stamp)
            if FUSED_COST in whole:
                written["whole drive nav2 map"] = write_nav2_map(
                    folder / "whole_drive.yaml", whole, layer=FUSED_COST, mode=outputs.nav2_mode,
                    occupied_thresh=outputs.occupied_thresh, free_thresh=outputs.free_thresh)
    return written


def write_pipeline_whole_drive(pipeline, folder: str | Path, stamp: float) -> dict[str, Path]:
    """The whole drive of ``pipeline`` (its ``global_map``) into ``folder``, for front ends that stop
    on their own (the ROS node at shutdown); a warning instead when there is nothing to write.
    ``stamp``: of the last map (not finite: 0)."""
    folder, stamp = Path(folder), float(stamp) if math.isfinite(stamp) else 0.0
    global_map = getattr(pipeline, "global_map", None)
    if global_map is None or global_map.absorbed == 0:
        log.warning("not writing the whole drive to %s: %s", folder,
                    "global_map.enabled is off" if global_map is None else "no map was generated")
        return {}
    written = write_whole_drive(global_map, folder, stamp, pipeline.config.outputs)
    log.info("whole drive written: %s", ", ".join(f"{what} {path}" for what, path in written.items()))
    return written
