"""`hybridtrav run-many`: `run` over a list or a folder of recordings, in parallel, with one summary table."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def run_many_command(
    paths: list[Path] = typer.Argument(..., help="Recordings (sequence folders, bags) or folders holding them."),
    out: Path = typer.Option(Path("out/runs"), help="Output folder: one subfolder per recording + summary.csv/json."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML for every recording."),
    segmenter: Optional[str] = typer.Option(None, help="torchscript, oracle or none (overrides the config)."),
    frames: Optional[int] = typer.Option(None, help="Process at most this many frames of each recording."),
    workers: Optional[int] = typer.Option(None, min=1, help="Recordings at a time (default: one per core)."),
    engine: str = typer.Option("pool", help="pool (local processes) or ray (needs the ray extra)."),
    pictures_every: int = typer.Option(0, min=0, help="Write frames/NNNNNN.png every N-th frame (0: none)."),
) -> None:
    """Run the pipeline over many recordings (a local process pool, or Ray) and print one summary table."""
    from hybridtrav.pipeline.batch import format_table, run_many

    overrides: dict = {}
    if segmenter:
        overrides["segmentation"] = {"kind": segmenter}
    if pictures_every:
        overrides["outputs"] = {"pictures": True, "pictures_every": pictures_every}
    try:
        rows = run_many(paths, out, config, overrides, frames, workers, engine)
    except (FileNotFoundError, ValueError, ImportError) as error:
        typer.secho(f"[ERROR] {error}", fg="red", err=True)
        raise typer.Exit(code=2)
    typer.echo(format_table(rows))
    typer.echo(f"summary: {out / 'summary.csv'}, {out / 'summary.json'}")
    if any(row["status"] != "ok" for row in rows):
        raise typer.Exit(code=1)
