"""Progress off a terminal is plain lines with an ETA; the library's messages reach stderr; the model
load is announced, and Ctrl-C during it exits 130 with one line."""

from __future__ import annotations

import logging

from typer.testing import CliRunner

from hybridtrav.cli.progress import PlainProgress, library_messages


def lines_of(capsys) -> list[str]:
    return capsys.readouterr().err.splitlines()


def test_plain_lines_at_the_first_and_last_frame_and_every_interval(capsys):
    now = [0.0]
    progress = PlainProgress("run", interval=10.0, clock=lambda: now[0])
    progress.start(6000)
    for count in range(1, 6001):
        now[0] = count * 0.125  # 8 frames/s
        progress.frame(count)
    lines = lines_of(capsys)
    assert lines[0] == "run: 6000 frames to process"
    assert lines[1] == "run: frame 1/6000 (0.0 %), 8.0 frames/s, ETA 12 min 30 s"
    assert lines[2] == "run: frame 81/6000 (1.4 %), 8.0 frames/s, ETA 12 min 20 s"  # 10 s after the first line
    assert lines[-1] == "run: frame 6000/6000 (100.0 %), 8.0 frames/s, done"
    assert len(lines) == 1 + 75 + 1  # frames 1, 81, ..., 5921 (one line per 10 s of 750 s), then the last


def test_unknown_totals_and_hours(capsys):
    now = [0.0]
    progress = PlainProgress("bag", interval=5.0, clock=lambda: now[0])
    progress.start(None)
    now[0] = 2.0
    progress.frame(1)
    assert lines_of(capsys) == ["bag: an unknown number of frames to process", "bag: frame 1, 0.5 frames/s"]
    progress.start(36001)
    now[0] = 3.0  # 1 frame/s from here on
    progress.frame(1)
    assert lines_of(capsys)[-1] == "bag: frame 1/36001 (0.0 %), 1.0 frames/s, ETA 10 h 00 min"


def test_library_messages_are_shown_for_the_command_only(capsys):
    log = logging.getLogger("hybridtrav.datasets.example")
    with library_messages():
        log.info("reading topics")
        log.warning("no clouds")
        log.debug("internal detail")
    log.warning("after the command")  # no handler of ours any more (pytest's lastResort may print it)
    err = capsys.readouterr().err
    assert err.startswith("reading topics\n[WARNING] no clouds\n") and "internal detail" not in err


def test_the_model_load_is_announced_and_ctrl_c_during_it_exits_130(tmp_path, monkeypatch):
    from hybridtrav.cli.app import app
    from hybridtrav.pipeline import runner

    monkeypatch.setattr("hybridtrav.datasets.sources.open_source", lambda *a: [])

    def slow_model_load(config):
        raise KeyboardInterrupt  # Ctrl-C while the network loads

    monkeypatch.setattr(runner, "Pipeline", slow_model_load)
    result = CliRunner().invoke(app, ["run", str(tmp_path), "--out", str(tmp_path / "out"),
                                      "--segmenter", "torchscript"])
    assert result.exit_code == 130, result.output
    assert "loading the segmentation model (the shipped demo model) ..." in result.output
    assert result.output.strip().endswith("[ERROR] interrupted before the first frame; nothing was written")
    assert not (tmp_path / "out").exists()  # refused before anything was written

