"""Planning with the robot's oriented footprint on a finished cost map, and the goal ahead of the robot."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.planning.planner": "PlannerConfig PlanOutcome plan_on_grid",
    "hybridtrav.planning.goal": "goal_ahead",
    "hybridtrav.planning.heading": "robot_pose_2d forward_in_lidar",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)
