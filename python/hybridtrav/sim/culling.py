"""Candidate (ray, primitive) pairs for rays from one origin, by binning ray directions in angle.

Rays are sorted into bins of ``BIN_DEG`` in azimuth and elevation. A primitive's bounding sphere,
seen from the origin, covers a cap of angular radius ``asin(r / D)``; the bins that cap overlaps
(elevation rows times an azimuth interval widened by ``1 / cos(elevation)``) give its candidate
rays. The result is a superset of the rays that can hit the sphere, so exact tests stay exact,
and the work is proportional to the rays near each primitive instead of rays x primitives.
"""

from __future__ import annotations

import numpy as np

BIN_DEG = 0.5


def _expand_ranges(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Concatenate ``arange(s, e)`` for all pairs; also return which pair each element came from."""
    lengths = np.maximum(ends - starts, 0)
    total = int(lengths.sum())
    owner = np.repeat(np.arange(len(starts)), lengths)
    offsets = np.cumsum(lengths) - lengths
    return np.arange(total) - np.repeat(offsets, lengths) + np.repeat(starts, lengths), owner


def candidate_pairs(
    origin: np.ndarray, directions: np.ndarray, centers: np.ndarray, radii: np.ndarray
):
    """Return (ray_index, primitive_index) arrays of candidate pairs (single ``origin`` (3,))."""
    n_az = round(360.0 / BIN_DEG)
    n_el = round(180.0 / BIN_DEG)
    step = np.radians(BIN_DEG)
    az = np.arctan2(directions[:, 1], directions[:, 0])
    el = np.arcsin(np.clip(directions[:, 2], -1.0, 1.0))
    ia = np.clip(((az + np.pi) / step).astype(np.int64), 0, n_az - 1)
    ie = np.clip(((el + np.pi / 2) / step).astype(np.int64), 0, n_el - 1)
    key = ie * n_az + ia
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]

    rel = centers - origin
    dist = np.linalg.norm(rel, axis=1)
    inside = dist <= radii * 1.0001
    alpha = np.arcsin(np.clip(radii / np.maximum(dist, 1e-9), 0.0, 1.0)) + step  # one bin of slack
    c_az = np.arctan2(rel[:, 1], rel[:, 0])
    c_el = np.arcsin(np.clip(rel[:, 2] / np.maximum(dist, 1e-9), -1.0, 1.0))
    el_lo, el_hi = c_el - alpha, c_el + alpha
    pole = (el_hi >= np.pi / 2 - step) | (el_lo <= -np.pi / 2 + step) | inside
    max_abs_el = np.minimum(np.maximum(np.abs(el_lo), np.abs(el_hi)), np.pi / 2 - step)
    half_az = np.where(pole, np.pi, np.minimum(alpha / np.cos(max_abs_el), np.pi))
    r0 = np.clip(((el_lo + np.pi / 2) / step).astype(np.int64), 0, n_el - 1)
    r1 = np.clip(((el_hi + np.pi / 2) / step).astype(np.int64), 0, n_el - 1)
    r0 = np.where(inside, 0, r0)
    r1 = np.where(inside, n_el - 1, r1)
    # One (primitive, elevation row) entry per row the cap covers.
    rows_per = r1 - r0 + 1
    prim = np.repeat(np.arange(len(centers)), rows_per)
    row = np.repeat(r0, rows_per) + (
        np.arange(rows_per.sum()) - np.repeat(np.cumsum(rows_per) - rows_per, rows_per)
    )
    full = half_az[prim] >= np.pi
    a0 = ((c_az[prim] - half_az[prim] + np.pi) / step).astype(np.int64)
    a1 = ((c_az[prim] + half_az[prim] + np.pi) / step).astype(np.int64)
    a0 = np.where(full, 0, a0)
    a1 = np.where(full, n_az - 1, a1)
    # Split azimuth intervals that wrap past +-180 deg into two.
    seg_lo = [np.clip(a0, 0, n_az - 1)]
    seg_hi = [np.clip(a1, 0, n_az - 1)]
    seg_prim = [prim]
    seg_row = [row]
    wrap_lo, wrap_hi = a0 < 0, a1 >= n_az
    for m, lo, hi in (
        (wrap_lo, a0 + n_az, np.full_like(a0, n_az - 1)),
        (wrap_hi, np.zeros_like(a1), a1 - n_az),
    ):
        seg_lo.append(lo[m])
        seg_hi.append(np.minimum(hi[m], n_az - 1))
        seg_prim.append(prim[m])
        seg_row.append(row[m])
    lo, hi = np.concatenate(seg_lo), np.concatenate(seg_hi)
    prim, row = np.concatenate(seg_prim), np.concatenate(seg_row)
    starts = np.searchsorted(sorted_key, row * n_az + lo, side="left")
    ends = np.searchsorted(sorted_key, row * n_az + hi, side="right")
    pos, owner = _expand_ranges(starts, ends)
    return order[pos], prim[owner]
