"""``hybridtrav sim``: generate a simulated RELLIS-3D-layout sequence (heavy imports inside)."""

from __future__ import annotations

from pathlib import Path

import typer


def sim_command(
    out: Path = typer.Option(..., "--out", help="Output folder (created; files are replaced atomically)."),
    seed: int = typer.Option(0, "--seed", min=0, help="World and noise seed."),
    frames: int = typer.Option(100, "--frames", min=1, help="Number of 10 Hz frames."),
    width: int = typer.Option(640, "--width", min=8, help="Image width (intrinsics scaled from 1920x1200)."),
    height: int = typer.Option(400, "--height", min=8, help="Image height."),
    size: float = typer.Option(200.0, "--size", min=20.0, help="World side length in metres."),
    range_noise: float = typer.Option(0.02, "--range-noise", min=0.0, help="LIDAR range noise sigma (m)."),
    dropout: float = typer.Option(0.0, "--dropout", min=0.0, max=0.99, help="LIDAR dropout probability."),
    velodyne: bool = typer.Option(False, "--velodyne", help="Also write VLP-32C scans."),
) -> None:
    """Simulate a drive through a procedural off-road world and write it in the RELLIS-3D layout."""
    from rich.progress import Progress

    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    config = SimConfig(seed=seed, frames=frames, width=width, height=height, size=size,
                       range_noise=range_noise, dropout=dropout, velodyne=velodyne)  # fmt: skip
    try:
        with Progress(transient=True) as bar:
            task = bar.add_task("simulating", total=frames)
            figures = simulate_sequence(out, config, progress=lambda k: bar.update(task, completed=k + 1))
    except (ValueError, FileExistsError) as error:
        typer.echo(f"[ERROR] {error}", err=True)
        raise typer.Exit(code=2)
    typer.echo(
        f"wrote {frames} frames to {out} in {figures['total_s']:.1f} s "
        f"({figures['per_frame_s']:.2f} s per frame, world {figures['world_s']:.1f} s)"
    )
