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
