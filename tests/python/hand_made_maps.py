"""Hand-made cost maps for the planner tests: paint a box of cells with a value."""

from __future__ import annotations

import numpy as np


def paint_box(grid, layer: str, x0: float, x1: float, y0: float, y1: float, value: float = 1.0) -> None:
    """Set the cells of ``layer`` whose centres lie in [x0, x1] x [y0, y1] (rows along y, cols along x)."""
    rows, cols = grid.shape
    x = np.array([grid.position_of(0, c)[0] for c in range(cols)])
    y = np.array([grid.position_of(r, 0)[1] for r in range(rows)])
    inside_x = (x >= x0 - 1e-9) & (x <= x1 + 1e-9)
    inside_y = (y >= y0 - 1e-9) & (y <= y1 + 1e-9)
    cells = grid[layer]  # a writable view
    cells[np.ix_(inside_y, inside_x)] = value
