"""Class ids and semantic costs the simulator uses, read from the project's ontology and cost table."""

from __future__ import annotations

from functools import lru_cache

from hybridtrav.semantics import ontology
from hybridtrav.semantics.costs import load_semantic_costs


def raw(name: str) -> int:
    """Raw RELLIS-3D id of the class called ``name`` (``KeyError`` for an unknown name)."""
    return ontology.by_name(name).raw_id


@lru_cache(maxsize=1)
def _costs_by_raw() -> dict[int, float]:
    table = load_semantic_costs()
    return {ontology.by_name(name).raw_id: float(cost) for name, cost in table.costs.items()}


def cost_of(raw_id: int) -> float:
    """Semantic cost of a raw class id from ``semantic_costs.yaml`` (NaN for classes without a cost)."""
    return _costs_by_raw().get(int(raw_id), float("nan"))


def is_lethal_class(raw_id: int) -> bool:
    """True where the cost table gives the class cost 1.0 (lethal)."""
    return cost_of(raw_id) >= 1.0
