"""What a run writes: pictures only when asked (every N-th frame), the video at the data's rate, the
whole drive (tile set, npz, nav2 map) readable, and the render worker's drop policy."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.io.nav2 import read_nav2_map
from hybridtrav.io.npz import load_grid_npz
from hybridtrav.pipeline.render_worker import RenderWorker, shrink
from hybridtrav.pipeline.runner import replay

FRAMES = 6


@pytest.fixture(scope="module")
def sequence(tmp_path_factory):
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    folder = tmp_path_factory.mktemp("seq")
    simulate_sequence(folder, SimConfig(size=60, frames=FRAMES, width=160, height=100, workers=1))
    return folder


def overrides(**outputs):
    return {"segmentation": {"kind": "oracle"}, "outputs": {"bags": [], "render_worker": "thread", **outputs}}


def test_default_run_writes_no_pictures_but_the_whole_drive(sequence, tmp_path):
    summary, _, _ = replay(sequence, tmp_path, None, overrides(animation=False))
    assert summary.frames == FRAMES
    assert not (tmp_path / "frames").exists()
    whole = load_grid_npz(tmp_path / "whole_drive.npz").grid
    last = load_grid_npz(tmp_path / "layers.npz").grid
    assert np.isfinite(np.array(whole["fused_cost"])).sum() >= np.isfinite(np.array(last["fused_cost"])).sum()
    assert read_nav2_map(tmp_path / "whole_drive.yaml").occupancy.shape == whole.shape
    assert (tmp_path / "global_map" / "global_map.txt").is_file()
    assert {"whole drive tiles", "whole drive layers", "whole drive nav2 map"} <= summary.written.keys()


def test_pictures_every_n_and_the_video(sequence, tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    from hybridtrav.io.video import probe_video

    summary, _, _ = replay(sequence, tmp_path, None,
                           overrides(pictures=True, pictures_every=2, render_when_busy="wait"))
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == ["000000.png", "000002.png", "000004.png"]
    count, fps, size = probe_video(summary.written["animation"])
    assert (fps, size) == (2.0, (1200, 600))
    assert count == 2  # every 5th frame of 10 Hz data drawn (0 s, 0.5 s): one 2 fps video frame each, real time


def test_a_busy_worker_drops_frames_and_says_so(tmp_path):
    worker = RenderWorker(None, queue_size=1, when_busy="drop", kind="thread")
    job = {"cost": np.zeros((200, 200), np.float32), "extent": (0, 20, 0, 20), "image": None, "mask": None,
           "pose": (1.0, 1.0, 0.0), "title": "", "stamp": 0.0, "picture": None, "video": False,
           "side_panels": False}
    accepted = [worker.submit(dict(job, picture=str(tmp_path / f"{i}.png"))) for i in range(30)]
    report = worker.close()
    assert report["dropped"] == accepted.count(False) > 0
    assert report["pictures"] == accepted.count(True) == len(list(tmp_path.glob("*.png")))
    with pytest.raises(ValueError, match="when_busy"):
        RenderWorker(None, when_busy="sometimes", kind="thread")


def test_shrink_keeps_panels_small():
    assert shrink(np.zeros((1200, 1920, 3), np.uint8)).shape == (400, 640, 3)
    assert shrink(np.zeros((100, 160), np.uint8)).shape == (100, 160)
    assert shrink(None) is None


def test_a_render_process_that_died_never_keeps_the_run_waiting():
    """A worker process killed mid-run (out of memory, a crash in a plotting library): waiting
    submits give up, close() reports it, and the interpreter can still exit (checked by a child)."""
    import subprocess
    import sys
    import textwrap

    script = textwrap.dedent("""
        import numpy as np
        from hybridtrav.pipeline.render_worker import RenderWorker
        if __name__ == "__main__":
            worker = RenderWorker(None, queue_size=1, when_busy="wait", kind="process")
            worker._worker.terminate()
            worker._worker.join()
            job = {"cost": np.zeros((400, 400), np.float32), "extent": (0, 40, 0, 40), "image": None,
                   "mask": None, "pose": (1.0, 1.0, 0.0), "title": "", "stamp": 0.0, "picture": None,
                   "video": True, "side_panels": False}
            accepted = [worker.submit(job) for _ in range(4)]
            report = worker.close(timeout=5)
            print(accepted.count(False), report["error"])
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    refused, error = done.stdout.split(" ", 1)
    assert int(refused) >= 2 and "stopped unexpectedly" in error
