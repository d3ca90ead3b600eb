#pragma once
// A state-lattice planner over (x, y, yaw) that checks and costs the robot's oriented footprint.
//
// States are cell centres x headings (motion_primitives.hpp); A* expands them with the motion
// primitives, and every pose along a primitive (at most one cell apart) is checked with the exact
// oriented rectangle and costed by the cells under it (footprint_cost.hpp; step cost in
// lattice_planner_settings.hpp). Heuristic: the Euclidean distance to the goal region, which no
// primitive can beat (a primitive costs at least its length, and its end moves at most that far),
// so it is admissible and consistent; with `grid_heuristic` the maximum of it and a 2-D Dijkstra
// bound (grid_heuristic.hpp) that knows about walls and terrain cost, which cuts the search in
// cluttered maps and proves an enclosed goal without searching. heuristic_weight > 1 turns this
// into weighted A* (a path costing at most that factor times the optimum, far fewer expansions:
// on the benchmark maps 1.5 costs 1.5-3.5 % more and expands 10 to 2000 times fewer states).
//
// The start is snapped to its cell centre and nearest heading (the first returned pose); the goal
// is reached by a state whose cell centre lies within goal_tolerance_xy of it (its own cell always
// counts) and, when a goal yaw is given, whose heading lies within goal_tolerance_yaw of it.
// When no path is found the status says why; bad input throws std::invalid_argument.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "hybridtrav/footprint_cost.hpp"
#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/lattice_planner_settings.hpp"
#include "hybridtrav/motion_primitives.hpp"

namespace hybridtrav {

struct LatticeSweeps;  // primitives + their footprint sweeps for one resolution (internal)

enum class PlanStatus {
    success,
    start_blocked,     ///< the start pose is lethal (block_reason says why)
    goal_blocked,      ///< every allowed goal pose is lethal (block_reason: that of the goal cell)
    goal_enclosed,     ///< every state reachable from the start was searched (or none connects): no path
    budget_exhausted,  ///< max_expansions states expanded without reaching the goal
};

/// "success", "start_blocked", "goal_blocked", "goal_enclosed", "budget_exhausted".
const char* plan_status_name(PlanStatus status);

struct PlanResult {
    PlanStatus status = PlanStatus::goal_enclosed;
    BlockReason block_reason = BlockReason::none;
    std::string message;  ///< one sentence for people: what happened, and why when it failed
    /// Poses (x, y, yaw) of the path: the snapped start, then every checked pose of each primitive.
    Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> poses;
    /// Per pose: +1 driving forward, -1 reversing, 0 turning in place (0 for the start).
    Eigen::VectorXi direction;
    double length = 0;  ///< m driven
    double cost = 0;    ///< search cost (see lattice_planner_settings.hpp)
    int expansions = 0;
    bool ok() const { return status == PlanStatus::success; }
};

class LatticePlanner {
public:
    /// Throws std::invalid_argument for invalid settings.
    explicit LatticePlanner(const LatticePlannerSettings& settings);

    const LatticePlannerSettings& settings() const { return settings_; }

    /// Plan on `cost_layer` of `map` from `start` (x, y, yaw) to `goal_xy`, optionally with a goal
    /// heading. Throws std::invalid_argument for a missing layer, a non-finite start/goal, a start
    /// or goal outside the map, cost values that are infinite or outside [0, 1], or a goal yaw
    /// tolerance with no lattice heading inside it. Safe to call from several threads at once.
    PlanResult plan(const GridMap& map, const std::string& cost_layer, const Eigen::Vector3d& start,
                    const Eigen::Vector2d& goal_xy, std::optional<double> goal_yaw = std::nullopt) const;

    /// The primitives for a map of `resolution` (built on first use per resolution, then cached).
    std::shared_ptr<const MotionPrimitiveSet> primitives(double resolution) const;

private:
    std::shared_ptr<const LatticeSweeps> lattice(double resolution) const;

    LatticePlannerSettings settings_;
    mutable std::mutex cache_mutex_;
    mutable std::shared_ptr<const LatticeSweeps> cache_;
};

}  // namespace hybridtrav
