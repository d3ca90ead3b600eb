"""`hybridtrav evaluate-worlds` on a tiny case (2 worlds x 2 frames, oracle and geometry only) and its refusals."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from hybridtrav.cli.app import app

runner = CliRunner()


def test_two_tiny_worlds_write_the_tables(tmp_path):
    out = tmp_path / "worlds"
    result = runner.invoke(app, ["evaluate-worlds", "--seeds", "11,23", "--frames", "2", "--segmenters", "oracle,none",
                                 "--out", str(out), "--cache", str(tmp_path / "cache"), "--heldout", "23"])
    assert result.exit_code == 0, result.output
    data = json.loads((out / "worlds.json").read_text())
    rows = {(r["seed"], r["segmenter"]): r for r in data["rows"]}
    assert set(rows) == {(11, "oracle"), (11, "none"), (23, "oracle"), (23, "none")}
    assert rows[(23, "oracle")]["heldout"] and not rows[(11, "oracle")]["heldout"]
    assert rows[(11, "oracle")]["group"] == "investigation"  # seeds of record keep their group
    # the same cells for both segmenters of a world (LIDAR cells: the geometry does not depend on it)
    assert rows[(11, "oracle")]["lidar"]["cells"] == rows[(11, "none")]["lidar"]["cells"] > 0
    assert data["summary"]["seeds"] == [11, 23] and data["summary"]["frames"] == 2
    assert (out / "worlds.md").is_file() and (out / "worlds.png").is_file()
    assert "| oracle (all) | 2 |" in result.output
    # a second run reuses the cached drives (2 folders, one per seed)
    assert sorted(p.name for p in (tmp_path / "cache").iterdir()) == ["seed011_f2", "seed023_f2"]


def test_bad_input_is_refused_clearly(tmp_path):
    result = runner.invoke(app, ["evaluate-worlds", "--seeds", "0", "--frames", "2", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "seed 0 is the demo's world" in result.output
    result = runner.invoke(app, ["evaluate-worlds", "--seeds", "11,x", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "comma-separated integers" in result.output
    result = runner.invoke(app, ["evaluate-worlds", "--seeds", "11", "--segmenters", "sam", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "segmenter must be one of" in result.output
