"""Semantic traversability t_t: the RELLIS-3D ontology, the class cost table, the projector, eq. 5 fusion."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "SemanticProjector": "hybridtrav.semantics.projector",
    "SemanticProjectorConfig": "hybridtrav.semantics.projector",
    "SemanticCostTable": "hybridtrav.semantics.costs",
    "load_semantic_costs": "hybridtrav.semantics.costs",
    "default_cost_table": "hybridtrav.semantics.costs",
    "fuse_costs": "hybridtrav.semantics.fusion",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
