"""The pipeline's commands: `run` a recorded sequence or bag, `demo` on a synthetic drive, `plan`, `dump-config`."""

from __future__ import annotations

import json
import logging
import sys
from pathlib import Path
from typing import Optional

import typer

log = logging.getLogger(__name__)


def _fail(message: str) -> None:
    typer.secho(f"[ERROR] {message}", fg="red", err=True)
    raise typer.Exit(code=2)


def _progress(total: Optional[int], label: str):
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    progress = Progress(TextColumn(label), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(),
                        transient=not sys.stderr.isatty())
    task = progress.add_task(label, total=total)
    return progress, (lambda count, _result: progress.update(task, completed=count))


def replay(source_path: Path, out: Path, config_path: Optional[Path], overrides: dict, max_frames: Optional[int],
           goal_distance: float = 15.0, topics: Optional[dict] = None):
    """Run the pipeline over a source into ``out``, plan ahead of the robot, write everything."""
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.outputs import RunOutputs, robot_pose_2d
    from hybridtrav.pipeline import Pipeline
    from hybridtrav.pipeline_config import load_pipeline_config
    from hybridtrav.pipeline_parts import make_footprint_checker
    from hybridtrav.planning import PlannerConfig
    from hybridtrav.planning_goal import footprint_predicate, goal_ahead, plan_on_grid
    from hybridtrav.runner import run_frames, stop_on_signals

    config = load_pipeline_config(config_path, overrides)
    frames = open_source(source_path, topics)
    pipeline = Pipeline(config)
    from hybridtrav.segmentation.domain_warning import warn_if_out_of_domain

    warn_if_out_of_domain(pipeline.segmenter, source_path)
    total = min(len(frames), max_frames) if hasattr(frames, "__len__") and max_frames else (
        len(frames) if hasattr(frames, "__len__") else max_frames)
    outputs = RunOutputs(out, config.outputs)
    progress, on_frame = _progress(total, "hybridtrav")
    # signals stay caught until the end-of-run files are written (run_frames reports the interrupt)
    with stop_on_signals(), outputs, progress:
        summary = run_frames(frames, pipeline, outputs, max_frames, on_frame)
        path = goal = None
        if summary.last is not None:
            grid, pose = summary.last.grid, robot_pose_2d(summary.last.T_map_lidar)
            planner = PlannerConfig(**config.planner.model_dump())
            checker = make_footprint_checker(config)
            ok = footprint_predicate(grid, checker)
            goal_cell = goal_ahead(grid, pose, goal_distance, planner, acceptable=lambda r, c: ok(r, c, pose[2]))
            if goal_cell is not None:
                goal = grid.position_of(*goal_cell)
                try:
                    path = plan_on_grid(grid, pose[:2], goal_cell, planner, checker)
                except ValueError as error:  # the robot left the map, say
                    log.warning("no plan: %s", error)
        summary.written = outputs.finish(path.positions if path is not None else None, goal, summary.last_image)
    return summary, path, goal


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
) -> None:
    """Run the hybrid pipeline over a recorded sequence and write the cost maps, pictures and bags."""
    overrides: dict = {}
    if segmenter:
        overrides.setdefault("segmentation", {})["kind"] = segmenter
    if model:
        overrides.setdefault("segmentation", {})["model"] = str(model)
    if rerun:
        overrides["outputs"] = {"rerun": True}
    topics = {k: v for k, v in dict(cloud_topic=cloud_topic, image_topic=image_topic,
                                    camera_info_topic=camera_info_topic, pose_topic=pose_topic).items() if v}
    try:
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


def demo_command(
    out: Path = typer.Option(Path("out/demo"), help="Output folder."),
    frames: int = typer.Option(60, help="Frames of the synthetic drive (10 Hz)."),
    seed: int = typer.Option(0, help="World seed."),
    segmenter: str = typer.Option("torchscript", help="torchscript (the shipped ERFNet) or oracle."),
) -> None:
    """Simulate an off-road drive, run everything on it, plan a path, score it against the truth."""
    from hybridtrav.evaluation import GroundTruth, path_crosses_lethal, score_lethal
    from hybridtrav.sim import SimConfig, simulate_sequence

    out.mkdir(parents=True, exist_ok=True)
    sequence = out / "sequence"
    typer.echo(f"simulating {frames} frames of world seed {seed} into {sequence} ...")
    simulate_sequence(sequence, SimConfig(seed=seed, frames=frames))
    summary, path, goal = replay(sequence, out, None, {"segmentation": {"kind": segmenter}}, None)
    truth = GroundTruth.load(sequence / "ground_truth.npz")
    score = score_lethal(summary.last.grid, truth)
    crossings = path_crosses_lethal(path.positions, truth) if path is not None else None
    report = {"frames": summary.frames, "frames_per_second": summary.frames / summary.wall_time,
              "stage_ms": {k: 1000 * v for k, v in summary.stage_times.items()},
              "lethal_coverage": score.coverage, "false_lethal": score.false_lethal,
              "observed_cells": score.observed, "obstacle_cells": score.obstacle_cells,
              "path_length_m": path.length if path is not None else None,
              "path_points_on_true_lethal": crossings, "goal": goal}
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

    from hybridtrav.pipeline_config import load_pipeline_config

    try:
        loaded = load_pipeline_config(config)
    except (ValueError, KeyError) as error:
        _fail(str(error))
    typer.echo(yaml.safe_dump(json.loads(loaded.model_dump_json()), sort_keys=False))


def plan_command(
    layers: Path = typer.Argument(..., help="A layers.npz written by `run` or `demo`."),
    start: str = typer.Option(..., help="Start position 'x,y' in metres (map frame)."),
    goal: str = typer.Option(..., help="Goal position 'x,y' in metres."),
    out: Path = typer.Option(Path("out/plan.png"), help="Picture of the cost map with the path."),
    layer: str = typer.Option("fused_cost", help="Cost layer to plan on."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML (planner and robot settings)."),
) -> None:
    """Plan a terrain-aware A* path on a saved cost map and draw it."""
    from hybridtrav.io.figures import render_frame
    from hybridtrav.io.npz import load_grid_npz
    from hybridtrav.outputs import cost_view
    from hybridtrav.pipeline_config import load_pipeline_config
    from hybridtrav.pipeline_parts import make_footprint_checker
    from hybridtrav.planning import PlannerConfig
    from hybridtrav.planning_goal import plan_on_grid

    try:
        sx, sy = (float(v) for v in start.split(","))
        gx, gy = (float(v) for v in goal.split(","))
        settings = load_pipeline_config(config)
        grid = load_grid_npz(layers).grid
        goal_cell = grid.index_of(gx, gy)
        path = plan_on_grid(grid, (sx, sy), goal_cell, PlannerConfig(**settings.planner.model_dump()),
                            make_footprint_checker(settings), layer=layer)
    except (ValueError, KeyError, FileNotFoundError) as error:
        _fail(str(error))
    if path is None:
        _fail(f"no drivable path from ({sx}, {sy}) to ({gx}, {gy}) on layer {layer}")
    out.parent.mkdir(parents=True, exist_ok=True)
    render_frame(out, cost_view(grid, layer), path_xy=path.positions, goal_xy=(gx, gy), title="planned path")
    typer.echo(f"path: {len(path.cells)} cells, {path.length:.1f} m, cost {path.cost:.1f}; picture {out}")
