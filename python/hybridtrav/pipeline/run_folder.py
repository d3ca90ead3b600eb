"""The output folder of a run holds that run's files only.

A run writes into a new or empty folder. A folder that already holds files is refused, unless
``overwrite`` is asked for and the folder is one that hybridtrav wrote (it holds ``RUN_RECORD``, or
the ``layers.npz`` and ``cost_map.yaml`` of a run made before the record existed):
then everything in it is removed first, so that no file of the earlier run (``frames/000042.png``
of a longer drive, say) is left beside the new ones. A folder hybridtrav did not write (a home
folder given by mistake) is never emptied. The check is done before anything slow happens
(``RunFolder(...)``) and the folder is emptied only when the run is about to write (``claim``), so
that a run refused for bad input leaves the earlier outputs as they were.

``RUN_RECORD`` (JSON) says what the folder holds: the source, when the run started, and at the end
whether it finished or was interrupted, how many frames it processed and the files it wrote.
"""

from __future__ import annotations

import datetime
import json
import shutil
from pathlib import Path
from typing import Any, Iterable, Mapping

from hybridtrav.io.atomic import atomic_write, check_output_folder

RUN_RECORD = "hybridtrav_run.json"
LEGACY_RUN = {"layers.npz", "cost_map.yaml"}  # what every run wrote before RUN_RECORD existed


class OutputFolderError(ValueError):
    """An output folder that this run may not use; the message says why and what to do."""


def _listing(names: list[str], limit: int = 4) -> str:
    shown = ", ".join(names[:limit])
    return shown + (f" and {len(names) - limit} more" if len(names) > limit else "")


class RunFolder:
    """The policy above for ``folder``; ``keep`` names entries that belong to this run already
    (the demo's simulated ``sequence/``)."""

    def __init__(self, folder: str | Path, overwrite: bool = False, keep: Iterable[str] = ()):
        self.folder = Path(folder)
        self.keep = set(keep)
        if self.folder.exists() and not self.folder.is_dir():
            raise OutputFolderError(f"output folder {self.folder} is a file; choose a folder for --out")
        self.earlier = sorted(p.name for p in self.folder.iterdir() if p.name not in self.keep) \
            if self.folder.is_dir() else []
        if self.earlier and not overwrite:
            raise OutputFolderError(
                f"output folder {self.folder} is not empty ({_listing(self.earlier)}); pass --overwrite to "
                "replace an earlier run's outputs, or choose a new --out")
        if self.earlier and not (RUN_RECORD in self.earlier or LEGACY_RUN <= set(self.earlier)):
            raise OutputFolderError(
                f"output folder {self.folder} holds files that hybridtrav did not write ({_listing(self.earlier)}; "
                f"no {RUN_RECORD}), so --overwrite will not empty it; choose a new or empty --out")

    def claim(self, source: str | Path) -> None:
        """Create the folder (or empty the earlier run's), then record that this run owns it."""
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise PermissionError(f"cannot create output folder {self.folder}: {error}") from None
        check_output_folder(self.folder)
        for name in self.earlier:
            path = self.folder / name
            if path.is_dir() and not path.is_symlink():
                shutil.rmtree(path)
            else:
                path.unlink(missing_ok=True)
        self.record = {"source": str(source), "started": _now(), "status": "running"}
        self._write()

    def close(self, frames: int, interrupted: bool, written: Mapping[str, Any]) -> None:
        """Record the end of the run and what it wrote (paths relative to the folder)."""
        self.record.update(status="interrupted" if interrupted else "finished", ended=_now(), frames=frames,
                           outputs={name: _relative(value, self.folder) for name, value in written.items()})
        self._write()

    def _write(self) -> None:
        with atomic_write(self.folder / RUN_RECORD, "w") as handle:
            handle.write(json.dumps(self.record, indent=1) + "\n")


def _now() -> str:
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _relative(value: Any, folder: Path) -> Any:
    if isinstance(value, (list, tuple)):
        return [_relative(v, folder) for v in value]
    path = Path(value)
    try:
        return str(path.resolve().relative_to(folder.resolve()))
    except ValueError:
        return str(path)
