"""The geometric lethal probability under the project's one definition of lethal (docs/lethal.md).

``traversable_probability`` claims to be P(the cell is not lethal). Lethal is defined once
(docs/lethal.md, sim/ground_truth.py): a lethal class, or a **step** over h_crit within the cell's
*wheel window* (the first step window, 3 x 3 for the Warthog), or a **slope** over s_crit of the
ground *under* the cell (per axis the gentler of the two one-sided differences over the plane-fit
half-width; 0 where they disagree). Roughness is not part of it. The exceedances of the C++ core
(geometric_uncertainty.hpp) are those of the filter's t_g: the step's second window (7 x 7) and the
9 x 9 plane fit see an obstacle from 3-4 cells away, and roughness flags the ground around anything
tall, so P_g read about 1 on a band of ground that is truly fine (on the training worlds 101-104 that
band held two thirds of the cells with P < 0.1, most of the calibration error; docs/risk.md).

``lethal_probability(grid, geometry, sigma_factor)`` recomputes, in the same Gaussian model as the core:

* ``step_exceed_probability`` (times g, below) from the wheel-window range r1 = max - min of the elevation, its upper
  bound u1 = max(upper_bound) - min(lower_bound) over the same window, sd = (u1 - r1) / (s sqrt 2)
  (as the core's; sd = sqrt(2 v) where the bounds are unknown);
* ``slope_exceed_probability`` from the gentler one-sided gradient (gx, gy); each difference of two
  heights has variance (v_cell + v_other) / run^2; |g| is taken as Gaussian with the larger of the two
  axes' spreads; where neither side of an axis is known the core's plane-fit value is kept;
* ``geometric_lethal_probability`` = 1 - (1 - P_slope)(1 - P_step); the core's roughness exceedance
  stays in its layer (and in ``geometric_safe_cost``, the non-lethal cost) but is not a lethal event.
  Unknown as the core: NaN when a term is unknown unless the known one is >= 0.5 (for the step:
  its exceedance before g); such a cell keeps the core's value, and a cell the core does not know
  stays unknown: the known cells are t_g's.

**Whose step?** The map's surface includes what stands on the ground, the definition's step is the
ground's: a cell beside a tree trunk, or under a bush, has a wheel-window range far over h_crit and
is not lethal (the trunk's own cells are, by class; a bush is costly, not lethal). Geometry alone
cannot tell a ledge from an object, so the step term is P_step = g * P(range > h_crit), g =
``STEP_GROUND_SHARE``: the share of cells with P(range > h_crit) >= 0.5 that are truly lethal, measured
on the calibration training worlds 101-104 (oracle, 40-frame drives: 0.513, 0.538, 0.464, 0.597;
pooled 3054 / 5835 = 0.523; benchmarks/risk_calibration.py). With g above 1 - cvar_alpha such a cell
still has risk_cost 1 (lethal for the planner); the probability says how often it truly is.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

STEP_GROUND_SHARE = 0.52

__all__ = ["STEP_GROUND_SHARE", "exceed_probability", "lethal_probability", "wheel_window_range", "gentler_gradient"]


def _erfc(x: np.ndarray) -> np.ndarray:
    """erfc elementwise (Abramowitz & Stegun 7.1.26, absolute error < 1.5e-7: far below what the
    Gaussian model can claim), vectorised; erfc(-x) = 2 - erfc(x)."""
    a = np.abs(x)
    t = 1.0 / (1.0 + 0.3275911 * a)
    poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741 + t * (-1.453152027 + t * 1.061405429))))
    tail = poly * np.exp(-a * a)
    return np.where(x >= 0, tail, 2.0 - tail)


def exceed_probability(mean: np.ndarray, sd: np.ndarray, limit: float) -> np.ndarray:
    """P(x > limit) for x ~ N(mean, sd^2), elementwise; sd <= 0 or NaN: the hard threshold; NaN mean: NaN."""
    mean = np.asarray(mean, dtype=np.float64)
    sd = np.broadcast_to(np.asarray(sd, dtype=np.float64), mean.shape)
    out = np.where(mean > limit, 1.0, 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        z = (limit - mean) / sd
        spread = (sd > 0) & np.isfinite(z)
        out = np.where(spread, np.where(z > 0, 0.0, 1.0), out)
        soft = spread & (np.abs(z) < 8.0)
    if soft.any():
        out[soft] = 0.5 * _erfc(z[soft] / math.sqrt(2.0))
    out[np.isnan(mean)] = np.nan
    return out


def _window(values: np.ndarray, half: int, largest: bool) -> np.ndarray:
    """Sliding max (or min) over a (2 half + 1)^2 window ignoring NaN; -inf/+inf where all are NaN."""
    import cv2

    fill = -np.inf if largest else np.inf
    a = np.where(np.isnan(values), np.float32(fill), values).astype(np.float32, copy=False)
    kernel = np.ones((2 * half + 1, 2 * half + 1), np.uint8)
    op = cv2.dilate if largest else cv2.erode
    return op(a, kernel, borderType=cv2.BORDER_CONSTANT, borderValue=fill)


def wheel_window_range(values: np.ndarray, half: int) -> np.ndarray:
    """max - min of ``values`` over the (2 half + 1)^2 window of each cell (NaN cells ignored; NaN where
    the cell itself is NaN)."""
    values = np.asarray(values, dtype=np.float32)
    out = _window(values, half, True) - _window(values, half, False)
    out[~np.isfinite(values)] = np.nan
    return out


def _shift(a: np.ndarray, k: int, axis: int) -> np.ndarray:
    """out[i] = a[i + k] along ``axis`` (NaN beyond the border)."""
    out = np.full_like(a, np.nan)
    n = a.shape[axis]
    src = [slice(None)] * a.ndim
    dst = [slice(None)] * a.ndim
    if k >= 0:
        src[axis], dst[axis] = slice(k, n), slice(0, n - k)
    else:
        src[axis], dst[axis] = slice(0, n + k), slice(-k, n)
    out[tuple(dst)] = a[tuple(src)]
    return out


def gentler_gradient(z: np.ndarray, v: np.ndarray, half: int, resolution: float, axis: int):
    """(gradient, variance) along ``axis`` (1 = x = columns, 0 = y = rows): the gentler of the two
    one-sided differences over ``half`` cells where they agree in sign, 0 where they disagree, the
    known one where only one is (NaN where neither); variance of the chosen difference."""
    run = half * resolution
    forward = (_shift(z, half, axis) - z) / run
    backward = (z - _shift(z, -half, axis)) / run
    v_forward, v_backward = (v + _shift(v, half, axis)) / run**2, (v + _shift(v, -half, axis)) / run**2
    use_forward = np.abs(forward) < np.abs(backward)
    with np.errstate(invalid="ignore"):
        agree = forward * backward > 0
    gradient = np.where(agree, np.where(use_forward, forward, backward), 0.0)
    variance = np.where(use_forward, v_forward, v_backward)
    only_b, only_f = np.isnan(forward) & ~np.isnan(backward), np.isnan(backward) & ~np.isnan(forward)
    gradient = np.where(only_b, backward, np.where(only_f, forward, gradient))
    variance = np.where(only_b, v_backward, np.where(only_f, v_forward, variance))
    neither = np.isnan(forward) & np.isnan(backward)
    gradient[neither] = variance[neither] = np.nan
    return gradient, variance


def lethal_probability(grid: Any, geometry: Any, sigma_factor: float = 2.0,
                       step_ground_share: float = STEP_GROUND_SHARE) -> Any:
    """Rewrite ``step_exceed_probability``, ``slope_exceed_probability`` and
    ``geometric_lethal_probability`` of ``grid`` (after ``compute_uncertainty``) as the module docstring
    says. ``geometry``: the robot's GeometricConfig (critical_step, critical_slope in rad,
    step_first_radius, plane_fit_radius); ``sigma_factor``: the mapper's bounds factor s;
    ``step_ground_share``: g in (0, 1] (1: every step over h_crit is the ground's)."""
    from hybridtrav.sim.ground_truth import window_half_width

    if not (math.isfinite(sigma_factor) and sigma_factor > 0):
        raise ValueError(f"sigma_factor must be > 0, got {sigma_factor}")
    if not 0.0 < step_ground_share <= 1.0:
        raise ValueError(f"step_ground_share must lie in (0, 1], got {step_ground_share}")
    for name in ("elevation", "variance", "upper_bound", "lower_bound", "slope_exceed_probability"):
        if name not in grid:
            raise KeyError(f"the geometric lethal probability needs the layer {name!r}; run compute() and "
                           f"compute_uncertainty() first")
    res = float(grid.resolution)
    z = np.array(grid["elevation"], dtype=np.float32)
    v = np.clip(np.nan_to_num(np.array(grid["variance"], dtype=np.float32), nan=0.0), 0.0, None)
    first = window_half_width(float(geometry.step_first_radius), res)
    step = wheel_window_range(z, first)
    spread = (_window(np.array(grid["upper_bound"], dtype=np.float32), first, True)
              - _window(np.array(grid["lower_bound"], dtype=np.float32), first, False)) - step
    sd_step = np.where(np.isfinite(spread), np.clip(spread, 0.0, None) / (sigma_factor * math.sqrt(2.0)),
                       np.sqrt(2.0 * v))
    p_step = step_ground_share * exceed_probability(step, sd_step, float(geometry.critical_step))
    half = window_half_width(float(geometry.plane_fit_radius), res)
    gx, vx = gentler_gradient(z, v, half, res, axis=1)
    gy, vy = gentler_gradient(z, v, half, res, axis=0)
    p_slope = exceed_probability(np.hypot(gx, gy), np.sqrt(np.fmax(vx, vy)), math.tan(float(geometry.critical_slope)))
    core_slope = np.array(grid["slope_exceed_probability"], dtype=np.float64)
    p_slope = np.where(np.isnan(p_slope) & np.isfinite(z), core_slope, p_slope)
    keep = lambda p: np.nan_to_num(p, nan=0.0)  # noqa: E731
    p_lethal = 1.0 - (1.0 - keep(p_slope)) * (1.0 - keep(p_step))
    with np.errstate(invalid="ignore"):
        decided = (p_slope >= 0.5) | (p_step >= 0.5 * step_ground_share)
    p_lethal = np.where((np.isfinite(p_slope) & np.isfinite(p_step)) | decided, p_lethal, np.nan)
    # Which cells are known stays the core's (as t_g's, so eq. 5 and risk know the same cells): where this
    # definition's terms are unknown (slope at the map's sparse edge) the core's value stays
    if "geometric_lethal_probability" in grid:
        core = np.array(grid["geometric_lethal_probability"], dtype=np.float64)
        p_lethal = np.where(np.isnan(core), np.nan, np.where(np.isnan(p_lethal), core, p_lethal))
    for name, values in (("step_exceed_probability", p_step), ("slope_exceed_probability", p_slope),
                         ("geometric_lethal_probability", p_lethal)):
        if name not in grid:
            grid.add_layer(name)
        grid[name] = values.astype(np.float32)
    return grid
