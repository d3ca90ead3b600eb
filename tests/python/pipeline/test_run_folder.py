"""The output folder holds one run's files: a non-empty folder is refused, --overwrite empties only a
folder an earlier run wrote, and nothing is removed before the run is about to write."""

from __future__ import annotations

import json

import pytest

from hybridtrav.pipeline.run_folder import RUN_RECORD, OutputFolderError, RunFolder
from hybridtrav.pipeline.runner import replay


def earlier_run(folder):
    """A folder as a longer earlier run left it: its record, a frame picture, a bag folder."""
    RunFolder(folder).claim("earlier")
    (folder / "frames").mkdir()
    (folder / "frames" / "000041.png").write_bytes(b"png")
    (folder / "cost_map_ros2").mkdir()
    (folder / "cost_map_ros2" / "metadata.yaml").write_text("x")
    return folder


def test_new_and_empty_folders_are_claimed(tmp_path):
    RunFolder(tmp_path / "new" / "deeper").claim("seq")
    record = json.loads((tmp_path / "new" / "deeper" / RUN_RECORD).read_text())
    assert record["source"] == "seq" and record["status"] == "running"
    (tmp_path / "empty").mkdir()
    RunFolder(tmp_path / "empty").claim("seq")
    assert [p.name for p in (tmp_path / "empty").iterdir()] == [RUN_RECORD]


def test_a_non_empty_folder_is_refused_without_overwrite(tmp_path):
    folder = earlier_run(tmp_path / "out")
    with pytest.raises(OutputFolderError, match=r"output folder .*out is not empty \(cost_map_ros2, frames, "
                                                 r"hybridtrav_run.json\); pass --overwrite"):
        RunFolder(folder)
    assert (folder / "frames" / "000041.png").is_file()


def test_overwrite_empties_an_earlier_run_only_when_claimed(tmp_path):
    folder = earlier_run(tmp_path / "out")
    claim = RunFolder(folder, overwrite=True)
    assert (folder / "frames" / "000041.png").is_file()  # checked, nothing removed yet
    claim.claim("new")
    assert sorted(p.name for p in folder.rglob("*")) == [RUN_RECORD]
    claim.close(3, False, {"layers": folder / "layers.npz", "nav2 map": (folder / "a.yaml", folder / "a.pgm")})
    record = json.loads((folder / RUN_RECORD).read_text())
    assert record["status"] == "finished" and record["frames"] == 3
    assert record["outputs"] == {"layers": "layers.npz", "nav2 map": ["a.yaml", "a.pgm"]}


def test_a_folder_hybridtrav_did_not_write_is_never_emptied(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(OutputFolderError, match=r"holds files that hybridtrav did not write \(notes.txt; "
                                                 r"no hybridtrav_run.json\), so --overwrite will not empty it"):
        RunFolder(tmp_path, overwrite=True)
    assert (tmp_path / "notes.txt").read_text() == "mine"
    (tmp_path / "file").write_text("x")
    with pytest.raises(OutputFolderError, match="is a file"):
        RunFolder(tmp_path / "file")


def test_keep_spares_this_runs_own_entries(tmp_path):
    folder = tmp_path / "demo"
    RunFolder(folder).claim("demo")
    (folder / "sequence").mkdir()
    (folder / "sequence" / "poses.txt").write_text("1")
    RunFolder(folder, overwrite=True, keep=("sequence",)).claim(folder / "sequence")
    assert sorted(p.name for p in folder.iterdir()) == [RUN_RECORD, "sequence"]
    assert (folder / "sequence" / "poses.txt").is_file()


def test_bad_input_leaves_the_earlier_run_even_with_overwrite(tmp_path):
    folder = earlier_run(tmp_path / "out")
    with pytest.raises(FileNotFoundError, match="input not found"):
        replay(tmp_path / "missing", folder, overwrite=True)
    with pytest.raises(ValueError, match="max_frames must be at least 1"):
        replay(tmp_path / "missing", folder, max_frames=0, overwrite=True)
    assert (folder / "frames" / "000041.png").is_file()


def test_a_run_from_before_the_record_counts_as_an_earlier_run(tmp_path):
    for name in ("layers.npz", "cost_map.yaml", "drive.gif"):
        (tmp_path / name).write_bytes(b"x")
    RunFolder(tmp_path, overwrite=True).claim("new")
    assert [p.name for p in tmp_path.iterdir()] == [RUN_RECORD]
