"""What the user types: positions in any usual spelling, flag values named in refusals, `plan`'s inputs
refused in one line naming the file and the fix (never numpy's or pydantic's words)."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from hybridtrav.cli.app import app
from hybridtrav.cli.inputs import UsageError, checked_setting, parse_point
from hybridtrav.config.settings import SegmentationSettings

runner = CliRunner()


@pytest.mark.parametrize("text", ["-14,2.7", "-14, 2.7", "-14 2.7", " -14  2.7 ", "-1.4e1,2.7"])
def test_positions_in_every_usual_spelling(text):
    assert parse_point("--start", text) == (-14.0, 2.7)


@pytest.mark.parametrize("text", ["-14", "-14,2.7,3", "a,b", "", "inf,0"])
def test_bad_positions_say_the_expected_format(text):
    with pytest.raises(UsageError, match=r"^--start .*(expected a position 'x,y' in metres, e\.g\. "
                                         r"--start=-14,2\.7|must be finite)"):
        parse_point("--start", text)


def test_flag_values_are_checked_against_the_setting():
    assert checked_setting("--segmenter", SegmentationSettings, "kind", "oracle") == "oracle"
    with pytest.raises(UsageError) as caught:
        checked_setting("--segmenter", SegmentationSettings, "kind", "erfnet")
    assert str(caught.value) == "--segmenter 'erfnet': input should be 'oracle', 'torchscript' or 'none'"


@pytest.fixture(scope="module")
def layers(tmp_path_factory):
    """A flat 20 m layers.npz centred on (0, 0), as `run` writes it."""
    from hybridtrav import GridMap
    from hybridtrav.io.npz import save_grid_npz

    grid = GridMap(length=(20.0, 20.0), resolution=0.5)
    grid.add_layer("fused_cost", fill=0.1)
    return save_grid_npz(tmp_path_factory.mktemp("layers") / "layers.npz", grid, frame_id="map", stamp=0.0)


def plan(*args):
    return runner.invoke(app, ["plan", *args])


def one_line_error(result) -> str:
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("[ERROR] "), result.output
    return lines[0]


def test_plan_accepts_negative_and_space_separated_positions(layers, tmp_path):
    result = plan(str(layers), "--start", "-4 2.5", "--goal", "5,-3", "--out", str(tmp_path / "p.png"))
    assert result.exit_code == 0, result.output
    assert result.output.startswith("path: ") and (tmp_path / "p.png").is_file()


def test_plan_refuses_bad_inputs_in_one_line(layers, tmp_path):
    text = tmp_path / "notes.txt"
    text.write_text("not an archive\n")
    message = one_line_error(plan(str(text), "--start=0,0", "--goal=1,1"))
    assert "notes.txt is not a layers archive (.npz); give the layers.npz that `hybridtrav run`" in message
    assert "allow_pickle" not in message
    message = one_line_error(plan(str(tmp_path / "missing.npz"), "--start=0,0", "--goal=1,1"))
    assert "missing.npz: no such file" in message
    message = one_line_error(plan(str(layers), "--start", "-14 x", "--goal=1,1"))
    assert message == "[ERROR] --start '-14 x': expected a position 'x,y' in metres, e.g. --start=-14,2.7"
    assert "could not convert" not in message
    from hybridtrav.io.npz import load_grid_npz

    cx, cy = load_grid_npz(layers).grid.center
    message = one_line_error(plan(str(layers), "--start=0,0", "--goal=30,0"))
    assert message.endswith(f"--goal 30,0 is outside the map of {layers}: x in [{cx - 10:g}, {cx + 10:g}], "
                            f"y in [{cy - 10:g}, {cy + 10:g}]")  # the 20 m map's bounds
    message = one_line_error(plan(str(layers), "--start=0,0", "--goal=1,1", "--layer", "fused"))
    assert "--layer 'fused': " in message and "['fused_cost']" in message
