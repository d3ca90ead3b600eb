#pragma once
// Settings of the state-lattice planner (lattice_planner.hpp): the robot's footprint and turning
// limits (from its preset), the primitive set, the terrain-cost trade-off, the unknown-cell policy,
// the search budget and the goal tolerance. SI units, angles in radians.
//
// Step cost (as the former disc A*): a primitive of length L checked at n poses costs
//   sum_i (L / n) * (1 + cost_weight * mean_cost_i)        (times reverse_penalty when reversing),
// where mean_cost_i is the mean cost of the cells under the oriented footprint at pose i. An
// in-place rotation by |dyaw| counts as rotation_cost * |dyaw| metres, terrain-weighted the same way.

#include "hybridtrav/footprint_check.hpp"

namespace hybridtrav {

struct LatticePlannerSettings {
    // The robot (its preset): a length x width rectangle centred on the pose, length along heading.
    double footprint_length = 1.52;  ///< m, body x
    double footprint_width = 1.38;   ///< m, body y
    double min_turning_radius = 1.0; ///< m, radius of the arcs of the turning primitives

    // The lattice.
    int yaw_bins = 16;         ///< headings; a multiple of 8 in [8, 128] (see motion_primitives.hpp)
    double step_length = 0.5;  ///< m, nominal length of the straight and turning primitives
    bool allow_reverse = false;
    double reverse_penalty = 2.0;         ///< cost multiplier of reverse primitives, >= 1
    bool allow_in_place_rotation = true;  ///< skid-steer: turn on the spot to the next heading
    double rotation_cost = 1.0;           ///< m of equivalent travel per radian turned in place, >= 0

    // Terrain cost and unknown cells (the semantics of footprint_check.hpp, except that cells beyond
    // the map edge are always lethal: the planner never puts the footprint off the map).
    double cost_weight = 10.0;  ///< >= 0
    UnknownPolicy unknown_policy = UnknownPolicy::fixed_cost;
    double unknown_cost = 0.5;          ///< fixed_cost policy, in [0, 1)
    /// A pose with a larger unknown share is lethal, in [0, 1]. 1 (the default): unseen ground is
    /// planned through at unknown_cost, as nav2's allow_unknown (docs/planning.md, "Unseen ground").
    double max_unknown_fraction = 1.0;
    double lethal_cost = 1.0;           ///< a cell with cost >= this is lethal, in (0, 1]

    // The search.
    int max_expansions = 200000;     ///< search budget (expanded states), >= 1
    double goal_tolerance_xy = 0.3;  ///< m: a state whose cell centre lies this close to the goal reaches it
    double goal_tolerance_yaw = 0.4; ///< rad, used only when a goal yaw is given, in [0, pi]
    bool grid_heuristic = true;      ///< max of Euclid and a 2-D Dijkstra (see lattice_planner.hpp)
    /// f = g + heuristic_weight * h: 1 finds the optimum (up to the lattice); w > 1 expands fewer
    /// states and returns a path costing at most w times the optimum (weighted A*).
    double heuristic_weight = 1.0;

    /// Throws std::invalid_argument naming the first bad field and its value.
    void validate() const;
};

}  // namespace hybridtrav
