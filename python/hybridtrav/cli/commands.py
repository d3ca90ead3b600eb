"""The pipeline's commands: `run` a recorded sequence or bag, `demo` on a synthetic drive, `plan`, `dump-config`.

They parse, call the library (the run itself is ``pipeline.runner.replay``) and print.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Optional

import typer

from hybridtrav.cli.inputs import (UsageError, at_least_one, checked_setting, existing_file, load_layers,
                                   message_of, parse_point)
from hybridtrav.cli.progress import library_messages, replay_with_progress
from hybridtrav.layers import FUSED_COST

# what a refusal of bad input can be (exit 2); anything else is a defect and keeps its traceback
BAD_INPUT = (FileNotFoundError, NotADirectoryError, ValueError, KeyError, PermissionError, ImportError)
INTERRUPTED = 130  # exit status of a run stopped by Ctrl-C (SIGINT); SIGTERM gives 128 + 15 = 143


def _fail(message: str, code: int = 2) -> None:
    typer.secho(f"[ERROR] {message}", fg="red", err=True)
    raise typer.Exit(code=code)


def _segmentation_overrides(segmenter: Optional[str], model: Optional[Path]) -> dict:
    from hybridtrav.config.settings import SegmentationSettings

    section: dict[str, Any] = {}
    if segmenter is not None:
        section["kind"] = checked_setting("--segmenter", SegmentationSettings, "kind", segmenter)
    if model is not None:
        section["model"] = str(existing_file("--model", model))
    return {"segmentation": section} if section else {}


def _replay(*args, **kwargs):
    """replay with progress and the library's messages shown; bad input exits 2, an interrupt 130/143."""
    try:
        with library_messages(), replay_with_progress() as replay:
            return replay(*args, **kwargs)
    except BAD_INPUT as error:
        _fail(message_of(error))
    except KeyboardInterrupt:  # before the first frame (the model load, say): the run wrote nothing
        _fail("interrupted before the first frame; nothing was written", code=INTERRUPTED)


def run_command(
    path: Path = typer.Argument(..., help="RELLIS-3D/simulated sequence folder, or a ROS bag (.bag, .mcap, .db3)."),
    out: Path = typer.Option(Path("out/run"), help="Output folder (new or empty; see --overwrite)."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML (see `hybridtrav dump-config`)."),
    segmenter: Optional[str] = typer.Option(None, help="torchscript, oracle or none (overrides the config)."),
    model: Optional[Path] = typer.Option(None, help="TorchScript model (default: the shipped demo model)."),
    frames: Optional[int] = typer.Option(None, help="Process at most this many frames (at least 1; default all)."),
    cloud_topic: Optional[str] = typer.Option(None, help="Bags: PointCloud2 topic."),
    image_topic: Optional[str] = typer.Option(None, help="Bags: Image or CompressedImage topic."),
    camera_info_topic: Optional[str] = typer.Option(None, help="Bags: CameraInfo topic."),
    pose_topic: Optional[str] = typer.Option(None, help="Bags: Odometry/PoseWithCovarianceStamped topic, or 'tf'."),
    rerun: bool = typer.Option(False, help="Also record run.rrd (needs the rerun extra)."),
    overwrite: bool = typer.Option(False, help="Empty --out first if an earlier run wrote it."),
    pictures_every: int = typer.Option(0, min=0, help="Write frames/NNNNNN.png every N-th frame (0: none)."),
) -> None:
    """Run the hybrid pipeline over a recorded sequence and write the cost maps, video and bags.

    Exit status: 0 done, 2 bad input (one line says which and why), 130 stopped by Ctrl-C (143 by
    SIGTERM) after finishing the frame in hand, with every output of the frames done readable.
    """
    try:
        overrides = _segmentation_overrides(segmenter, model)
        at_least_one("--frames", frames)
    except UsageError as error:
        _fail(str(error))
    if pictures_every:
        overrides.setdefault("outputs", {}).update(pictures=True, pictures_every=pictures_every)
    if rerun:
        overrides.setdefault("outputs", {})["rerun"] = True
    topics = {k: v for k, v in dict(cloud_topic=cloud_topic, image_topic=image_topic,
                                    camera_info_topic=camera_info_topic, pose_topic=pose_topic).items() if v}
    summary, path, _ = _replay(path, out, config, overrides, frames, topics=topics, overwrite=overwrite)
    _report(summary, path, out)
    _exit_if_interrupted(summary)


def _shown(value: Any) -> str:
    """A written output as the user reads it: paths as text, several joined by commas."""
    if isinstance(value, (list, tuple)):
        return ", ".join(_shown(v) for v in value)
    return str(value)


def _report(summary, path, out: Path) -> None:
    state = "interrupted after" if summary.interrupted else "processed"
    typer.echo(f"{state} {summary.frames} frames in {summary.wall_time:.1f} s "
               f"({summary.frames / max(summary.wall_time, 1e-9):.1f} frames/s)")
    typer.echo("mean per frame: " + ", ".join(f"{k} {1000 * v:.1f} ms" for k, v in summary.stage_times.items()))
    if path is not None:
        typer.echo(path.summary())
    typer.echo(f"outputs in {out.resolve()}:")
    for name, written in summary.written.items():
        typer.echo(f"  {name}: {_shown(written)}")


def _exit_if_interrupted(summary) -> None:
    if summary.interrupted:
        raise typer.Exit(code=128 + summary.signal if summary.signal else INTERRUPTED)


# the demo is short: every frame gets a picture and a video frame (the run waits for the drawing)
DEMO_OUTPUTS = {"pictures": True, "animation_every": 1, "video_fps": 10.0, "render_when_busy": "wait", "bag_every": 5}


def demo_command(
    out: Path = typer.Option(Path("out/demo"), help="Output folder (new or empty; see --overwrite)."),
    frames: int = typer.Option(60, help="Frames of the synthetic drive (10 Hz)."),
    seed: int = typer.Option(0, help="World seed."),
    segmenter: str = typer.Option("torchscript", help="torchscript (the shipped ERFNet), oracle or none."),
    overwrite: bool = typer.Option(False, help="Empty --out first if an earlier run wrote it."),
) -> None:
    """Simulate an off-road drive, run everything on it, plan a path, score it against the truth."""
    from hybridtrav.evaluation.scoring import GroundTruth, run_report
    from hybridtrav.pipeline.run_folder import RunFolder
    from hybridtrav.sim import SimConfig, simulate_sequence

    try:
        overrides = _segmentation_overrides(segmenter, None)
        at_least_one("--frames", frames)
        RunFolder(out, overwrite).claim("hybridtrav demo")
    except BAD_INPUT as error:
        _fail(message_of(error))
    sequence = out / "sequence"
    typer.echo(f"simulating {frames} frames of world seed {seed} into {sequence} ...")
    try:
        simulate_sequence(sequence, SimConfig(seed=seed, frames=frames))
    except KeyboardInterrupt:
        _fail("interrupted while simulating the drive; nothing was run", code=INTERRUPTED)
    summary, path, goal = _replay(sequence, out, None, {**overrides, "outputs": DEMO_OUTPUTS}, None, overwrite=True, keep=("sequence",))
    report, score, crossings = run_report(summary, path, goal, GroundTruth.load(sequence / "ground_truth.npz"))
    (out / "evaluation.json").write_text(json.dumps(report, indent=1) + "\n")
    _report(summary, path, out)
    typer.echo(f"against the simulator's truth: {100 * score.coverage:.1f} % of true obstacle cells lethal, "
               f"{100 * score.false_lethal:.1f} % of true free cells lethal (cells seen by both sensors); "
               f"path points on true lethal cells: {crossings}")
    _exit_if_interrupted(summary)


def dump_config_command(
    config: Optional[Path] = typer.Option(None, help="A pipeline YAML to merge onto the defaults."),
) -> None:
    """Print the complete pipeline configuration (defaults, your file, environment overrides) as YAML."""
    import yaml

    from hybridtrav.config.settings import load_pipeline_config

    try:
        loaded = load_pipeline_config(config)
    except BAD_INPUT as error:
        _fail(message_of(error))
    typer.echo(yaml.safe_dump(json.loads(loaded.model_dump_json()), sort_keys=False))


def plan_command(
    layers: Path = typer.Argument(..., help="A layers.npz or a whole-drive tile set (global_map/) from `run` or `demo`."),
    start: str = typer.Option(..., help="Start 'x,y' or 'x,y,yaw' (metres, radians; map frame): --start=-14,2.7."),
    goal: str = typer.Option(..., help="Goal position 'x,y' (or 'x y') in metres."),
    out: Path = typer.Option(Path("out/plan.png"), help="Picture of the cost map with the path."),
    layer: str = typer.Option(FUSED_COST, help="Cost layer to plan on."),
    config: Optional[Path] = typer.Option(None, help="Pipeline YAML (planner and robot settings)."),
) -> None:
    """Plan a path with the robot's oriented footprint (state lattice) on a saved cost map and draw it.

    Without a yaw in --start the robot faces the goal. Exit status 1 when no path exists (the line
    says why: start or goal blocked and by what, goal enclosed, search budget exhausted).
    """
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.io.figures import render_frame
    from hybridtrav.pipeline.outputs import cost_view
    from hybridtrav.planning.planner import plan_on_grid

    try:
        start_pose, (gx, gy) = _parse_start(start), parse_point("--goal", goal)
        sx, sy = start_pose[:2]
        if layers.is_dir():  # a whole-drive tile set: the part around start and goal
            from hybridtrav.mapping.global_map import planning_grid

            grid = planning_grid(layers, (sx, sy), (gx, gy))
        else:
            grid = load_layers(layers)
        if layer not in grid.layers:
            raise UsageError(f"--layer {layer!r}: {layers} has no such layer; it has {sorted(grid.layers)}")
        for flag, (x, y) in (("--start", (sx, sy)), ("--goal", (gx, gy))):
            if not grid.contains_position(x, y):
                (cx, cy), (lx, ly) = grid.center, grid.length
                raise UsageError(f"{flag} {x:g},{y:g} is outside the map of {layers}: x in "
                                 f"[{cx - lx / 2:g}, {cx + lx / 2:g}], y in [{cy - ly / 2:g}, {cy + ly / 2:g}]")
        if len(start_pose) == 2:
            import math

            start_pose = (sx, sy, math.atan2(gy - sy, gx - sx) if (gx, gy) != (sx, sy) else 0.0)
        settings = load_pipeline_config(config)
        outcome = plan_on_grid(grid, layer, start_pose, (gx, gy), settings.planner)
    except BAD_INPUT as error:
        _fail(message_of(error))
    out.parent.mkdir(parents=True, exist_ok=True)
    title = f"planned path ({outcome.length:.1f} m)" if outcome.ok else f"no path: {outcome.status.replace('_', ' ')}"
    render_frame(out, cost_view(grid, layer), robot_pose=start_pose, path_xy=outcome.positions if outcome.ok else None,
                 goal_xy=(gx, gy), title=title, start_xy=(sx, sy))
    if not outcome.ok:
        _fail(f"no drivable path from ({sx:g}, {sy:g}) to ({gx:g}, {gy:g}) on layer {layer}: {outcome.message}"
              f"; picture {out}", code=1)
    typer.echo(f"path: {len(outcome.poses)} poses, {outcome.length:.1f} m, cost {outcome.cost:.1f}; picture {out}")


def _parse_start(text: str) -> tuple[float, ...]:
    """'x,y' or 'x,y,yaw' (commas or spaces); UsageError naming --start otherwise."""
    parts = text.replace(",", " ").split()
    if len(parts) == 3:
        try:
            values = tuple(float(p) for p in parts)
        except ValueError:
            raise UsageError(f"--start {text!r}: expected 'x,y' or 'x,y,yaw' in numbers") from None
        import math

        if not all(math.isfinite(v) for v in values):
            raise UsageError(f"--start {text!r}: the numbers must be finite")
        return values
    return parse_point("--start", text)
