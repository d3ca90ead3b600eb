"""Nothing lost: `hybridtrav run` interrupted by SIGINT or SIGTERM exits cleanly with readable outputs.

A 6-frame simulated sequence (160x100 camera, 60 m world) is replayed in a subprocess; once the
first frame's picture exists the signal is sent. The run must finish the frame in hand, exit 128 +
the signal (130 for SIGINT, 143 for SIGTERM, so a script can tell a partial run from a full one)
with "interrupted after N frames" (N < 6), and leave every output readable (nav2 YAML + image,
layers.npz, both bags, the run record saying "interrupted") and no temporary file. A signal
landing while a frame is being loaded is tested in process, with a frame source that raises the
signal from inside ``next()``.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
import types
from pathlib import Path

import numpy as np
import pytest

from hybridtrav.io.nav2 import read_nav2_map
from hybridtrav.io.npz import load_grid_npz
from hybridtrav.pipeline.run_folder import RUN_RECORD
from hybridtrav.pipeline.runner import run_frames

FRAMES = 6


@pytest.fixture(scope="module")
def sequence(tmp_path_factory) -> Path:
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("seq")
    simulate_sequence(folder, SimConfig(size=60, frames=FRAMES, width=160, height=100, workers=1))
    return folder


def interrupted_run(sequence: Path, out: Path, signum: int) -> tuple[int, str]:
    # pictures on, drawn in step with the run: the first picture tells that the first frame is done
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[3] / "python"),
               HYBRIDTRAV_OUTPUTS__PICTURES="true", HYBRIDTRAV_OUTPUTS__RENDER_WHEN_BUSY="wait",
               HYBRIDTRAV_OUTPUTS__RENDER_QUEUE="1")
    command = [sys.executable, "-m", "hybridtrav", "run", str(sequence), "--out", str(out), "--segmenter", "oracle"]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    deadline = time.monotonic() + 120
    while not list((out / "frames").glob("000000.png")):
        assert process.poll() is None, process.communicate()[0]
        assert time.monotonic() < deadline, "no frame finished within 120 s"
        time.sleep(0.05)
    process.send_signal(signum)
    output, _ = process.communicate(timeout=120)
    return process.returncode, output


def check_outputs(out: Path) -> None:
    nav2 = read_nav2_map(out / "cost_map.yaml")
    loaded = load_grid_npz(out / "layers.npz")
    assert nav2.occupancy.shape == loaded.grid.shape
    assert np.isfinite(loaded.grid["fused_cost"]).any()
    from rosbags.highlevel import AnyReader

    for bag in (out / "cost_map.bag", out / "cost_map_ros2"):
        with AnyReader([bag]) as reader:
            assert reader.message_count >= 1
    leftovers = [p.name for p in out.rglob("*") if ".tmp" in p.name or p.name.startswith((".", "tmp"))]
    assert leftovers == []


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_interrupted_run_exits_cleanly_with_readable_outputs(sequence, tmp_path, signum):
    code, output = interrupted_run(sequence, tmp_path / "out", signum)
    assert code == 128 + signum, output
    match = re.search(r"interrupted after (\d+) frames", output)
    assert match, output
    assert 1 <= int(match.group(1)) < FRAMES
    check_outputs(tmp_path / "out")
    record = json.loads((tmp_path / "out" / RUN_RECORD).read_text())
    assert record["status"] == "interrupted" and record["frames"] == int(match.group(1))


def test_signal_during_frame_loading_stops_after_that_frame():
    """The handler is in place while ``next(frames)`` runs: the loaded frame is processed, then stop."""
    processed = []

    def frames():
        for index in range(5):
            if index == 1:
                os.kill(os.getpid(), signal.SIGINT)  # lands inside the source's next()
            yield types.SimpleNamespace(index=index, image=None)

    pipeline = types.SimpleNamespace(  # frames loaded in the run's own thread (segmentation.ahead off)
        config=types.SimpleNamespace(segmentation=types.SimpleNamespace(ahead=False)),
        process=lambda frame, segmented=None: processed.append(frame.index) or types.SimpleNamespace(timings={})
    )
    previous = signal.getsignal(signal.SIGINT)
    summary = run_frames(frames(), pipeline)
    assert summary.interrupted and summary.signal == signal.SIGINT and summary.frames == 2 and processed == [0, 1]
    assert signal.getsignal(signal.SIGINT) is previous  # handlers restored


def test_signal_during_the_final_writes_loses_nothing(sequence, tmp_path, monkeypatch):
    """A signal arriving after the last frame, while the end-of-run files are written, is held off."""
    from hybridtrav.pipeline.runner import replay
    from hybridtrav.pipeline.outputs import RunOutputs

    finish = RunOutputs.finish

    def finish_with_signal(self, *args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        return finish(self, *args, **kwargs)

    monkeypatch.setattr(RunOutputs, "finish", finish_with_signal)
    overrides = {"segmentation": {"kind": "oracle"}, "outputs": {"pictures": False, "animation": False}}
    summary, _, _ = replay(sequence, tmp_path / "out", None, overrides, max_frames=2)
    assert summary.frames == 2
    check_outputs(tmp_path / "out")
