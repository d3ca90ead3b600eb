"""Semantic traversability t_t: the RELLIS-3D ontology, the class cost table, the projector, eq. 5 fusion."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.semantics.projector": "SemanticProjector SemanticProjectorConfig",
    "hybridtrav.semantics.costs": "SemanticCostTable load_semantic_costs default_cost_table",
    "hybridtrav.semantics.fusion": "fuse_costs",
    "hybridtrav.semantics.risk": "RiskFusion load_class_prior",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
