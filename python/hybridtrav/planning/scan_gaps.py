"""Scan gaps: unknown cells between known ones that the LIDAR's ring pattern leaves, not unseen ground.

Far from the sensor a 2.5D map is striped: 10-15 m ahead the rings of a 64-beam LIDAR lie 0.2-1 m
apart on the ground and leave unknown cells between them, a third to a half of the cells under a
1.5 x 1.4 m footprint there. The planner's rule "a pose may see at most ``max_unknown_fraction`` of
its cells unknown" is meant for ground nobody has seen (behind a ledge, outside the field of view);
applied to ring gaps it blocks every pose in the far field, and on the evaluation worlds it cut the
goal 15 m ahead off in 5 of 10 worlds (docs/planning.md).

A **scan gap** is an unknown cell that a 3 x 3 morphological closing of the known cells fills: every
cell of its 3 x 3 neighbourhood has a known cell within its own 3 x 3 neighbourhood. That fills gaps
up to two cells (0.2 m at 0.1 m) wide between known cells, and ground sampled at least every third
cell; a shadow wider than that stays unknown. Scan gaps are planned as known cells costing
``unknown_cost`` (what the ``cost`` policy charges for unknown ground anyway), so they no longer count
towards the unknown fraction. Under the ``lethal`` policy nothing is filled: the user asked every
unknown cell to block.
"""

from __future__ import annotations

import numpy as np


def scan_gap_cells(cost: np.ndarray) -> np.ndarray:
    """Boolean mask of the scan gaps of ``cost`` (NaN = unknown); see the module docstring. Cells
    beyond the array's edge count as covered (the edge does not keep a gap open)."""
    values = np.asarray(cost)
    if values.ndim != 2:
        raise ValueError(f"cost must be a 2-D array, got shape {values.shape}")
    known = ~np.isnan(values)  # +-inf is not unknown: the planner refuses it, naming the cell
    near_known = _any_in_3x3(known, outside=False)
    closed = ~_any_in_3x3(~near_known, outside=False)  # erosion of the dilation: all 3 x 3 neighbours near a known cell
    return closed & ~known


def fill_scan_gaps(cost: np.ndarray, fill: float) -> tuple[np.ndarray, int]:
    """(a float32 copy of ``cost`` with its scan gaps set to ``fill``, how many were filled)."""
    if not (np.isfinite(fill) and 0.0 <= fill <= 1.0):
        raise ValueError(f"the scan-gap cost must lie in [0, 1], got {fill}")
    gaps = scan_gap_cells(cost)
    out = np.array(cost, dtype=np.float32)
    out[gaps] = np.float32(fill)
    return out, int(gaps.sum())


def _any_in_3x3(mask: np.ndarray, outside: bool) -> np.ndarray:
    padded = np.pad(mask, 1, constant_values=outside)
    rows, cols = mask.shape
    out = np.zeros_like(mask)
    for dr in range(3):
        for dc in range(3):
            out |= padded[dr:dr + rows, dc:dc + cols]
    return out
