"""Miss kinds of the multi-world evaluation (evaluation/worlds_misses.py) on a hand-made ledge.

The ground: columns 0-3 at 0.0 m, columns 4-7 at 0.30 m (a 0.30 m ledge between columns 3 and 4),
5 rows, 0.1 m cells, the Warthog's limits (step 0.20 m over a 3 x 3 wheel window, slope 30 deg).
The truth's step is 0.30 m on columns 3 and 4 (their windows hold both levels), 0 elsewhere.
"""

import numpy as np
import pytest

from hybridtrav.evaluation.worlds_misses import KINDS, classify_misses, seen_step
from hybridtrav.sim.ground_truth import RobotLimits

LIMITS = RobotLimits(max_slope_deg=30.0, max_step_m=0.20, slope_window_m=0.8, step_window_m=0.3)


def ledge():
    height = np.zeros((5, 8), np.float32)
    height[:, 4:] = 0.30
    step = np.zeros_like(height)
    step[:, 3:5] = 0.30
    cause = np.where(step > 0.2, 2, 0)
    return {"height": height, "step": step, "slope": np.zeros_like(height), "cause": cause}


def test_seen_step_spans_only_the_known_cells_of_the_window():
    truth = ledge()
    known = np.ones((5, 8), bool)
    assert seen_step(truth["height"], known, 1)[2, 3] == pytest.approx(0.30)
    known[:, 4:] = False  # the upper level never seen
    assert seen_step(truth["height"], known, 1)[2, 3] == 0.0
    assert seen_step(truth["height"], known, 1)[2, 6] == 0.0  # no known cell in the window at all


def test_a_missed_step_whose_other_level_was_never_seen_is_unseen():
    truth = ledge()
    known = np.ones((5, 8), bool)
    known[:, 4:] = False
    missed = np.zeros((5, 8), bool)
    missed[1:4, 3] = True  # three edge cells on the lower level
    kinds = classify_misses(missed, truth, known, LIMITS, 1)
    assert kinds["step, unseen"] == {"cells": 3, "median_excess": pytest.approx(0.10)}
    assert kinds["step, seen"]["cells"] == 0 and kinds["step, seen"]["median_excess"] is None


def test_a_missed_step_within_seen_cells_is_the_maps_error():
    truth = ledge()
    known = np.ones((5, 8), bool)
    missed = np.zeros((5, 8), bool)
    missed[2, 3] = missed[2, 4] = True
    kinds = classify_misses(missed, truth, known, LIMITS, 1)
    assert kinds["step, seen"] == {"cells": 2, "median_excess": pytest.approx(0.10)}
    assert set(kinds) == set(KINDS)


def test_class_and_slope_misses_are_counted_apart():
    truth = ledge()
    truth["cause"][0, 0] = 1
    truth["cause"][0, 1] = 3
    truth["slope"][0, 1] = 31.5
    missed = np.zeros((5, 8), bool)
    missed[0, 0] = missed[0, 1] = True
    kinds = classify_misses(missed, truth, np.ones((5, 8), bool), LIMITS, 1)
    assert kinds["class"] == {"cells": 1, "median_excess": None}
    assert kinds["slope"] == {"cells": 1, "median_excess": pytest.approx(1.5)}


def test_shapes_must_agree():
    with pytest.raises(ValueError, match="same shape"):
        classify_misses(np.zeros((5, 8), bool), ledge(), np.ones((4, 8), bool), LIMITS, 1)
