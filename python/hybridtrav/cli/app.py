"""The `hybridtrav` command line (typer).

Each command lives next to the code it drives and is registered here with one line; heavy modules
(torch, the compiled core) are imported inside the commands so that `hybridtrav --help` is instant.
"""

from __future__ import annotations

from typing import Optional

import typer

from hybridtrav import __version__

app = typer.Typer(
    name="hybridtrav",
    help="Hybrid semantic + geometric terrain traversability cost maps for off-road robots.",
    no_args_is_help=True,
    add_completion=False,
)


def _version_callback(value: bool) -> None:
    if not value:
        return
    try:
        from hybridtrav import _core  # noqa: F401  (the compiled part must load too)
    except ImportError as error:
        typer.echo(f"hybridtrav {__version__} [ERROR] the compiled core did not load: {error}", err=True)
        raise typer.Exit(code=1)
    typer.echo(f"hybridtrav {__version__}")
    raise typer.Exit()


@app.callback()
def main(
    version: Optional[bool] = typer.Option(
        None, "--version", callback=_version_callback, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Hybrid semantic + geometric terrain traversability cost maps for off-road robots."""


# Commands, one line each (see the module named for what each does).
from hybridtrav.cli.commands import demo_command, dump_config_command, plan_command, run_command  # noqa: E402

app.command("demo")(demo_command)
app.command("run")(run_command)
app.command("dump-config")(dump_config_command)
app.command("plan")(plan_command)
from hybridtrav.cli.batch import run_many_command  # noqa: E402

app.command("run-many")(run_many_command)
from hybridtrav.cli.evaluate_worlds import evaluate_worlds_command  # noqa: E402

app.command("evaluate-worlds")(evaluate_worlds_command)
from hybridtrav.sim.cli import sim_command  # noqa: E402

app.command("sim")(sim_command)
from hybridtrav.segmentation.cli import evaluate_command, export_model_command, train_command  # noqa: E402

app.command("train")(train_command)
app.command("evaluate")(evaluate_command)
app.command("export-model")(export_model_command)
from hybridtrav.ros.command import CONTEXT as _ROS_CONTEXT, ros_node_command  # noqa: E402

app.command("ros-node", context_settings=_ROS_CONTEXT)(ros_node_command)
