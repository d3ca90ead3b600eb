"""Risk-aware fusion (issue 15, docs/risk.md): traversable_probability, expected_cost, risk_cost (CVaR).

``RiskFusion(cost_table, prior=None, ...)`` turns the projector's decayed per-class counts (Dirichlet
pseudo-counts, ``semantic_count_<id>`` layers) and the geometric exceedance probability
(``GeometricTraversability.compute_uncertainty``) into a per-cell cost distribution and writes its
summaries; the computation is the C++ core (geometric_uncertainty.hpp, risk_fusion.hpp), this module
loads and checks the settings. A cell the camera never saw takes the class prior: by default the class
frequencies of the simulator's training worlds by ground slope (``config/class_prior.yaml``), so a
LIDAR-only cell is priced by the chance that it is water or rubble.

**Whose step?** (``STEP_GROUND_SHARE``, the core's ``step_ground_share``.) The map's surface includes
what stands on the ground, the definition's step is the ground's: a cell beside a tree trunk, or under
a bush, has a wheel-window range far over h_crit and is not lethal (the trunk's own cells are, by class;
a bush is costly, not lethal). Geometry alone cannot tell a ledge from an object, so the step term is
P_step = g * P(range > h_crit), g = the share of cells with P(range > h_crit) >= 0.5 that are truly
lethal, measured on the calibration training worlds 101-104 (oracle, 40-frame drives: 0.513, 0.538,
0.464, 0.597; pooled 3054 / 5835 = 0.523; benchmarks/risk_calibration.py). With g above 1 - cvar_alpha
such a cell still has risk_cost 1 (lethal for the planner); the probability says how often it truly is.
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
           "load_slope_prior", "load_confusion", "STEP_GROUND_SHARE"]

DEFAULT_PRIOR_PATH = shipped_config("class_prior.yaml")
PRIOR_SUM_TOLERANCE = 1e-3
STEP_GROUND_SHARE = 0.52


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
    ``load_class_prior`` (with a ``by_slope`` table each cell takes its slope bin's prior, the pooled
    one where the slope is unknown); ``prior_strength``: pseudo-observations the prior is worth (> 0);
    ``cvar_alpha`` in (0, 1); ``alpha``, ``beta``: the eq. 5 weights of the non-lethal cost
    (normalised); ``lethal``: costs at or above it are lethal. ``geometry`` (the robot's
    GeometricConfig; the pipeline passes it) makes ``compute`` first write the geometric uncertainty
    with the lethal event of docs/lethal.md's definition (the core's ``LethalEvent.definition``: the
    wheel-window step times ``step_ground_share``, the gentler one-sided slope, no roughness;
    ``sigma_factor`` = the mapper's bounds factor); None: the caller has written the uncertainty
    layers. ``confusion`` (``load_confusion``): the segmenter's measured confusion; the core reads
    the counts c as c M (each observation's class probabilities mapped to the true classes').
    """

    def __init__(self, cost_table: SemanticCostTable | str | Path | None = None,
                 prior: str | Path | Mapping[str, float] | None = None, *, prior_strength: float = 1.0,
                 cvar_alpha: float = 0.9, alpha: float = 0.5, beta: float = 0.5, lethal: float = 1.0,
                 geometry: Any = None, sigma_factor: float = 2.0, confusion: Any = None,
                 step_ground_share: float = STEP_GROUND_SHARE) -> None:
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
        if not (math.isfinite(sigma_factor) and sigma_factor > 0):
            raise ValueError(f"sigma_factor must be > 0, got {sigma_factor}")
        from hybridtrav.geometry.traversability import GeometricTraversability, check_step_ground_share

        self.step_ground_share = check_step_ground_share(step_ground_share)
        self.geometry, self.sigma_factor = geometry, float(sigma_factor)
        self._traversability = None
        if geometry is not None:
            self._traversability = GeometricTraversability(geometry)  # TypeError for anything but a config

    def compute(self, grid_map: Any, evidence: Any = None) -> Any:
        """Write the risk layers into ``grid_map`` (after ``GeometricTraversability.compute``; with
        ``geometry`` the uncertainty layers too) from the count layers of ``evidence`` (the projector's
        grid, same geometry; default: ``grid_map`` itself). One core call each."""
        from hybridtrav import _core

        if not isinstance(grid_map, _core.GridMap):
            raise TypeError(f"grid_map must be a hybridtrav.GridMap, got {type(grid_map).__name__}")
        if self._traversability is not None:
            self._traversability.compute_uncertainty(grid_map, self.sigma_factor, lethal_event="definition",
                                                     step_ground_share=self.step_ground_share)
        evidence = grid_map if evidence is None else evidence
        edges, table = ((), [])
        if self.slope_prior is not None and "slope" in grid_map:
            edges, table = self.slope_prior[0], self.slope_prior[1].tolist()
        confusion = self.confusion.tolist() if self.confusion is not None else []
        _core.compute_risk(grid_map, evidence, self.class_ids, self.class_costs, self.prior.tolist(),
                           prior_strength=self.prior_strength, cvar_alpha=self.cvar_alpha,
                           semantic_weight=self.semantic_weight, lethal=self.lethal,
                           slope_bin_edges=list(edges), slope_priors=table, confusion=confusion)
        return grid_map
