"""Risk-aware fusion (issue 15, docs/risk.md): traversable_probability, expected_cost, risk_cost (CVaR).

``RiskFusion(cost_table, prior=None, ...)`` turns the projector's decayed per-class counts (Dirichlet
pseudo-counts, ``semantic_count_<id>`` layers) and the geometric exceedance probability
(``GeometricTraversability.compute_uncertainty``) into a per-cell cost distribution and writes its
summaries; the computation is the C++ core (risk_fusion.hpp). A cell the camera never saw takes the
class prior: by default the class frequencies of the simulator's training worlds
(``config/class_prior.yaml``), so a LIDAR-only cell is priced by the chance that it is water or rubble.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from hybridtrav.config.loading import shipped_config
from hybridtrav.semantics.costs import SemanticCostTable, load_semantic_costs

__all__ = ["RiskFusion", "load_class_prior", "counted_class_ids", "DEFAULT_PRIOR_PATH", "check_cvar_alpha",
           "load_slope_prior"]

DEFAULT_PRIOR_PATH = shipped_config("class_prior.yaml")
PRIOR_SUM_TOLERANCE = 1e-3
RISK_OUTPUT_LAYERS = ("traversable_probability", "expected_cost", "risk_cost", "semantic_expected_cost",
                      "semantic_cost_std")


def check_cvar_alpha(cvar_alpha: Any) -> float:
    """``cvar_alpha`` as a float in (0, 1); TypeError/ValueError naming the problem otherwise."""
    if isinstance(cvar_alpha, bool) or not isinstance(cvar_alpha, (int, float, np.floating, np.integer)):
        raise TypeError(f"cvar_alpha must be a number in (0, 1), got {type(cvar_alpha).__name__}")
    if not (0.0 < float(cvar_alpha) < 1.0):
        raise ValueError(f"cvar_alpha must lie strictly between 0 and 1 (e.g. 0.9: the mean of the worst 10 %), "
                         f"got {cvar_alpha}")
    return float(cvar_alpha)


def counted_class_ids(cost_table: SemanticCostTable) -> list[int]:
    """Raw ids with a cost, ascending: the classes the projector counts (SemanticProjectorCore.counted_classes)."""
    return [int(i) for i in np.flatnonzero(~np.isnan(cost_table.cost_lookup()))]


def _read_prior_file(prior: str | Path | None) -> tuple[dict, str]:
    path = Path(prior) if prior is not None else DEFAULT_PRIOR_PATH
    if not path.is_file():
        raise FileNotFoundError(f"class prior not found: {path}")
    data = yaml.safe_load(path.read_text()) or {}
    if not isinstance(data, dict) or not isinstance(data.get("frequencies"), dict):
        raise ValueError(f"{path}: expected a mapping with a 'frequencies' mapping (class name -> frequency)")
    return data, str(path)


def _prior_vector(prior: Any, cost_table: SemanticCostTable, source: str) -> np.ndarray:
    if not isinstance(prior, Mapping):
        raise TypeError(f"prior must be a YAML path, a mapping of class names to frequencies or None, "
                        f"got {type(prior).__name__}")
    ids = counted_class_ids(cost_table)
    onto = cost_table.ontology
    vector = np.zeros(len(ids))
    for name, value in prior.items():
        raw = onto.by_name(name).raw_id if name in {c.name for c in onto.CLASSES} else None
        if raw is None or raw not in ids:
            raise ValueError(f"{source}: class {name!r} in the prior is not a class with a cost "
                             f"(known: {sorted(cost_table.costs)})")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
            raise ValueError(f"{source}: prior frequency of {name!r} must be a finite number >= 0, got {value!r}")
        vector[ids.index(raw)] = float(value)
    total = vector.sum()
    if abs(total - 1.0) > PRIOR_SUM_TOLERANCE:
        raise ValueError(f"{source}: prior frequencies must sum to 1, they sum to {total:.6g}")
    return vector / total


def load_class_prior(prior: str | Path | Mapping[str, float] | None, cost_table: SemanticCostTable) -> np.ndarray:
    """The prior over ``counted_class_ids(cost_table)`` (float64, sums to 1) from a YAML file with a
    ``frequencies`` mapping (class name -> frequency), such a mapping itself, or None (the shipped one).

    Classes left out get 0. Refused (ValueError naming the class or the sum): unknown or no-update class
    names, negative or non-finite values, frequencies that do not sum to 1 within 1e-3.
    """
    if prior is None or isinstance(prior, (str, Path)):
        data, source = _read_prior_file(prior)
        return _prior_vector(data["frequencies"], cost_table, source)
    return _prior_vector(prior, cost_table, "<dict>")


def load_slope_prior(prior: str | Path | Mapping[str, float] | None,
                     cost_table: SemanticCostTable) -> tuple[tuple[float, ...], np.ndarray] | None:
    """The prior by ground slope of a YAML file's optional ``by_slope`` list (``below_deg``: the bin's
    upper edge in degrees, ascending; ``frequencies``: as above): (upper edges in radians of all bins
    but the last, (bins, classes) table), or None without one (a mapping, or a file without it)."""
    if not (prior is None or isinstance(prior, (str, Path))):
        return None
    data, source = _read_prior_file(prior)
    bins = data.get("by_slope")
    if bins is None:
        return None
    if not isinstance(bins, list) or not bins or not all(isinstance(b, dict) for b in bins):
        raise ValueError(f"{source}: by_slope must be a list of {{below_deg, frequencies}} mappings")
    edges = [b.get("below_deg") for b in bins]
    if any(isinstance(e, bool) or not isinstance(e, (int, float)) or not 0 < e <= 90 for e in edges) \
            or sorted(set(edges)) != edges:
        raise ValueError(f"{source}: by_slope below_deg must be ascending numbers in (0, 90], got {edges}")
    table = np.stack([_prior_vector(b.get("frequencies"), cost_table, f"{source} by_slope[{i}]")
                      for i, b in enumerate(bins)])
    return tuple(math.radians(e) for e in edges[:-1]), table


def load_confusion(confusion: Any, cost_table: SemanticCostTable) -> np.ndarray | None:
    """P(true class | the segmenter says class j) over ``counted_class_ids`` (rows sum to 1) from a YAML
    file (``classes``: raw ids, ``matrix``: rows = said class, columns = true class), an array, or None."""
    if confusion is None:
        return None
    ids = counted_class_ids(cost_table)
    source = "<array>"
    if isinstance(confusion, (str, Path)):
        source = str(confusion)
        data = yaml.safe_load(Path(confusion).read_text()) or {}
        if not isinstance(data, dict) or data.get("classes") != ids:
            raise ValueError(f"{source}: 'classes' must list the counted raw ids {ids}")
        confusion = data.get("matrix")
    matrix = np.asarray(confusion, dtype=np.float64)
    if matrix.shape != (len(ids), len(ids)) or not np.isfinite(matrix).all() or (matrix < 0).any():
        raise ValueError(f"{source}: the confusion matrix must be {len(ids)} x {len(ids)}, finite and >= 0")
    if not np.allclose(matrix.sum(axis=1), 1.0, atol=PRIOR_SUM_TOLERANCE):
        raise ValueError(f"{source}: every row of the confusion matrix must sum to 1")
    return matrix / matrix.sum(axis=1, keepdims=True)


class RiskFusion:
    """The risk layers of a map (see the module docstring and docs/risk.md).

    ``cost_table``: a SemanticCostTable, a cost YAML path or None (shipped); ``prior``: see
    ``load_class_prior``; ``prior_strength``: pseudo-observations the prior is worth (> 0);
    ``cvar_alpha`` in (0, 1); ``alpha``, ``beta``: the eq. 5 weights of the non-lethal cost
    (normalised); ``lethal``: costs at or above it are lethal. ``geometry`` (the robot's
    GeometricConfig; the pipeline passes it) makes ``compute`` first rewrite the geometric lethal
    probability under docs/lethal.md's definition (``semantics/risk_geometry.py``; ``sigma_factor`` =
    the mapper's bounds factor); None keeps the core's t_g-shaped exceedances. ``confusion``
    (``load_confusion``): the segmenter's measured confusion; the counts c are read as c M (each
    observation's class probabilities mapped to the true classes'), see docs/risk.md.
    """

    def __init__(self, cost_table: SemanticCostTable | str | Path | None = None,
                 prior: str | Path | Mapping[str, float] | None = None, *, prior_strength: float = 1.0,
                 cvar_alpha: float = 0.9, alpha: float = 0.5, beta: float = 0.5, lethal: float = 1.0,
                 geometry: Any = None, sigma_factor: float = 2.0, confusion: Any = None) -> None:
        if cost_table is None or isinstance(cost_table, (str, Path)):
            cost_table = load_semantic_costs(cost_table)
        self.cost_table = cost_table
        self.cvar_alpha = check_cvar_alpha(cvar_alpha)
        if not (math.isfinite(prior_strength) and prior_strength > 0):
            raise ValueError(f"prior_strength must be > 0 pseudo-observations, got {prior_strength}")
        if not (math.isfinite(alpha) and math.isfinite(beta) and alpha >= 0 and beta >= 0 and alpha + beta > 0):
            raise ValueError(f"alpha and beta must be finite, >= 0 and not both 0, got {alpha}, {beta}")
        if not 0.0 < lethal <= 1.0:
            raise ValueError(f"lethal must lie in (0, 1], got {lethal}")
        self.class_ids = counted_class_ids(cost_table)
        lookup = cost_table.cost_lookup()
        self.class_costs = [float(lookup[i]) for i in self.class_ids]
        self.prior = load_class_prior(prior, cost_table)
        self.slope_prior = load_slope_prior(prior, cost_table)
        self.confusion = load_confusion(confusion, cost_table)
        self.prior_strength = float(prior_strength)
        self.semantic_weight = float(alpha) / float(alpha + beta)
        self.lethal = float(lethal)
        for name in ("critical_step", "critical_slope", "step_first_radius", "plane_fit_radius"):
            if geometry is not None and not hasattr(geometry, name):
                raise TypeError(f"geometry must be a GeometricConfig (with {name}), got {type(geometry).__name__}")
        if not (math.isfinite(sigma_factor) and sigma_factor > 0):
            raise ValueError(f"sigma_factor must be > 0, got {sigma_factor}")
        self.geometry, self.sigma_factor = geometry, float(sigma_factor)

    def compute(self, grid_map: Any, evidence: Any = None) -> Any:
        """Write the risk layers into ``grid_map`` from its geometric uncertainty layers and the count
        layers of ``evidence`` (the projector's grid, same geometry; default: ``grid_map`` itself)."""
        from hybridtrav import _core

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        if self.geometry is not None:
            from hybridtrav.semantics.risk_geometry import lethal_probability

            lethal_probability(grid_map, self.geometry, self.sigma_factor)
        evidence = grid_map if evidence is None else evidence
        by_slope = self.slope_prior is not None and "slope" in grid_map
        if self.confusion is None and not by_slope:
            self._compute(grid_map, evidence, self.prior, self.prior_strength)
            return grid_map
        return self._compute_with_counts(grid_map, evidence, by_slope)

    def _compute_with_counts(self, grid_map: Any, evidence: Any, by_slope: bool) -> Any:
        """The confusion and the per-cell (slope) prior in one core call: counts c M + s0 pi(cell) are
        written into temporary count layers of ``grid_map`` and the core's own prior gets a negligible
        weight (1e-9), so p = (c M + s0 pi(cell)) / (sum c + s0) (M keeps row sums: sum c M = sum c).
        A cell with no class evidence and unknown geometry is set back to NaN (the core would read the
        pseudo-counts as evidence). Count layers of ``grid_map`` itself are put back as they were."""
        names = [f"semantic_count_{i}" for i in self.class_ids]
        own = {n: np.array(grid_map[n]) for n in names if n in grid_map}  # put back afterwards
        counts = np.stack([np.nan_to_num(np.array(evidence[n], dtype=np.float32), nan=0.0) if n in evidence
                           else np.zeros(grid_map.shape, np.float32) for n in names])  # (K, rows, cols)
        seen = counts.sum(axis=0) > 0
        if self.confusion is not None:  # c'_k = sum_j c_j M[j, k], on the (few) cells with counts
            counts[:, seen] = self.confusion.T.astype(np.float32) @ counts[:, seen]
        s0 = np.float32(self.prior_strength)
        if by_slope:
            edges, table = self.slope_prior
            slope = np.array(grid_map["slope"])
            bins = np.where(np.isfinite(slope), np.digitize(np.nan_to_num(slope), edges), len(table))
            priors = np.vstack([table, self.prior[None, :]]).astype(np.float32) * s0  # last row: slope unknown
            for k in range(len(names)):
                counts[k] += priors[:, k][bins]
        else:
            counts += (s0 * self.prior.astype(np.float32))[:, None, None]
        for k, name in enumerate(names):
            if name not in grid_map:
                grid_map.add_layer(name)
            grid_map[name] = counts[k]
        try:
            self._compute(grid_map, grid_map, self.prior, 1e-9)
        finally:
            for name in names:
                if name in own:
                    grid_map[name] = own[name]
                else:
                    grid_map.remove_layer(name)
        p_geo, safe = np.array(grid_map["geometric_lethal_probability"]), np.array(grid_map["geometric_safe_cost"])
        unknown = ~seen & ~(np.isfinite(p_geo) & ((p_geo == 1.0) | np.isfinite(safe)))
        if unknown.any():
            for name in RISK_OUTPUT_LAYERS:
                values = np.array(grid_map[name])
                values[unknown] = np.nan
                grid_map[name] = values
        return grid_map

    def _compute(self, grid_map: Any, evidence: Any, prior: np.ndarray, prior_strength: float) -> None:
        from hybridtrav import _core

        _core.compute_risk(grid_map, evidence, self.class_ids, self.class_costs, prior.tolist(),
                           prior_strength=prior_strength, cvar_alpha=self.cvar_alpha,
                           semantic_weight=self.semantic_weight, lethal=self.lethal)
