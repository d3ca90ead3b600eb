"""Terrain-aware A* on a finished cost map, and the goal ahead of the robot."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.planning.planner": "PlannerConfig PlannedPath plan_path footprint_costs",
    "hybridtrav.planning.goal": "goal_ahead plan_on_grid footprint_predicate",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
