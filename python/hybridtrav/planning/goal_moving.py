"""A goal whose footprint is blocked at every heading is moved to a drivable pose near it.

The lattice planner reaches a goal when the robot stands within ``goal_tolerance`` (0.3 m) of it at a
pose its footprint fits; where every such pose holds a lethal cell it answers ``goal_blocked``. A
goal is a place for the robot, and the robot covers its footprint: so before giving up,
``plan_on_grid`` plans once more to any pose within ``goal_relocation`` of the goal (default: the
footprint's circumscribed radius, half its diagonal, 1.03 m for the Warthog: a pose whose footprint
can still cover the goal point). When that succeeds the outcome is a success that says how far the
goal moved (``PlanOutcome.goal_moved_m``, the message); otherwise the first answer stands.

Why: in the multi-world evaluation two of 28 goals (worlds 179 and 191, chosen on the truth) were
``goal_blocked`` by a few false-lethal map cells beside them (projected labels of a tree; a bush's
body read as a step) while a drivable pose lay 0.3-1 m away.
"""

from __future__ import annotations

import math
from typing import Optional

__all__ = ["relocation_radius", "move_blocked_goal"]


def relocation_radius(config) -> float:
    """``config.goal_relocation``, or the footprint's circumscribed radius where it is None."""
    if config.goal_relocation is not None:
        return float(config.goal_relocation)
    return 0.5 * math.hypot(config.footprint_length, config.footprint_width)


def move_blocked_goal(outcome, grid, layer: str, start, goal, config, goal_yaw: Optional[float]):
    """For a ``goal_blocked`` ``outcome`` (what ``plan_on_grid`` calls it with): the plan to the nearest
    reachable pose within the relocation radius, as a success with ``goal_moved_m``; ``outcome``
    unchanged when there is none (or the radius is not beyond ``goal_tolerance``)."""
    from hybridtrav.planning.planner import lattice_planner, outcome_of

    radius = relocation_radius(config)
    if radius <= config.goal_tolerance:
        return outcome
    wider = config.model_copy(update={"goal_tolerance": radius})
    result = lattice_planner(wider).plan(grid, layer, tuple(start), tuple(goal), goal_yaw=goal_yaw)
    if result.status != "success":
        return outcome
    moved = float(math.dist(result.poses[-1][:2], goal))
    message = (f"goal moved {moved:.2f} m: every pose within {config.goal_tolerance:g} m of it is blocked "
               f"({outcome.block_reason}); planned to the nearest reachable pose within {radius:.2f} m")
    return outcome_of(result, grid, message=message, expansions=outcome.expansions + int(result.expansions),
                      goal_moved_m=moved)
