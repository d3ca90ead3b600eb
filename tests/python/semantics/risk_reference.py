"""The calibration model of the risk fusion in Python: the reference the C++ core is tested against.

Until session 4 the pipeline ran this code (semantics/risk_geometry.py and RiskFusion._compute_with_counts);
the core now does all of it (geometric_uncertainty.hpp LethalEvent::kDefinition, risk_fusion.hpp slope
priors and confusion) and this module is kept only as the acceptance tests' reference, written as
directly as the model reads (numpy, float64 where it matters), not for speed. docs/risk.md section 2b.

``lethal_probability(grid, geometry, sigma_factor, step_ground_share)`` rewrites, after the core's
filter-window uncertainty (``compute_uncertainty``), in the same Gaussian model as the core:

* ``step_exceed_probability`` = g P(r1 > h_crit), r1 = max - min of the elevation over the wheel window
  (the first step window, 3 x 3 for the Warthog), or, where the map has the mapper's ``centre_height``,
  the cost layer's step (docs/lethal.md fix 6): the larger of that and the same range of the centre
  heights (a cell's elevation where its centre height is unknown); its upper bound u1 = max(upper_bound)
  - min(lower_bound) over the same window, sd = (u1 - e1) / (s sqrt 2) with e1 the elevations' range
  (the centre heights have no bounds) (sqrt(2 v) where the bounds are unknown);
* ``slope_exceed_probability`` from the gentler one-sided gradient (gx, gy); each difference of two
  heights has variance (v_cell + v_other) / run^2; |g| is taken as Gaussian with the larger of the two
  axes' spreads; where neither side of an axis is known the core's plane-fit value is kept;
* ``geometric_lethal_probability`` = 1 - (1 - P_slope)(1 - P_step) (roughness is not a lethal event);
  NaN when a term is unknown unless the known one is >= 0.5 (the step: before g); such a cell keeps the
  core's value, and a cell the core does not know stays unknown.

``reference_risk(fusion, grid, evidence)``: the slope prior and the confusion as counts c M + s0 pi(cell)
written into temporary count layers and one call of the core's plain fusion (prior weight 1e-9).
``reference_pipeline_risk``: both, as the pipeline used to run them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hybridtrav.semantics.risk import STEP_GROUND_SHARE

RISK_OUTPUT_LAYERS = ("traversable_probability", "expected_cost", "risk_cost", "semantic_expected_cost",
                      "semantic_cost_std")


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
    elevation_range = wheel_window_range(z, first)
    step = elevation_range
    if "centre_height" in grid:  # the cost layer's step: the larger of the two ranges
        centre = np.array(grid["centre_height"], dtype=np.float32)
        centre = np.where(np.isfinite(z) & np.isfinite(centre), centre, z)
        step = np.fmax(elevation_range, wheel_window_range(centre, first))
    spread = (_window(np.array(grid["upper_bound"], dtype=np.float32), first, True)
              - _window(np.array(grid["lower_bound"], dtype=np.float32), first, False)) - elevation_range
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


def reference_risk(fusion: Any, grid_map: Any, evidence: Any = None) -> Any:
    """The risk layers of ``fusion`` (a RiskFusion) with its slope prior and confusion applied in Python:
    counts c M + s0 pi(cell) are written into temporary count layers of ``grid_map`` and the core's own
    prior gets a negligible weight (1e-9), so p = (c M + s0 pi(cell)) / (sum c + s0) (M keeps row sums).
    A cell with no class evidence and unknown geometry is set back to NaN. Count layers of ``grid_map``
    itself are put back as they were."""
    from hybridtrav import _core

    evidence = grid_map if evidence is None else evidence
    by_slope = fusion.slope_prior is not None and "slope" in grid_map
    names = [f"semantic_count_{i}" for i in fusion.class_ids]
    own = {n: np.array(grid_map[n]) for n in names if n in grid_map}
    counts = np.stack([np.nan_to_num(np.array(evidence[n], dtype=np.float32), nan=0.0) if n in evidence
                       else np.zeros(grid_map.shape, np.float32) for n in names])  # (K, rows, cols)
    seen = counts.sum(axis=0) > 0
    if fusion.confusion is not None:  # c'_k = sum_j c_j M[j, k]
        counts[:, seen] = fusion.confusion.T.astype(np.float32) @ counts[:, seen]
    s0 = np.float32(fusion.prior_strength)
    if by_slope:
        edges, table = fusion.slope_prior
        slope = np.array(grid_map["slope"])
        bins = np.where(np.isfinite(slope), np.digitize(np.nan_to_num(slope), edges), len(table))
        priors = np.vstack([table, fusion.prior[None, :]]).astype(np.float32) * s0  # last row: slope unknown
        for k in range(len(names)):
            counts[k] += priors[:, k][bins]
    else:
        counts += (s0 * fusion.prior.astype(np.float32))[:, None, None]
    for k, name in enumerate(names):
        if name not in grid_map:
            grid_map.add_layer(name)
        grid_map[name] = counts[k]
    # without the projector's total the core reads every cell's counts (the pseudo-counts included)
    total = np.array(grid_map["semantic_evidence_total"]) if "semantic_evidence_total" in grid_map else None
    if total is not None:
        grid_map.remove_layer("semantic_evidence_total")
    try:
        _core.compute_risk(grid_map, grid_map, fusion.class_ids, fusion.class_costs, fusion.prior.tolist(),
                           prior_strength=1e-9, cvar_alpha=fusion.cvar_alpha,
                           semantic_weight=fusion.semantic_weight, lethal=fusion.lethal)
    finally:
        for name in names:
            if name in own:
                grid_map[name] = own[name]
            else:
                grid_map.remove_layer(name)
        if total is not None:
            grid_map.add_layer("semantic_evidence_total")
            grid_map["semantic_evidence_total"] = total
    p_geo, safe = np.array(grid_map["geometric_lethal_probability"]), np.array(grid_map["geometric_safe_cost"])
    unknown = ~seen & ~(np.isfinite(p_geo) & ((p_geo == 1.0) | np.isfinite(safe)))
    for name in RISK_OUTPUT_LAYERS:
        values = np.array(grid_map[name])
        values[unknown] = np.nan
        grid_map[name] = values
    return grid_map


def reference_pipeline_risk(fusion: Any, grid_map: Any, evidence: Any = None) -> Any:
    """What the pipeline's risk mode computed before the core did it: the core's filter-window
    uncertainty, ``lethal_probability`` over it, then ``reference_risk``. ``fusion`` needs ``geometry``."""
    from hybridtrav.geometry.traversability import GeometricTraversability

    GeometricTraversability(fusion.geometry).compute_uncertainty(grid_map, fusion.sigma_factor)
    lethal_probability(grid_map, fusion.geometry, fusion.sigma_factor, fusion.step_ground_share)
    return reference_risk(fusion, grid_map, evidence)
