#include "hybridtrav/lattice_planner_settings.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridtrav {
namespace {

void require(bool ok, const char* field, const char* expectation, double value) {
    if (!ok) {
        throw std::invalid_argument(std::string("LatticePlannerSettings.") + field + " must be " + expectation +
                                    ", got " + std::to_string(value));
    }
}

bool finite(double v) { return std::isfinite(v); }

}  // namespace

void LatticePlannerSettings::validate() const {
    require(finite(footprint_length) && footprint_length > 0, "footprint_length", "a positive length (m)",
            footprint_length);
    require(finite(footprint_width) && footprint_width > 0, "footprint_width", "a positive width (m)",
            footprint_width);
    require(finite(min_turning_radius) && min_turning_radius > 0, "min_turning_radius", "a positive radius (m)",
            min_turning_radius);
    require(yaw_bins >= 8 && yaw_bins <= 128 && yaw_bins % 8 == 0, "yaw_bins", "a multiple of 8 in [8, 128]",
            yaw_bins);
    require(finite(step_length) && step_length > 0, "step_length", "a positive length (m)", step_length);
    require(finite(reverse_penalty) && reverse_penalty >= 1, "reverse_penalty", ">= 1", reverse_penalty);
    require(finite(rotation_cost) && rotation_cost >= 0, "rotation_cost", ">= 0 (m per rad)", rotation_cost);
    require(finite(cost_weight) && cost_weight >= 0, "cost_weight", ">= 0", cost_weight);
    require(unknown_cost >= 0 && unknown_cost < 1, "unknown_cost", "in [0, 1)", unknown_cost);
    require(max_unknown_fraction >= 0 && max_unknown_fraction <= 1, "max_unknown_fraction", "in [0, 1]",
            max_unknown_fraction);
    require(lethal_cost > 0 && lethal_cost <= 1, "lethal_cost", "in (0, 1]", lethal_cost);
    require(max_expansions >= 1, "max_expansions", ">= 1 (the search budget)", max_expansions);
    require(finite(goal_tolerance_xy) && goal_tolerance_xy >= 0, "goal_tolerance_xy", ">= 0 (m)", goal_tolerance_xy);
    require(finite(heuristic_weight) && heuristic_weight >= 1, "heuristic_weight", ">= 1", heuristic_weight);
    require(goal_tolerance_yaw >= 0 && goal_tolerance_yaw <= M_PI, "goal_tolerance_yaw", "in [0, pi] (rad)",
            goal_tolerance_yaw);
}

}  // namespace hybridtrav
