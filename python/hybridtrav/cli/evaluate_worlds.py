"""`hybridtrav evaluate-worlds`: the multi-world evaluation (evaluation/worlds.py) from the command line."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer


def _int_list(text: str, what: str) -> list[int]:
    try:
        return [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise typer.BadParameter(f"{what} must be comma-separated integers, got {text!r}") from None


def evaluate_worlds_command(
    seeds: Optional[str] = typer.Option(None, help="Comma-separated world seeds, never 0 (default: the 16 of record: "
                                                   "investigation, first and fresh held-out)."),
    segmenters: str = typer.Option("oracle,torchscript,none", help="Comma-separated: oracle, torchscript, none."),
    frames: int = typer.Option(60, min=1, help="Frames per simulated drive."),
    out: Path = typer.Option(Path("out/worlds"), help="Output folder: worlds.json, worlds.md, worlds.png."),
    cache: Optional[Path] = typer.Option(None, help="Folder of the cached drives (default /tmp/hybridtrav_worlds)."),
    robot: str = typer.Option("warthog", help="Robot preset the pipeline and the truth use."),
    heldout: Optional[str] = typer.Option(None, help="Comma-separated seeds marked held-out (default: of record)."),
) -> None:
    """Simulate (once, cached) and score N worlds per segmenter: recall, false lethal, plans vs the true map."""
    from hybridtrav.evaluation.worlds import ALL_SEEDS, DEFAULT_CACHE, HELDOUT_SEEDS, evaluate_worlds

    chosen = _int_list(seeds, "--seeds") if seeds else list(ALL_SEEDS)
    marked = _int_list(heldout, "--heldout") if heldout is not None else list(HELDOUT_SEEDS)
    names = [name.strip() for name in segmenters.split(",") if name.strip()]
    try:
        results = evaluate_worlds(chosen, names, frames=frames, out_dir=out, cache_dir=cache or DEFAULT_CACHE,
                                  heldout=marked, robot=robot, progress=typer.echo)
    except (ValueError, FileNotFoundError, KeyError) as error:
        typer.secho(f"[ERROR] {error}", fg="red", err=True)
        raise typer.Exit(code=2)
    typer.echo(results.markdown())
    typer.echo(results.breakdown_markdown())
    typer.echo(f"written: {out / 'worlds.json'}, {out / 'worlds.md'}, {out / 'worlds.png'}")
