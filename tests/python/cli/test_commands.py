"""The command line: run / plan / dump-config on a small simulated sequence, and clear refusals."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from hybridtrav.cli.app import app

runner = CliRunner()


@pytest.fixture(scope="module")
def small_sequence(tmp_path_factory):
    from hybridtrav.sim import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("small") / "seq"
    simulate_sequence(folder, SimConfig(seed=2, frames=3, size=60.0, width=160, height=100, workers=1))
    return folder


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.startswith("hybridtrav 0.1.0")


def test_dump_config_with_environment_override():
    result = runner.invoke(app, ["dump-config"], env={"HYBRIDTRAV_FUSION__ALPHA": "0.7"})
    assert result.exit_code == 0
    assert "alpha: 0.7" in result.output and "robot: warthog" in result.output


def test_run_writes_every_output(small_sequence, tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(app, ["run", str(small_sequence), "--out", str(out), "--segmenter", "oracle",
                                 "--pictures-every", "1"])
    assert result.exit_code == 0, result.output
    assert "processed 3 frames" in result.output
    for name in ("cost_map.yaml", "cost_map.pgm", "layers.npz", "cost_map.png", "drive.mp4", "cost_map.bag",
                 "whole_drive.npz", "whole_drive.yaml", "global_map/global_map.txt"):
        assert (out / name).is_file(), name
    assert (out / "cost_map_ros2" / "metadata.yaml").is_file()
    assert len(list((out / "frames").glob("*.png"))) == 3
    from hybridtrav.io.nav2 import read_nav2_map
    from hybridtrav.io.npz import load_grid_npz

    grid = load_grid_npz(out / "layers.npz").grid
    assert {"elevation", "geometric_cost", "semantic_cost", "fused_cost"} <= set(grid.layers)
    nav2 = read_nav2_map(out / "cost_map.yaml")
    assert nav2 is not None
    # plan on the saved map, from the robot's last position to a point 5 m away
    x, y = grid.center
    result = runner.invoke(app, ["plan", str(out / "layers.npz"), f"--start={x},{y}", f"--goal={x + 5},{y}",
                                 "--out", str(tmp_path / "plan.png")])
    assert result.exit_code in (0, 2), result.output  # 2 = "no drivable path", said clearly
    assert ("path:" in result.output) or ("no drivable path" in result.output)


def test_refusals_leave_earlier_outputs(small_sequence, tmp_path):
    result = runner.invoke(app, ["run", str(tmp_path / "missing"), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "input not found" in result.output
    broken = tmp_path / "broken"
    broken.mkdir()
    result = runner.invoke(app, ["run", str(broken), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "no scans" in result.output
    blocker = tmp_path / "file"
    blocker.write_text("x")
    result = runner.invoke(app, ["run", str(small_sequence), "--out", str(blocker / "sub"), "--segmenter", "oracle"])
    assert result.exit_code == 2 and "output folder" in result.output
    # a second run into a folder with earlier outputs that fails must leave them intact
    out = tmp_path / "run"
    assert runner.invoke(app, ["run", str(small_sequence), "--out", str(out), "--segmenter", "oracle",
                               "--frames", "1"]).exit_code == 0
    before = (out / "layers.npz").read_bytes()
    bad_config = tmp_path / "bad.yaml"
    bad_config.write_text("fusion: {alpha: -1}\n")
    result = runner.invoke(app, ["run", str(small_sequence), "--out", str(out), "--config", str(bad_config)])
    assert result.exit_code == 2 and "alpha" in result.output
    assert (out / "layers.npz").read_bytes() == before
    assert np.load(out / "layers.npz", allow_pickle=False) is not None
