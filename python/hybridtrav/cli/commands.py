"""The pipeline's commands: `run` a recorded sequence or bag, `demo` on a synthetic drive, `plan`, `dump-config`.

They parse, call the library (the run itself is ``pipeline.runner.replay``) and print.
"""

from __future__ import annotations

import json
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import Optional

import typer

from hybridtrav.layers import FUSED_COST


def _fail(message: str) -> None:
    typer.secho(f"[ERROR] {message}", fg="red", err=True)
    raise typer.Exit(code=2)


@contextmanager
def _replay_with_progress(label: str = "hybridtrav"):
    """``replay`` with a progress bar on the terminal."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from hybridtrav.pipeline.runner import replay

    progress = Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                        transient=not sys.stderr.isatty())
    task = progress.add_task(label, total=None)

    def run(*args, **kwargs):
        return replay(*args, on_start=lambda total: progress.update(task, total=total),
                      on_frame=lambda count, _result: progress.update(task, completed=count), **kwargs)

    with progress:
        yield run


def run_command(
    path: Path = typer.Argument(..., help="RELLIS-3D/simulated sequence folder, or a ROS bag (.bag, .mcap, .db3)."),
    out: Path = typer.Option(Path("out/run"), help="Output folder."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML (see `hybridtrav dump-config`)."),
    segmenter: Optional[str] = typer.Option(None, help="torchscript, oracle or none (overrides the config)."),
    model: Optional[Path] = typer.Option(None, help="TorchScript model (default: the shipped demo model)."),
    frames: Optional[int] = typer.Option(None, help="Process at most this many frames."),
    cloud_topic: Optional[str] = typer.Option(None, help="Bags: PointCloud2 topic."),
    image_topic: Optional[str] = typer.Option(None, help="Bags: Image or CompressedImage topic."),
    camera_info_topic: Optional[str] = typer.Option(None, help="Bags: CameraInfo topic."),
    pose_topic: Optional[str] = typer.Option(None, help="Bags: Odometry/PoseWithCovarianceStamped topic, or 'tf'."),
    rerun: bool = typer.Option(False, help="Also record run.rrd (needs the rerun extra)."),
    pictures_every: int = typer.Option(0, min=0, help="Write frames/NNNNNN.png every N-th frame (0: none)."),
) -> None:
    """Run the hybrid pipeline over a recorded sequence and write the cost maps, video and bags."""
    overrides: dict = {}
    if pictures_every:
        overrides.setdefault("outputs", {}).update(pictures=True, pictures_every=pictures_every)
    if segmenter:
        overrides.setdefault("segmentation", {})["kind"] = segmenter
    if model:
        overrides.setdefault("segmentation", {})["model"] = str(model)
    if rerun:
        overrides.setdefault("outputs", {})["rerun"] = True
    topics = {k: v for k, v in dict(cloud_topic=cloud_topic, image_topic=image_topic,
                                    camera_info_topic=camera_info_topic, pose_topic=pose_topic).items() if v}
    try:
        with _replay_with_progress() as replay:
            summary, path, _ = replay(path, out, config, overrides, frames, topics=topics)
    except (FileNotFoundError, ValueError, KeyError, PermissionError, ImportError) as error:
        _fail(str(error))
    _report(summary, path, out)


def _report(summary, path, out: Path) -> None:
    state = "interrupted after" if summary.interrupted else "processed"
    typer.echo(f"{state} {summary.frames} frames in {summary.wall_time:.1f} s "
               f"({summary.frames / max(summary.wall_time, 1e-9):.1f} frames/s)")
    typer.echo("mean per frame: " + ", ".join(f"{k} {1000 * v:.1f} ms" for k, v in summary.stage_times.items()))
    if path is not None:
        typer.echo(f"planned path: {path.length:.1f} m, cost {path.cost:.1f}")
    typer.echo(f"outputs in {out.resolve()}:")
    for name, written in summary.written.items():
        typer.echo(f"  {name}: {written}")


# the demo is short: every frame gets a picture and a video frame (the run waits for the drawing)
DEMO_OUTPUTS = {"pictures": True, "animation_every": 1, "render_when_busy": "wait", "bag_every": 5}


def demo_command(
    out: Path = typer.Option(Path("out/demo"), help="Output folder."),
    frames: int = typer.Option(60, help="Frames of the synthetic drive (10 Hz)."),
    seed: int = typer.Option(0, help="World seed."),
    segmenter: str = typer.Option("torchscript", help="torchscript (the shipped ERFNet) or oracle."),
) -> None:
    """Simulate an off-road drive, run everything on it, plan a path, score it against the truth."""
    from hybridtrav.evaluation.scoring import GroundTruth, run_report
    from hybridtrav.sim import SimConfig, simulate_sequence

    out.mkdir(parents=True, exist_ok=True)
    sequence = out / "sequence"
    typer.echo(f"simulating {frames} frames of world seed {seed} into {sequence} ...")
    simulate_sequence(sequence, SimConfig(seed=seed, frames=frames))
    with _replay_with_progress() as replay:
        summary, path, goal = replay(sequence, out, None, {"segmentation": {"kind": segmenter},
                                                            "outputs": DEMO_OUTPUTS}, None)
    report, score, crossings = run_report(summary, path, goal, GroundTruth.load(sequence / "ground_truth.npz"))
    (out / "evaluation.json").write_text(json.dumps(report, indent=1) + "\n")
    _report(summary, path, out)
    typer.echo(f"against the simulator's truth: {100 * score.coverage:.1f} % of true obstacle cells lethal, "
               f"{100 * score.false_lethal:.1f} % of true free cells lethal (cells seen by both sensors); "
               f"path points on true lethal cells: {crossings}")


def dump_config_command(
    config: Optional[Path] = typer.Option(None, help="A pipeline YAML to merge onto the defaults."),
) -> None:
    """Print the complete pipeline configuration (defaults, your file, environment overrides) as YAML."""
    import yaml

    from hybridtrav.config.settings import load_pipeline_config

    try:
        loaded = load_pipeline_config(config)
    except (ValueError, KeyError) as error:
        _fail(str(error))
    typer.echo(yaml.safe_dump(json.loads(loaded.model_dump_json()), sort_keys=False))


def plan_command(
    layers: Path = typer.Argument(..., help="A layers.npz or a whole-drive tile set (global_map/) from `run`."),
    start: str = typer.Option(..., help="Start position 'x,y' in metres (map frame)."),
    goal: str = typer.Option(..., help="Goal position 'x,y' in metres."),
    out: Path = typer.Option(Path("out/plan.png"), help="Picture of the cost map with the path."),
    layer: str = typer.Option(FUSED_COST, help="Cost layer to plan on."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML (planner and robot settings)."),
) -> None:
    """Plan a terrain-aware A* path on a saved cost map and draw it."""
    from hybridtrav.io.figures import render_frame
    from hybridtrav.mapping.global_map import planning_grid
    from hybridtrav.pipeline.outputs import cost_view
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.pipeline.build import make_footprint_checker
    from hybridtrav.planning.goal import plan_on_grid

    try:
        sx, sy = (float(v) for v in start.split(","))
        gx, gy = (float(v) for v in goal.split(","))
        settings = load_pipeline_config(config)
        grid = planning_grid(layers, (sx, sy), (gx, gy))
        goal_cell = grid.index_of(gx, gy)
        path = plan_on_grid(grid, (sx, sy), goal_cell, settings.planner,
                            make_footprint_checker(settings), layer=layer)
    except (ValueError, KeyError, FileNotFoundError) as error:
        _fail(str(error))
    if path is None:
        _fail(f"no drivable path from ({sx}, {sy}) to ({gx}, {gy}) on layer {layer}")
    out.parent.mkdir(parents=True, exist_ok=True)
    render_frame(out, cost_view(grid, layer), path_xy=path.positions, goal_xy=(gx, gy), start_xy=(sx, sy),
                 title="planned path")
    typer.echo(f"path: {len(path.cells)} cells, {path.length:.1f} m, cost {path.cost:.1f}; picture {out}")
