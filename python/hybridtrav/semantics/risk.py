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

__all__ = ["RiskFusion", "load_class_prior", "counted_class_ids", "DEFAULT_PRIOR_PATH", "check_cvar_alpha"]

DEFAULT_PRIOR_PATH = shipped_config("class_prior.yaml")
PRIOR_SUM_TOLERANCE = 1e-3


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


def load_class_prior(prior: str | Path | Mapping[str, float] | None, cost_table: SemanticCostTable) -> np.ndarray:
    """The prior over ``counted_class_ids(cost_table)`` (float64, sums to 1) from a YAML file with a
    ``frequencies`` mapping (class name -> frequency), such a mapping itself, or None (the shipped one).

    Classes left out get 0. Refused (ValueError naming the class or the sum): unknown or no-update class
    names, negative or non-finite values, frequencies that do not sum to 1 within 1e-3.
    """
    source = "<dict>"
    if prior is None or isinstance(prior, (str, Path)):
        path = Path(prior) if prior is not None else DEFAULT_PRIOR_PATH
        if not path.is_file():
            raise FileNotFoundError(f"class prior not found: {path}")
        data = yaml.safe_load(path.read_text()) or {}
        if not isinstance(data, dict) or not isinstance(data.get("frequencies"), dict):
            raise ValueError(f"{path}: expected a mapping with a 'frequencies' mapping (class name -> frequency)")
        prior, source = data["frequencies"], str(path)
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


class RiskFusion:
    """The risk layers of a map (see the module docstring and docs/risk.md).

    ``cost_table``: a SemanticCostTable, a cost YAML path or None (shipped); ``prior``: see
    ``load_class_prior``; ``prior_strength``: pseudo-observations the prior is worth (> 0);
    ``cvar_alpha`` in (0, 1); ``alpha``, ``beta``: the eq. 5 weights of the non-lethal cost
    (normalised); ``lethal``: costs at or above it are lethal.
    """

    def __init__(self, cost_table: SemanticCostTable | str | Path | None = None,
                 prior: str | Path | Mapping[str, float] | None = None, *, prior_strength: float = 1.0,
                 cvar_alpha: float = 0.9, alpha: float = 0.5, beta: float = 0.5, lethal: float = 1.0) -> None:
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
        self.prior_strength = float(prior_strength)
        self.semantic_weight = float(alpha) / float(alpha + beta)
        self.lethal = float(lethal)

    def compute(self, grid_map: Any, evidence: Any = None) -> Any:
        """Write the risk layers into ``grid_map`` from its geometric uncertainty layers and the count
        layers of ``evidence`` (the projector's grid, same geometry; default: ``grid_map`` itself)."""
        from hybridtrav import _core

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        _core.compute_risk(grid_map, grid_map if evidence is None else evidence, self.class_ids, self.class_costs,
                           self.prior.tolist(), prior_strength=self.prior_strength, cvar_alpha=self.cvar_alpha,
                           semantic_weight=self.semantic_weight, lethal=self.lethal)
        return grid_map
