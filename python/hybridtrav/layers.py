"""The names of the map layers, in one place: every Python module reads and writes layers by these.

The C++ core writes the same names (see cpp/hybridtrav/src/*.cpp); a test checks that the two agree.
"""

from __future__ import annotations

# elevation mapping (mapping/)
ELEVATION = "elevation"
VARIANCE = "variance"
LOWER_BOUND = "lower_bound"
UPPER_BOUND = "upper_bound"
FUSED_ELEVATION = "fused_elevation"

# geometric traversability t_g (geometry/)
SLOPE = "slope"
ROUGHNESS = "roughness"
STEP_HEIGHT = "step_height"
GEOMETRIC_COST = "geometric_cost"
ROUGHNESS_INDEX = "roughness_index"

# semantic traversability t_t (semantics/): the layers a map carries; the projector keeps its class
# evidence (semantic_evidence, ...) on its own grid
SEMANTIC_CLASS = "semantic_class"
SEMANTIC_CONFIDENCE = "semantic_confidence"
SEMANTIC_COST = "semantic_cost"
SEMANTIC_MAP_LAYERS = (SEMANTIC_CLASS, SEMANTIC_CONFIDENCE, SEMANTIC_COST)

# the fused cost t_f (eq. 5 of the seed paper), what the planner and the outputs use
FUSED_COST = "fused_cost"

# risk-aware traversability (issue 15; docs/risk.md): geometric exceedance probabilities
# (geometry/uncertainty.py, C++ geometric_uncertainty.hpp) and the fused cost distribution
# (semantics/risk.py, C++ risk_fusion.hpp)
SLOPE_EXCEED_PROBABILITY = "slope_exceed_probability"
ROUGHNESS_EXCEED_PROBABILITY = "roughness_exceed_probability"
STEP_EXCEED_PROBABILITY = "step_exceed_probability"
GEOMETRIC_LETHAL_PROBABILITY = "geometric_lethal_probability"
GEOMETRIC_SAFE_COST = "geometric_safe_cost"
SEMANTIC_EXPECTED_COST = "semantic_expected_cost"
SEMANTIC_COST_STD = "semantic_cost_std"
TRAVERSABLE_PROBABILITY = "traversable_probability"
EXPECTED_COST = "expected_cost"
RISK_COST = "risk_cost"
GEOMETRIC_UNCERTAINTY_LAYERS = (SLOPE_EXCEED_PROBABILITY, ROUGHNESS_EXCEED_PROBABILITY, STEP_EXCEED_PROBABILITY,
                                GEOMETRIC_LETHAL_PROBABILITY, GEOMETRIC_SAFE_COST)
RISK_LAYERS = (TRAVERSABLE_PROBABILITY, EXPECTED_COST, RISK_COST, SEMANTIC_EXPECTED_COST, SEMANTIC_COST_STD)
# the projector's decayed per-class counts (Dirichlet pseudo-counts), one layer per raw id with a cost
SEMANTIC_COUNT_PREFIX = "semantic_count_"


def semantic_count_layer(raw_id: int) -> str:
    """The count layer of raw class ``raw_id`` (``semantic_count_<id>``)."""
    return f"{SEMANTIC_COUNT_PREFIX}{int(raw_id)}"
