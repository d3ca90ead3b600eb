"""`hybridtrav ros-node [ROS arguments]`: the ROS 1 node from the command line.

Everything after the command is handed to rospy unchanged, so the usual ROS arguments work:
remappings (`points:=/os1_cloud_node/points`), private parameters (`_mode:=replay`) and
`__name:=...`. Without rospy (Debian's python3-rospy) it exits with the install hint.
"""

from __future__ import annotations

import typer

CONTEXT = {"allow_extra_args": True, "ignore_unknown_options": True}


def ros_node_command(ctx: typer.Context) -> None:
    """Run the ROS 1 node (topics, frames and rates from ~parameters; see docs/ros.md)."""
    try:
        import rospy  # noqa: F401
    except ImportError:
        typer.echo(
            "the ROS node needs ROS 1's rospy: apt-get install python3-rospy python3-tf2-ros "
            "python3-sensor-msgs python3-nav-msgs (see docs/ros.md)",
            err=True,
        )
        raise typer.Exit(code=1)
    from hybridtrav.ros.node import run_node

    raise typer.Exit(code=run_node(["hybridtrav-ros-node", *ctx.args]))
