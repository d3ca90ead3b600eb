"""What kind of miss each missed true obstacle is (multi-world evaluation, ``evaluation/worlds.py``).

The recall counts every truly lethal cell the map has a geometric cost for (docs/lethal.md,
"Scoring"); this module does not change that. It only says, for the missed cells on the LIDAR +
camera cells, *why* the map could or could not have found them, from the truth alone:

* ``class``: lethal by its true class (water, rubble, a log...) and missed: the segmenter's or the
  projection's business;
* ``step, unseen``: lethal by its step, but the true step over the cells of its wheel window that
  the map has *seen* (known elevation) is at most ``critical_step``: the part of the ground that
  makes it a step (a drop's foot, a ledge's low side in the LIDAR's shadow) was never observed, so
  no estimator on the map's cells could have found it (a 2.5D map's blind spot, not a wrong height);
* ``step, seen``: lethal by its step and the step lies within seen cells: the map read it wrong;
* ``slope``: lethal by its slope (the plane-fit window is too wide to tell seen from unseen here).

For each kind the median excess of the truth over its limit is given too (metres for steps,
degrees for slopes): a miss by 5 mm over a 0.20 m limit is a different failure from a miss by 20 cm.
"""

from __future__ import annotations

import cv2
import numpy as np

KINDS = ("class", "step, unseen", "step, seen", "slope")


def seen_step(height: np.ndarray, known: np.ndarray, half: int) -> np.ndarray:
    """Max minus min of ``height`` over the known cells of the (2 half + 1)^2 window of each cell
    (0 where the window holds one known cell or none)."""
    kernel = np.ones((2 * half + 1, 2 * half + 1), np.uint8)
    h = height.astype(np.float32)
    top = cv2.dilate(np.where(known, h, -np.inf).astype(np.float32), kernel, borderType=cv2.BORDER_CONSTANT,
                     borderValue=-np.inf)
    bottom = cv2.erode(np.where(known, h, np.inf).astype(np.float32), kernel, borderType=cv2.BORDER_CONSTANT,
                       borderValue=np.inf)
    out = top - bottom
    return np.where(np.isfinite(out), out, 0.0).astype(np.float32)


def classify_misses(missed: np.ndarray, on_grid: dict, known: np.ndarray, limits, step_half: int) -> dict:
    """Counts and median excess per kind (``KINDS``) of the ``missed`` cells (bool, map-shaped).

    ``on_grid`` is ``worlds.truth_on_grid``'s dict with ``height`` (true node heights), ``step``,
    ``slope`` and ``cause`` (1 class, 2 step, 3 slope); ``known``: map cells with a known elevation;
    ``limits``: the truth's ``RobotLimits``; ``step_half``: the wheel window's half-width in cells.
    """
    if missed.shape != known.shape:
        raise ValueError(f"missed {missed.shape} and known {known.shape} must have the same shape")
    cause = on_grid["cause"]
    unseen = seen_step(on_grid["height"], known, step_half) <= limits.max_step_m
    masks = {"class": missed & (cause == 1),
             "step, unseen": missed & (cause == 2) & unseen,
             "step, seen": missed & (cause == 2) & ~unseen,
             "slope": missed & (cause == 3)}
    excess = {"step, unseen": on_grid["step"] - limits.max_step_m, "step, seen": on_grid["step"] - limits.max_step_m,
              "slope": on_grid["slope"] - limits.max_slope_deg}
    out = {}
    for kind in KINDS:
        n = int(masks[kind].sum())
        median = float(np.median(excess[kind][masks[kind]])) if n and kind in excess else None
        out[kind] = {"cells": n, "median_excess": median}
    return out
