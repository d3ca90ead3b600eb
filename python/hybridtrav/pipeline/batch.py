"""Many recordings: ``replay`` over each one, in parallel, into its own subfolder, with one summary table.

``run_many(recordings, out)`` runs every recording (a sequence folder or a bag, as ``hybridtrav run``
takes; a folder of such recordings is expanded by ``find_recordings``) into ``out/<name>/``:
- engine ``pool`` (default): a local ``ProcessPoolExecutor`` with the ``spawn`` start method (no
  forked copies of torch or the compiled core), ``workers`` processes, each running
  ``runner.replay`` for one recording at a time; torch in each worker gets ``cpu_count // workers``
  threads so the workers do not fight over the cores;
- engine ``ray``: one Ray task per recording (``pip install 'hybridtrav[ray]'``) on the cluster that
  ``ray.init()`` finds (``RAY_ADDRESS``) or a local one; the out folder must be reachable by every node.
A recording that fails is a row with ``status: error`` and the message; the others go on. The table is
written as ``out/summary.csv`` and ``out/summary.json`` and returned (one dict per recording).
"""

from __future__ import annotations

import csv
import json
import os
import time
from pathlib import Path
from typing import Any, Optional, Sequence

from hybridtrav.io.atomic import atomic_write

COLUMNS = ("recording", "status", "frames", "interrupted", "wall_s", "frames_per_s", "path_m", "whole_drive_tiles",
           "out", "error")
SEQUENCE_MARKERS = ("os1_cloud_node_kitti_bin", "pylon_camera_node", "poses.txt", "camera_info.txt")
RAY_HINT = "the ray engine needs Ray: pip install 'hybridtrav[ray]' (or pip install ray)"


def is_recording(path: Path) -> bool:
    """A bag (file or ROS 2 folder) or a sequence folder (RELLIS-3D layout, simulated ones included)."""
    from hybridtrav.datasets.sources import is_bag

    return is_bag(path) or (path.is_dir() and any((path / name).exists() for name in SEQUENCE_MARKERS))


def find_recordings(paths: Sequence[str | Path]) -> list[Path]:
    """Each path that is a recording, and the recordings directly inside each folder that is not one."""
    found: list[Path] = []
    for path in map(Path, paths):
        if not path.exists():
            raise FileNotFoundError(f"input not found: {path}")
        if is_recording(path):
            found.append(path)
            continue
        inside = sorted(p for p in path.iterdir() if not p.name.startswith(".") and is_recording(p)) \
            if path.is_dir() else []
        if not inside:
            raise ValueError(f"{path}: neither a recording (sequence folder or ROS bag) nor a folder holding some")
        found.extend(inside)
    names = [out_name(p) for p in found]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"recordings with the same name would share an output folder: {duplicates}")
    return found


def out_name(recording: Path) -> str:
    """The recording's output subfolder name: its file or folder name without a bag suffix."""
    return recording.stem if recording.suffix in (".bag", ".mcap", ".db3") else recording.name


def run_one(recording: str, out: str, config: Optional[str], overrides: Optional[dict], max_frames: Optional[int],
            torch_threads: Optional[int] = None) -> dict[str, Any]:
    """Replay one recording into ``out`` (in a worker process or a Ray task); returns its summary row."""
    if torch_threads:
        try:
            import torch

            torch.set_num_threads(torch_threads)
        except ImportError:
            pass
    from hybridtrav.pipeline.runner import replay

    row: dict[str, Any] = {"recording": recording, "out": out, "status": "ok", "error": ""}
    start = time.perf_counter()
    try:
        summary, path, _ = replay(Path(recording), Path(out), Path(config) if config else None, overrides, max_frames)
    except Exception as error:  # one bad recording must not stop the others; the row says what happened
        row.update(status="error", error=f"{type(error).__name__}: {error}", wall_s=round(time.perf_counter() - start, 2))
        return row
    row.update(frames=summary.frames, interrupted=summary.interrupted, wall_s=round(summary.wall_time, 2),
               frames_per_s=round(summary.frames / max(summary.wall_time, 1e-9), 2),
               path_m=round(path.length, 2) if path is not None else None,
               whole_drive_tiles=len(list(Path(out, "global_map").glob("*.htt"))) or None)
    return row


def _pool(jobs: list[tuple], workers: int) -> list[dict]:
    from concurrent.futures import ProcessPoolExecutor
    from multiprocessing import get_context

    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        futures = [pool.submit(run_one, *job) for job in jobs]
        return [future.result() for future in futures]


def _ray(jobs: list[tuple], workers: int) -> list[dict]:
    try:
        import ray
    except ImportError:
        raise ImportError(RAY_HINT) from None
    started = not ray.is_initialized()
    if started:
        ray.init(**({} if os.environ.get("RAY_ADDRESS") else {"num_cpus": workers}), include_dashboard=False,
                 logging_level="warning")
    try:
        task = ray.remote(num_cpus=1)(run_one)
        return ray.get([task.remote(*job) for job in jobs])
    finally:
        if started:
            ray.shutdown()


def run_many(recordings: Sequence[str | Path], out: str | Path, config: Optional[str | Path] = None,
             overrides: Optional[dict] = None, max_frames: Optional[int] = None, workers: Optional[int] = None,
             engine: str = "pool") -> list[dict[str, Any]]:
    """Run every recording into ``out/<name>/`` (see the module docstring); returns the summary rows."""
    if engine not in ("pool", "ray"):
        raise ValueError(f"engine must be 'pool' or 'ray', got {engine!r}")
    found = find_recordings(recordings)
    workers = max(1, min(workers or os.cpu_count() or 1, len(found)))
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    threads = max(1, (os.cpu_count() or 1) // workers)
    jobs = [(str(r), str(out / out_name(r)), str(config) if config else None, overrides, max_frames, threads)
            for r in found]
    rows = _pool(jobs, workers) if engine == "pool" else _ray(jobs, workers)
    write_summary(rows, out)
    return rows


def write_summary(rows: list[dict[str, Any]], out: Path) -> tuple[Path, Path]:
    """``summary.csv`` and ``summary.json`` in ``out`` (atomically)."""
    with atomic_write(out / "summary.json", "w") as handle:
        json.dump(rows, handle, indent=1)
        handle.write("\n")
    with atomic_write(out / "summary.csv", "w") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    return out / "summary.csv", out / "summary.json"


def format_table(rows: list[dict[str, Any]]) -> str:
    """The summary as aligned text columns (for the terminal)."""
    shown = [c for c in COLUMNS if c not in ("out", "error")]
    cells = [[str(row.get(c, "")) if row.get(c) is not None else "" for c in shown] for row in rows]
    widths = [max(len(c), *(len(r[i]) for r in cells)) for i, c in enumerate(shown)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(shown, widths))]
    lines += ["  ".join(v.ljust(w) for v, w in zip(r, widths)) for r in cells]
    lines += [f"{row['recording']}: {row['error']}" for row in rows if row.get("error")]
    return "\n".join(lines)
