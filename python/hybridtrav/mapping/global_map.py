"""The whole drive: the Python face of the C++ GlobalMap (tiles on the world lattice, docs/global_map.md).

The pipeline's map is a robot-centric window that forgets what it moves away from. ``WholeDriveMap``
keeps every cell the generated window ever knew, for the layers named in ``GlobalMapSettings.layers``
(the elevation and the fused cost by default): the pipeline absorbs each generated window (every
``absorb_every``-th frame; cells leave the window only when it moves, so nothing seen between two
absorbs is lost unless it left the 40 m window in between). Tiles beyond ``max_ram_mib`` are spilled
to disk. At the end of a run (pipeline/outputs.py) the map is saved as a tile set (``global_map/``,
``GlobalMap.load`` reads it lazily), as ``whole_drive.npz`` and as a nav2 map ``whole_drive.yaml``.
``planning_grid`` gives the planner a GridMap from either a layers.npz or a saved tile set.
"""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Optional

from pydantic import BaseModel, ConfigDict, Field, field_validator

from hybridtrav.layers import ELEVATION, FUSED_COST

MANIFEST = "global_map.txt"


class GlobalMapSettings(BaseModel):
    """The ``global_map`` section of the pipeline configuration."""

    model_config = ConfigDict(extra="forbid")

    enabled: bool = True
    tile_size_cells: int = Field(128, ge=8, le=4096, description="cells per tile side")
    max_ram_mib: float = Field(256.0, gt=0.0, description="tiles in RAM beyond this are spilled to disk")
    spill_dir: Optional[str] = Field(None, description="spill folder parent; None = the system temporary folder")
    layers: list[str] = Field([ELEVATION, FUSED_COST], min_length=1)
    absorb_every: int = Field(1, ge=1, description="absorb the generated window every n-th frame")
    save_tiles: bool = True
    save_npz: bool = True
    npz_max_cells: int = Field(25_000_000, ge=1, description="larger known areas get the tile set only "
                               "(whole_drive.npz and whole_drive.yaml would need all those cells in RAM at once)")

    @field_validator("layers")
    @classmethod
    def _distinct(cls, layers: list[str]) -> list[str]:
        if len(set(layers)) != len(layers) or any(not name for name in layers):
            raise ValueError(f"global_map.layers must be distinct non-empty names, got {layers}")
        return layers


class WholeDriveMap:
    """A GlobalMap fed with generated windows; one lock makes it safe to share between threads."""

    def __init__(self, settings: GlobalMapSettings, resolution: float):
        from hybridtrav import _core

        self.settings = settings
        self.map = _core.GlobalMap(resolution, tile_size_cells=settings.tile_size_cells,
                                   max_ram_bytes=int(settings.max_ram_mib * (1 << 20)),
                                   spill_dir=settings.spill_dir)
        self._lock = threading.Lock()
        self._seen = 0
        self.absorbed = 0

    def absorb(self, grid, force: bool = False) -> bool:
        """Absorb the kept layers of ``grid`` (every ``absorb_every``-th call, or when ``force``)."""
        due = force or self._seen % self.settings.absorb_every == 0
        self._seen += 1
        if not due:
            return False
        layers = [name for name in self.settings.layers if name in grid]
        if not layers:
            raise ValueError(f"the window has none of the global_map layers {self.settings.layers}; "
                             f"its layers are {grid.layers}")
        with self._lock:
            self.map.absorb(grid, layers)
        self.absorbed += 1
        return True

    def extract(self, center: tuple[float, float], length: tuple[float, float], layers=None):
        with self._lock:
            return self.map.extract(center, length, layers)

    def known_cell_count(self) -> int:
        """Cells of the box around every known cell (what extract_known would allocate per layer)."""
        with self._lock:
            box = self.map.known_cells
        if box is None:
            return 0
        (x0, y0), (x1, y1) = box
        return (x1 - x0 + 1) * (y1 - y0 + 1)

    def extract_known(self, layers=None):
        """The smallest GridMap holding every known cell; None when nothing was absorbed yet."""
        with self._lock:
            if self.map.known_cells is None:
                return None
            return self.map.extract_known(layers)

    def save(self, folder: Path) -> Path:
        """Write the tile set (``global_map.txt`` and one ``.htt`` per tile) into ``folder``."""
        from hybridtrav.io.atomic import atomic_output

        with self._lock, atomic_output(folder) as temp:
            self.map.save(str(temp))
        return Path(folder)

    @property
    def stats(self) -> dict:
        """Tiles, RAM and spill figures (for run summaries and benchmarks)."""
        with self._lock:
            m = self.map
            return {"tiles": m.tile_count, "ram_tiles": m.ram_tile_count, "ram_bytes": m.ram_bytes,
                    "spill_writes": m.spill_writes, "bounds": m.bounds}


def planning_grid(path: str | Path, start: tuple[float, float], goal: tuple[float, float],
                  margin: float = 10.0):
    """A GridMap to plan from ``start`` to ``goal`` on: a layers.npz as saved, or the part of a saved
    tile set (a folder with global_map.txt) covering both points with ``margin`` metres around."""
    path = Path(path)
    if path.is_dir():
        from hybridtrav import _core

        if not (path / MANIFEST).is_file():
            raise FileNotFoundError(f"{path} is a folder without {MANIFEST}: give a layers.npz or a tile set "
                                    f"written by a run (its global_map/ folder)")
        whole = _core.GlobalMap.load(str(path))
        center = ((start[0] + goal[0]) / 2.0, (start[1] + goal[1]) / 2.0)
        length = (abs(goal[0] - start[0]) + 2.0 * margin, abs(goal[1] - start[1]) + 2.0 * margin)
        return whole.extract(center, length)
    from hybridtrav.io.npz import load_grid_npz

    return load_grid_npz(path).grid
