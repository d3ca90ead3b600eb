"""An end-to-end smoke run of what exists so far; `hybridtrav demo` until the full pipeline lands."""

from __future__ import annotations

from pathlib import Path

import typer


def smoke_command(out: Path = typer.Option(Path("out/demo"), help="Output folder.")) -> None:
    """Build a small map, fill it, move it, and report: a check that the installed package works."""
    import numpy as np

    from hybridtrav import GridMap

    out.mkdir(parents=True, exist_ok=True)
    grid = GridMap(length=(10.0, 10.0), resolution=0.5, center=(0.0, 0.0))
    grid.add_layer("elevation")
    rows, cols = grid.shape
    grid["elevation"][:] = np.arange(rows * cols, dtype=np.float32).reshape(rows, cols)
    grid.move_to(2.0, -1.0)
    known = int(np.isfinite(grid["elevation"]).sum())
    np.save(out / "elevation.npy", grid["elevation"])
    typer.echo(f"map {rows}x{cols} at {grid.center}, {known} known cells after the move; wrote {out}")
