"""The optional rerun recording (skipped where the rerun extra is not installed)."""

from __future__ import annotations

import subprocess

import pytest

rr = pytest.importorskip("rerun", reason="rerun-sdk (the 'rerun' extra) is not installed")


def test_run_writes_a_valid_recording(tmp_path):
    from typer.testing import CliRunner

    from hybridtrav.cli.app import app
    from hybridtrav.sim import SimConfig, simulate_sequence

    sequence = tmp_path / "seq"
    simulate_sequence(sequence, SimConfig(seed=4, frames=2, size=60.0, width=160, height=100, workers=1))
    result = CliRunner().invoke(app, ["run", str(sequence), "--out", str(tmp_path / "out"), "--segmenter",
                                      "oracle", "--rerun"])
    assert result.exit_code == 0, result.output
    recording = tmp_path / "out" / "run.rrd"
    assert recording.is_file() and recording.stat().st_size > 10_000
    assert not list((tmp_path / "out").glob(".run.rrd.tmp*"))
    import shutil

    if shutil.which("rerun"):
        assert subprocess.run(["rerun", "rrd", "verify", str(recording)], capture_output=True).returncode == 0
