"""Reliability diagram and ECE (evaluation/calibration.py) on values worked out by hand."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav.evaluation.calibration import drive_for, reliability


def test_ece_by_hand():
    result = reliability(np.array([0.05, 0.05, 0.95, 1.0]), np.array([False, True, True, True]))
    # bin [0, 0.1): mean 0.05, observed 0.5 -> 0.45 * 2/4; bin [0.9, 1]: mean 0.975, observed 1 -> 0.025 * 2/4
    assert result["ece"] == pytest.approx(0.225 + 0.0125)
    assert [b["cells"] for b in result["bins"]] == [2, 2]  # 1.0 falls in the last bin
    assert result["bins"][1]["mean_probability"] == pytest.approx(0.975)


def test_a_calibrated_forecast_has_zero_ece():
    p = np.repeat([0.25, 0.75], 4)
    outcome = np.array([1, 0, 0, 0, 1, 1, 1, 0], bool)  # 1 of 4 and 3 of 4
    assert reliability(p, outcome)["ece"] == pytest.approx(0.0)


@pytest.mark.parametrize("p, outcome", [([0.5, np.nan], [1, 0]), ([1.2], [1]), ([0.5], [1, 0])])
def test_bad_input_is_refused(p, outcome):
    with pytest.raises(ValueError):
        reliability(np.array(p), np.array(outcome, bool))


def test_demo_world_and_unknown_appearance_are_refused(tmp_path):
    with pytest.raises(ValueError, match="demo"):
        drive_for(0, 3, cache_dir=tmp_path)
    with pytest.raises(ValueError, match="appearance"):
        drive_for(5, 3, "foggy", cache_dir=tmp_path)
