"""The roslaunch file and the rviz config: they parse, set only parameters the node knows, start
the node's script, and show topics the node really publishes. No master is needed for this."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
import yaml
from hybridtrav.ros.outputs import OUTPUT_NAMES
from hybridtrav.ros.params import read_node_params

LAUNCH = "ros/launch/hybridtrav.launch"


def roslaunch(repo_root, *args: str) -> str:
    if shutil.which("roslaunch") is None:
        pytest.skip("roslaunch is not installed (apt-get install python3-roslaunch)")
    env = {
        **os.environ,
        "ROS_PACKAGE_PATH": str(repo_root / "ros"),
        "ROS_HOME": "/tmp/hybridtrav-roslaunch-test",
    }
    result = subprocess.run(
        ["roslaunch", *args],
        cwd=repo_root,
        env=env,
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert result.returncode == 0, (
        f"roslaunch {' '.join(args)} failed:\n{result.stdout}\n{result.stderr}"
    )
    return result.stdout


def test_launch_file_sets_valid_node_parameters(repo_root):
    dumped = yaml.safe_load(
        roslaunch(
            repo_root,
            "--dump-params",
            LAUNCH,
            "mode:=replay",
            "segmentation:=oracle",
            "pose_source:=odometry",
        )
    )
    private = {
        key[len("/hybridtrav/") :]: value
        for key, value in dumped.items()
        if key.startswith("/hybridtrav/")
    }
    nested: dict = {}
    for key, value in private.items():  # roslaunch prints nested parameters as a/b/c: value
        *parents, leaf = key.split("/")
        target = nested
        for parent in parents:
            target = target.setdefault(parent, {})
        target[leaf] = value
    params = read_node_params(nested)
    assert params.mode == "replay" and params.pose_source == "odometry"
    assert params.config_overrides == {"segmentation": {"kind": "oracle"}}
    assert params.cloud_topic == "/os1_cloud_node/points" and params.generation_period == 0.2


def test_launch_file_starts_the_node_script(repo_root):
    (command,) = [
        line
        for line in roslaunch(repo_root, "--args", "/hybridtrav", LAUNCH).splitlines()
        if line.strip()
    ]
    script = command.split()[-2]
    assert script.endswith("ros/scripts/hybridtrav_node") and os.access(script, os.X_OK)
    assert "-m hybridtrav.ros" in Path(script).read_text()


def test_rviz_config_shows_the_node_outputs(repo_root):
    config = yaml.safe_load((repo_root / "ros/rviz/hybridtrav.rviz").read_text())
    displays = config["Visualization Manager"]["Displays"]
    topics = {d.get("Topic") or d.get("Image Topic") for d in displays} - {None}
    ours = {t.split("/")[-1] for t in topics if t.startswith("/hybridtrav/")}
    assert ours == {"cost_map", "cost_cloud", "elevation_cloud", "semantic_mask_color"}
    assert ours <= set(OUTPUT_NAMES)
    assert config["Visualization Manager"]["Global Options"]["Fixed Frame"] == "map"
