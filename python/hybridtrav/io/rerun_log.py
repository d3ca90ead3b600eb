"""An optional rerun (.rrd) recording of a run: camera image, semantic mask, cost map, terrain, pose.

Needs the ``rerun`` extra (``pip install 'hybridtrav[rerun]'``, about 500 MB with its viewer); the
import is lazy and a missing package gives an ImportError saying so. The recording is written to a
temporary file beside the target and moved into place when the run closes it, so an interrupted run
never leaves a half-written ``.rrd`` under the final name. Open it with ``rerun run.rrd``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional

import numpy as np

from hybridtrav.layers import ELEVATION, FUSED_COST
from hybridtrav.semantics import ontology


def _require_rerun():
    try:
        import rerun
    except ImportError:
        raise ImportError("the rerun recording needs rerun-sdk: pip install 'hybridtrav[rerun]'") from None
    return rerun


class RerunRecording:
    """Log each frame's result to ``path`` (an .rrd file) on the timelines ``frame`` and ``time``."""

    def __init__(self, path: str | Path):
        rr = _require_rerun()
        self._rr = rr
        self.path = Path(path)
        self._temp = self.path.with_name(f".{self.path.name}.tmp{os.getpid()}")
        self._stream = rr.RecordingStream("hybridtrav")
        self._stream.save(str(self._temp))
        self._stream.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        classes = [(c.raw_id, c.name, c.rgb) for c in ontology.CLASSES]
        self._stream.log("camera/mask", rr.AnnotationContext(classes), static=True)

    def log(self, index: int, result, image: Optional[np.ndarray]) -> None:
        """Log one PipelineResult (and the camera image it came from)."""
        rr, stream, grid = self._rr, self._stream, result.grid
        stream.set_time("frame", sequence=index)
        stream.set_time("time", timestamp=float(result.stamp))
        if image is not None:
            stream.log("camera/image", rr.Image(image))
        if result.mask is not None:
            stream.log("camera/mask", rr.SegmentationImage(result.mask))
        cost = np.array(grid[FUSED_COST])
        stream.log("map/fused_cost", rr.Image(np.flipud(np.nan_to_num(cost, nan=-0.1))))
        elevation = np.array(grid[ELEVATION])
        known = np.isfinite(elevation) & np.isfinite(cost)
        rows, cols = np.nonzero(known)
        x0, y0 = grid.position_of(0, 0)
        points = np.column_stack([x0 + grid.resolution * cols, y0 + grid.resolution * rows, elevation[known]])
        shade = np.clip(cost[known], 0.0, 1.0)
        colours = np.column_stack([255 * shade, 255 * (1 - shade), np.zeros_like(shade)]).astype(np.uint8)
        stream.log("world/terrain", rr.Points3D(points, colors=colours, radii=grid.resolution / 2))
        T = result.T_map_lidar
        stream.log("world/lidar", rr.Transform3D(translation=T[:3, 3], mat3x3=T[:3, :3]))

    def close(self) -> Path:
        """Flush the recording and move it to its final name."""
        self._stream.flush()
        self._stream.disconnect()
        os.replace(self._temp, self.path)
        return self.path

    def abort(self) -> None:
        """Drop the unfinished recording."""
        self._stream.disconnect()
        self._temp.unlink(missing_ok=True)
