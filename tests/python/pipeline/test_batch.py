"""Many recordings: a folder of recordings through the local process pool and through a local Ray
instance, each into its own subfolder, gathered in one summary table; a bad recording is one error row."""

from __future__ import annotations

import csv
import json
import shutil

import pytest

from hybridtrav.pipeline.batch import find_recordings, format_table, run_many

FAST = {"segmentation": {"kind": "oracle"}, "outputs": {"bags": [], "animation": False},
        "global_map": {"save_npz": False}}


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("recordings")
    simulate_sequence(folder / "drive_a", SimConfig(size=60, frames=3, width=160, height=100, workers=1))
    shutil.copytree(folder / "drive_a", folder / "drive_b")
    return folder


def check(rows, out, frames=3):
    assert [r["recording"].rsplit("/", 1)[-1] for r in rows] == ["drive_a", "drive_b"]
    assert all(r["status"] == "ok" and r["frames"] == frames for r in rows), rows
    for name in ("drive_a", "drive_b"):
        assert (out / name / "layers.npz").is_file() and (out / name / "global_map" / "global_map.txt").is_file()
    with open(out / "summary.csv") as handle:
        assert [r["recording"] for r in csv.DictReader(handle)] == [r["recording"] for r in rows]
    assert json.loads((out / "summary.json").read_text()) == rows
    assert "drive_a" in format_table(rows)


def test_a_folder_of_recordings_through_the_process_pool(recordings, tmp_path):
    rows = run_many([recordings], tmp_path, overrides=FAST, workers=2)
    check(rows, tmp_path)


def test_a_bad_recording_is_an_error_row_and_the_others_go_on(recordings, tmp_path):
    broken = tmp_path / "in" / "broken"
    shutil.copytree(recordings / "drive_a", broken)
    (broken / "poses.txt").write_text("not a pose\n")
    rows = run_many([recordings / "drive_a", broken], tmp_path / "out", overrides=FAST, workers=1)
    assert [r["status"] for r in rows] == ["ok", "error"]
    assert "poses" in rows[1]["error"]


def test_inputs_that_are_not_recordings_are_refused(tmp_path):
    (tmp_path / "empty").mkdir()
    with pytest.raises(ValueError, match="neither a recording"):
        find_recordings([tmp_path / "empty"])
    with pytest.raises(FileNotFoundError):
        find_recordings([tmp_path / "missing"])
    with pytest.raises(ValueError, match="engine"):
        run_many([tmp_path], tmp_path, engine="spark")


def test_the_same_folder_on_a_local_ray_instance(recordings, tmp_path):
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, logging_level="warning")
    try:
        rows = run_many([recordings], tmp_path, overrides=FAST, engine="ray")
    finally:
        ray.shutdown()
    check(rows, tmp_path)
