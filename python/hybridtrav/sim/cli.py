"""``hybridtrav sim``: generate a simulated RELLIS-3D-layout sequence (heavy imports inside)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer


def sim_command(
    out: Annotated[Path, typer.Option("--out", help="Output folder (files replaced atomically).")],
    seed: Annotated[int, typer.Option("--seed", min=0, help="World and noise seed.")] = 0,
    frames: Annotated[int, typer.Option("--frames", min=1, help="Number of 10 Hz frames.")] = 100,
    width: Annotated[
        int, typer.Option("--width", min=8, help="Image width (intrinsics scaled).")
    ] = 640,
    height: Annotated[int, typer.Option("--height", min=8, help="Image height.")] = 400,
    size: Annotated[float, typer.Option("--size", min=20.0, help="World side length (m).")] = 200.0,
    speed: Annotated[
        float,
        typer.Option(
            "--speed",
            min=0.1,
            help="Drive speed (m/s); faster spreads the frames over more ground (training data).",
        ),
    ] = 2.0,
    range_noise: Annotated[
        float, typer.Option("--range-noise", min=0.0, help="LIDAR range noise sigma (m).")
    ] = 0.02,
    dropout: Annotated[
        float, typer.Option("--dropout", min=0.0, max=0.99, help="LIDAR dropout probability.")
    ] = 0.0,
    velodyne: Annotated[bool, typer.Option("--velodyne", help="Also write VLP-32C scans.")] = False,
    workers: Annotated[int, typer.Option("--workers", min=1, help="Frame worker processes.")] = 2,
    appearance: Annotated[
        str,
        typer.Option(
            "--appearance",
            help="Camera look: default, randomized (domain randomisation, for training data) "
            "or shift (a fixed other look, for domain-shift evaluation).",
        ),
    ] = "default",
    randomize_appearance: Annotated[
        bool, typer.Option("--randomize-appearance", help="Same as --appearance randomized.")
    ] = False,
    extra_hazards: Annotated[
        int,
        typer.Option(
            "--extra-hazards",
            min=0,
            max=40,
            help="Add N logs, N/3 people, N/4 ponds and N/4 rubble patches beside the drive "
            "(training data for the rare hazard classes; 0 = the default world).",
        ),
    ] = 0,
) -> None:
    """Simulate a drive through a procedural off-road world and write it in the RELLIS-3D layout."""
    from rich.progress import Progress

    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    if randomize_appearance:
        if appearance not in ("default", "randomized"):
            typer.echo(
                f"[ERROR] --randomize-appearance contradicts --appearance {appearance}", err=True
            )
            raise typer.Exit(code=2)
        appearance = "randomized"
    config = SimConfig(
        seed=seed,
        frames=frames,
        width=width,
        height=height,
        size=size,
        speed=speed,
        range_noise=range_noise,
        dropout=dropout,
        velodyne=velodyne,
        workers=workers,
        appearance=appearance,
        extra_hazards=extra_hazards,
    )
    try:
        with Progress(transient=True) as bar:
            task = bar.add_task("simulating", total=frames)
            figures = simulate_sequence(
                out, config, progress=lambda k: bar.update(task, completed=k + 1)
            )
    except (ValueError, FileExistsError) as error:
        typer.echo(f"[ERROR] {error}", err=True)
        raise typer.Exit(code=2) from None
    typer.echo(
        f"wrote {frames} frames to {out} in {figures['total_s']:.1f} s "
        f"({figures['per_frame_s']:.2f} s per frame, world {figures['world_s']:.1f} s)"
    )
