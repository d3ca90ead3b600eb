"""Terrain-aware A* on a finished cost map, and the goal ahead of the robot."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "PlannerConfig": "hybridtrav.planning.planner",
    "PlannedPath": "hybridtrav.planning.planner",
    "plan_path": "hybridtrav.planning.planner",
    "footprint_costs": "hybridtrav.planning.planner",
    "goal_ahead": "hybridtrav.planning.goal",
    "plan_on_grid": "hybridtrav.planning.goal",
    "footprint_predicate": "hybridtrav.planning.goal",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
