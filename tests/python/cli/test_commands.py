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
    # off a terminal the progress is plain lines; written files are listed as paths, not PosixPath(...)
    assert "hybridtrav: frame 1/3 (33.3 %)" in result.output and "frame 3/3 (100.0 %)" in result.output
    assert f"  nav2 map: {out / 'cost_map.yaml'}, {out / 'cost_map.pgm'}" in result.output
    assert "PosixPath" not in result.output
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
    # plan on the saved map, from the robot's own position (the map's centre) to a point 5 m away
    x, y = grid.center
    result = runner.invoke(app, ["plan", str(out / "layers.npz"), f"--start={x},{y}", f"--goal={x + 5},{y}",
                                 "--out", str(tmp_path / "plan.png")])
    assert result.exit_code in (0, 1), result.output  # 1 = no path, with the planner's reason
    if result.exit_code == 1:
        assert "no drivable path" in result.output
        # after 3 frames the ground around the robot is still unseen (the LIDAR's blind circle): said so
        assert any(why in result.output for why in ("blocked", "walled off", "unseen ground", "budget"))
    else:
        assert "path:" in result.output
    assert (tmp_path / "plan.png").is_file()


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


# outputs that take time (pictures, the animation, bags) are off where a test needs only the run itself
FAST = {"HYBRIDTRAV_OUTPUTS__PICTURES": "false", "HYBRIDTRAV_OUTPUTS__ANIMATION": "false",
        "HYBRIDTRAV_OUTPUTS__BAGS": "[]"}


def run(*args, env=None):
    return runner.invoke(app, ["run", *map(str, args)], env={**FAST, **(env or {})})


def one_line_error(result, code: int = 2) -> str:
    assert result.exit_code == code, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("[ERROR] "), result.output
    return lines[0]


def test_rerunning_into_the_same_folder(small_sequence, tmp_path):
    import json

    out = tmp_path / "run"
    assert run(small_sequence, "--out", out, "--segmenter", "none", "--frames", "2").exit_code == 0
    (out / "frames").mkdir()
    (out / "frames" / "000099.png").write_bytes(b"a picture of a longer earlier run")
    message = one_line_error(run(small_sequence, "--out", out, "--segmenter", "none"))
    assert f"output folder {out} is not empty" in message and "pass --overwrite" in message
    result = run(small_sequence, "--out", out, "--segmenter", "none", "--frames", "1", "--overwrite")
    assert result.exit_code == 0, result.output
    assert not (out / "frames").exists()  # nothing of the earlier run is left
    record = json.loads((out / "hybridtrav_run.json").read_text())
    assert record["status"] == "finished" and record["frames"] == 1
    listed = {name for value in record["outputs"].values() for name in ([value] if isinstance(value, str) else value)}
    assert {"layers.npz", "cost_map.yaml"} <= listed
    assert {p.name for p in out.iterdir()} == listed | {"hybridtrav_run.json"}  # this run's files, and only them
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    message = one_line_error(run(small_sequence, "--out", mine, "--segmenter", "none", "--overwrite"))
    assert "holds files that hybridtrav did not write (notes.txt" in message
    assert (mine / "notes.txt").read_text() == "keep"


def test_images_without_clouds_are_warned(small_sequence, tmp_path):
    import shutil

    images_only = tmp_path / "imgs_only"
    shutil.copytree(small_sequence, images_only, ignore=shutil.ignore_patterns("os1_cloud_node_kitti_bin"))
    result = run(images_only, "--segmenter", "none", "--frames", "2", "--out", tmp_path / "x")
    assert result.exit_code == 0, result.output
    assert (f"[WARNING] {images_only}: none of its 3 frames has a LIDAR cloud (os1_cloud_node_kitti_bin/NNNNNN.bin):"
            " the elevation map and every cost will stay unknown") in result.output


def test_chosen_bag_topics_are_printed(small_sequence, tmp_path):
    pytest.importorskip("rosbags")
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.io.sensor_bag import write_sensor_bag

    bag = write_sensor_bag(tmp_path / "drive.bag", list(Rellis3DSequence(small_sequence))[:2])
    result = run(bag, "--segmenter", "none", "--out", tmp_path / "out", "--image-topic", "/pylon_camera_node/image_raw")
    assert result.exit_code == 0, result.output
    assert (f"{bag}: reading --cloud-topic /os1_cloud_node/points (chosen), --image-topic "
            "/pylon_camera_node/image_raw (given), --camera-info-topic /pylon_camera_node/camera_info (chosen), "
            "--pose-topic /odometry (chosen)") in result.output


def test_bad_flags_and_variables_are_named_in_one_line(small_sequence, tmp_path):
    out = tmp_path / "out"
    message = one_line_error(run(small_sequence, "--out", out, "--segmenter", "erfnet"))
    assert message == "[ERROR] --segmenter 'erfnet': input should be 'oracle', 'torchscript' or 'none'"
    message = one_line_error(run(small_sequence, "--out", out, "--frames", "0"))
    assert message == "[ERROR] --frames 0: must be at least 1 (leave --frames out to process every frame)"
    message = one_line_error(run(small_sequence, "--out", out, "--model", tmp_path / "nope.pt"))
    assert message == f"[ERROR] --model {tmp_path / 'nope.pt'}: no such file"
    message = one_line_error(run(small_sequence, "--out", out, env={"HYBRIDTRAV_FUSION_ALPHA": "0.7"}))
    assert "HYBRIDTRAV_FUSION_ALPHA is not a setting; did you mean HYBRIDTRAV_FUSION__ALPHA" in message
    message = one_line_error(runner.invoke(app, ["demo", "--out", str(out), "--segmenter", "erfnet"]))
    assert message.startswith("[ERROR] --segmenter 'erfnet'")
    assert not out.exists()  # every refusal came before anything was written


def test_dump_config_prints_every_setting_and_refuses_misspelt_keys(tmp_path):
    import yaml

    result = runner.invoke(app, ["dump-config"])
    assert result.exit_code == 0, result.output
    dumped = yaml.safe_load(result.output)
    assert set(dumped) == {"robot", "mapper", "geometry", "projection", "semantic_costs", "segmentation", "fusion",
                           "planner", "outputs", "live", "global_map"}
    assert dumped["mapper"]["sensor"]["type"] == "laser" and dumped["mapper"]["preprocessing"]["max_height"] == 0.45
    assert dumped["geometry"]["critical_roughness"] == 0.10 and dumped["projection"]["evidence_decay"] == 0.9
    misspelt = tmp_path / "my.yaml"
    misspelt.write_text("mapper: {resolutoin: 0.2}\n")
    message = one_line_error(runner.invoke(app, ["dump-config", "--config", str(misspelt)]))
    assert message == (f"[ERROR] invalid pipeline configuration (from {misspelt}): mapper.resolutoin: not a setting "
                       "(`hybridtrav dump-config` prints every setting)")


def test_demo_refuses_a_non_empty_folder_before_simulating(tmp_path):
    (tmp_path / "notes.txt").write_text("keep")
    message = one_line_error(runner.invoke(app, ["demo", "--out", str(tmp_path), "--frames", "2"]))
    assert f"output folder {tmp_path} is not empty (notes.txt)" in message
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]
