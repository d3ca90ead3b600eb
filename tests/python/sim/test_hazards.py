"""Extra hazards for training worlds (sim/hazards.py): counted, placed beside the drive, opt-in."""

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from hybridtrav.cli.app import app
from hybridtrav.sim.hazards import PAVEMENT_CLEAR, S_MAX, S_MIN, check_extra_hazards
from hybridtrav.sim.semantics import raw
from hybridtrav.sim.world_gen import generate_world

SIZE = 120.0  # big enough for the whole stretch S_MIN..S_MAX of the path


@pytest.fixture(scope="module")
def worlds():
    return generate_world(4, size=SIZE), generate_world(4, size=SIZE, extra_hazards=9)


def _count(world, name):
    return int(np.sum(world.primitives.class_id == raw(name)))


def test_counts_of_each_kind(worlds):
    """9 extra hazards = 9 logs, 9 // 3 = 3 people (2 primitives each), 9 // 4 = 2 ponds, 2 rubble."""
    base, rich = worlds
    assert _count(rich, "log") - _count(base, "log") == 9
    assert _count(rich, "person") - _count(base, "person") == 2 * 3
    added = [f["name"] for f in rich.features[len(base.features):]]
    for name, n in (("water", 2), ("rubble", 2), ("log", 9), ("person", 3)):
        assert added.count(name) == n, added
    for cls in ("water", "rubble"):
        assert np.sum(rich.terrain.classes == raw(cls)) > np.sum(base.terrain.classes == raw(cls))


def test_the_default_world_keeps_its_showcase(worlds):
    """The showcase features are the default world's, in the same order and at the same place."""
    base, rich = worlds
    assert rich.features[: len(base.features)] == base.features
    assert np.array_equal(rich.path.polyline(), base.path.polyline())


def test_hazards_lie_beside_the_drive_off_the_pavement(worlds):
    base, rich = worlds
    line = base.path.polyline(0.05)
    curve_start = np.asarray(base.path.point(0.0))
    for f in rich.features[len(base.features):]:
        xy = np.array([f["x"], f["y"]])
        d = np.linalg.norm(line - xy, axis=1).min()  # distance to the drive line
        assert PAVEMENT_CLEAR - 0.05 < d < PAVEMENT_CLEAR + 15.0, f
        # within the stretch the training drives look at (arc length <= chord + weave margin)
        assert np.linalg.norm(xy - curve_start) < S_MAX + PAVEMENT_CLEAR + 15.0, f
    assert S_MIN < S_MAX


def test_zero_is_the_default_world():
    a, b = generate_world(6, size=40.0), generate_world(6, size=40.0, extra_hazards=0)
    assert np.array_equal(a.terrain.heights, b.terrain.heights)
    assert np.array_equal(a.primitives.center, b.primitives.center)


@pytest.mark.parametrize("bad", [-1, 41, 2.5, True, "3"])
def test_bad_counts_are_refused(bad):
    with pytest.raises(ValueError, match="extra_hazards"):
        check_extra_hazards(bad)


def test_cli_option_is_recorded_in_the_metadata(tmp_path):
    runner = CliRunner()
    base = ["sim", "--seed", "2", "--frames", "1", "--size", "60", "--width", "32", "--height", "20"]
    out = tmp_path / "rich"
    result = runner.invoke(app, [*base, "--out", str(out), "--extra-hazards", "4"])
    assert result.exit_code == 0, result.output
    assert yaml.safe_load((out / "sim_meta.yaml").read_text())["config"]["extra_hazards"] == 4
    plain = tmp_path / "plain"
    assert runner.invoke(app, [*base, "--out", str(plain)]).exit_code == 0
    assert "extra_hazards" not in yaml.safe_load((plain / "sim_meta.yaml").read_text())["config"]
    bad = runner.invoke(app, [*base, "--out", str(tmp_path / "z"), "--extra-hazards", "99"])
    assert bad.exit_code != 0
