"""Fusion of the semantic and geometric cost maps: t_f = a * t_t + b * t_g, eq. 5 of the seed paper,
"Hybrid Terrain Traversability Analysis in Off-road Environments".

Weights are normalised (a = alpha / (alpha + beta), b = beta / (alpha + beta)) so that the fused cost
stays in [0, 1] like its inputs; weights that already sum to 1 are used as given. A cell is lethal (1)
wherever either input is lethal, whatever the weights: a tree with flat ground geometry, or a step
on grass, must stay impassable. Where only one input is known the policy ``one_known`` decides:
``"use_known"`` (default) takes the known cost alone (the camera sees a narrow wedge of the map, so
the geometric cost must stand on its own elsewhere), ``"unknown"`` leaves the cell NaN.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

__all__ = ["fuse_costs", "ONE_KNOWN_POLICIES"]

ONE_KNOWN_POLICIES = ("use_known", "unknown")


def _check_cost(name: str, cost: np.ndarray) -> np.ndarray:
    array = np.asarray(cost)
    if not np.issubdtype(array.dtype, np.floating):
        raise TypeError(f"{name} must be a float array (NaN = unknown), got dtype {array.dtype}")
    finite = array[np.isfinite(array)]
    if np.isinf(array).any() or (finite.size and (finite.min() < 0.0 or finite.max() > 1.0)):
        bad = array[~np.isnan(array)]
        raise ValueError(f"{name} must hold costs in [0, 1] or NaN, got values in [{bad.min()}, {bad.max()}]")
    return array.astype(np.float32, copy=False)


def fuse_costs(
    semantic_cost: np.ndarray,
    geometric_cost: np.ndarray,
    alpha: float = 0.5,
    beta: float = 0.5,
    *,
    one_known: Literal["use_known", "unknown"] = "use_known",
    lethal: float = 1.0,
) -> np.ndarray:
    """Fuse semantic (t_t) and geometric (t_g) costs into t_f (float32, same shape, NaN unknown).

    ``alpha`` and ``beta`` must be finite, >= 0 and not both 0; they are normalised to sum to 1.
    Cells where either input is >= ``lethal`` get 1.0 (even when the other is unknown). Cells where
    only one input is known follow ``one_known`` (see the module docstring); cells where neither is
    known are NaN. Inputs must have the same shape and hold values in [0, 1] or NaN.
    """
    for name, weight in (("alpha", alpha), ("beta", beta)):
        if isinstance(weight, bool) or not isinstance(weight, (int, float, np.floating, np.integer)):
            raise TypeError(f"{name} must be a number, got {type(weight).__name__}")
        if not math.isfinite(weight) or weight < 0:
            raise ValueError(f"{name} must be finite and >= 0, got {weight}")
    if alpha + beta <= 0:
        raise ValueError(f"alpha + beta must be > 0, got alpha={alpha}, beta={beta}")
    if one_known not in ONE_KNOWN_POLICIES:
        raise ValueError(f"one_known must be one of {ONE_KNOWN_POLICIES}, got {one_known!r}")
    if not (0.0 < lethal <= 1.0):
        raise ValueError(f"lethal must lie in (0, 1], got {lethal}")
    semantic = _check_cost("semantic_cost", semantic_cost)
    geometric = _check_cost("geometric_cost", geometric_cost)
    if semantic.shape != geometric.shape:
        raise ValueError(f"semantic_cost {semantic.shape} and geometric_cost {geometric.shape} must have the same shape")

    a = float(alpha) / float(alpha + beta)
    b = 1.0 - a
    known_s = ~np.isnan(semantic)
    known_g = ~np.isnan(geometric)
    fused = np.full(semantic.shape, np.nan, dtype=np.float32)
    both = known_s & known_g
    fused[both] = a * semantic[both] + b * geometric[both]
    if one_known == "use_known":
        fused[known_s & ~known_g] = semantic[known_s & ~known_g]
        fused[known_g & ~known_s] = geometric[known_g & ~known_s]
    with np.errstate(invalid="ignore"):
        is_lethal = (semantic >= lethal) | (geometric >= lethal)
    fused[is_lethal] = 1.0
    return fused
