"""The per-class semantic cost table (t_t of the seed paper): loading, validation and lookup tables.

The table lives in ``config/semantic_costs.yaml``: ``costs`` maps a RELLIS-3D class name to a cost in
[0, 1] (0 free, 1 lethal), and ``no_update`` lists the classes that say nothing about the ground and
never change a map cell (void and sky). Every class of the ontology must appear in exactly one of the
two, so that no pixel of a valid mask can fall through the table; void and sky must be no-update.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np
import yaml

from hybridtrav.config.loading import shipped_config
from hybridtrav.semantics import ontology as default_ontology

__all__ = ["SemanticCostTable", "load_semantic_costs", "default_cost_table", "DEFAULT_COST_TABLE_PATH"]

DEFAULT_COST_TABLE_PATH = shipped_config("semantic_costs.yaml")


@dataclass(frozen=True)
class SemanticCostTable:
    """A validated class -> cost table over an ontology (raw ids, see ``hybridtrav.semantics.ontology``).

    ``costs`` maps class names to costs in [0, 1]; ``no_update`` names the classes that never update a
    cell. ``cost_lookup()`` and ``no_update_mask()`` give the 256-entry tables indexed by raw id that
    the C++ projector uses; ids outside the ontology have no cost (NaN) and are refused in masks.
    """

    costs: Mapping[str, float]
    no_update: frozenset[str]
    ontology: ModuleType = field(default=default_ontology, repr=False, compare=False)
    source: str = "<dict>"

    def __post_init__(self) -> None:
        _validate(self.costs, self.no_update, self.ontology, self.source)

    def cost_of(self, name: str) -> float:
        """Cost of class ``name``; ``KeyError`` for a no-update or unknown class."""
        if name not in self.costs:
            raise KeyError(f"class {name!r} has no cost in {self.source} (no-update classes: {sorted(self.no_update)})")
        return float(self.costs[name])

    @property
    def no_update_raw_ids(self) -> frozenset[int]:
        """Raw ids of the no-update classes."""
        return frozenset(self.ontology.by_name(n).raw_id for n in self.no_update)

    def cost_lookup(self) -> np.ndarray:
        """(256,) float32: cost by raw id, NaN for no-update classes and ids outside the ontology."""
        lut = np.full(256, np.nan, dtype=np.float32)
        for name, cost in self.costs.items():
            lut[self.ontology.by_name(name).raw_id] = cost
        return lut

    def no_update_mask(self) -> np.ndarray:
        """(256,) bool: True for the raw ids of no-update classes."""
        mask = np.zeros(256, dtype=bool)
        mask[list(self.no_update_raw_ids)] = True
        return mask


def _validate(costs: Mapping[str, Any], no_update: frozenset[str], onto: ModuleType, source: str) -> None:
    known = {c.name for c in onto.CLASSES}
    for name, cost in costs.items():
        if name not in known:
            raise ValueError(f"{source}: unknown class {name!r} under 'costs'; known classes: {sorted(known)}")
        if isinstance(cost, bool) or not isinstance(cost, (int, float)) or not math.isfinite(cost):
            raise ValueError(f"{source}: cost of {name!r} must be a number in [0, 1], got {cost!r}")
        if not 0.0 <= cost <= 1.0:
            raise ValueError(f"{source}: cost of {name!r} must lie in [0, 1] (0 free, 1 lethal), got {cost}")
    for name in no_update:
        if name not in known:
            raise ValueError(f"{source}: unknown class {name!r} under 'no_update'; known classes: {sorted(known)}")
    both = sorted(set(costs) & set(no_update))
    if both:
        raise ValueError(f"{source}: classes {both} have a cost and are also listed under no_update; choose one")
    missing = sorted(known - set(costs) - set(no_update))
    if missing:
        raise ValueError(f"{source}: classes {missing} have neither a cost nor a no_update entry")
    must_skip = sorted(onto.by_raw_id(i).name for i in onto.NO_UPDATE_RAW_IDS)
    costed = [n for n in must_skip if n in costs]
    if costed:
        raise ValueError(f"{source}: {costed} carry no information about the ground and must be under no_update")


def load_semantic_costs(path: str | Path | None = None, ontology: ModuleType | None = None) -> SemanticCostTable:
    """Load and validate a cost table YAML (default: the shipped ``config/semantic_costs.yaml``).

    Raises ``FileNotFoundError`` for a missing file and ``ValueError`` naming the file and the problem
    for malformed YAML, a cost outside [0, 1], an unknown class name or a class left out.
    """
    path = Path(path) if path is not None else DEFAULT_COST_TABLE_PATH
    if not path.is_file():
        raise FileNotFoundError(f"semantic cost table not found: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ValueError(f"{path}: not valid YAML ({error})") from None
    if not isinstance(data, dict) or not isinstance(data.get("costs"), dict):
        raise ValueError(f"{path}: expected a mapping with a 'costs' mapping (class name -> cost in [0, 1])")
    no_update = data.get("no_update", [])
    if not isinstance(no_update, list) or not all(isinstance(n, str) for n in no_update):
        raise ValueError(f"{path}: 'no_update' must be a list of class names, got {no_update!r}")
    unexpected = sorted(set(data) - {"costs", "no_update"})
    if unexpected:
        raise ValueError(f"{path}: unexpected keys {unexpected}; expected 'costs' and 'no_update'")
    return SemanticCostTable(
        costs=dict(data["costs"]),
        no_update=frozenset(no_update),
        ontology=ontology or default_ontology,
        source=str(path),
    )


def default_cost_table() -> SemanticCostTable:
    """The shipped cost table (seed values: grass 0.1, puddle 0.5, bush 0.8, rubble/tree/fence 1.0)."""
    return load_semantic_costs(DEFAULT_COST_TABLE_PATH)
