#pragma once
// Private to the lattice planner: the precomputed lattice and the A* over it.
#include <cstdint>
#include <vector>

#include "hybridtrav/footprint_cost.hpp"
#include "hybridtrav/grid_heuristic.hpp"
#include "hybridtrav/motion_primitives.hpp"
#include "hybridtrav/planning_cost_grid.hpp"

namespace hybridtrav {

struct LatticeSweeps {
    LatticeSweeps(const LatticePlannerSettings& settings, double resolution);
    MotionPrimitiveSet primitives;
    std::vector<std::vector<FootprintSweep>> sweeps;  ///< per heading, per primitive
    std::vector<FootprintSweep> state_sweeps;         ///< per heading: the footprint at the state itself
    int reach = 0;                                    ///< largest cell offset of any sweep
    int footprint_cells = 0;                          ///< most cells under the footprint at any pose
};

namespace detail {

struct SearchProblem {
    const PlanningCostGrid* grid = nullptr;
    const LatticeSweeps* lattice = nullptr;
    const LatticePlannerSettings* settings = nullptr;
    const GridHeuristic* grid_heuristic = nullptr;  ///< optional
    int start_row = 0, start_col = 0, start_heading = 0;
    std::vector<std::uint8_t> goal_cells;     ///< rows x cols, 1 = in the goal region
    std::vector<std::uint8_t> goal_headings;  ///< per heading, 1 = allowed at the goal
    double goal_row = 0, goal_col = 0;        ///< the goal in (fractional) cell units
    double goal_reach = 0;                    ///< cells: every goal-region cell centre lies this close
    double resolution = 1;
};

struct Step {
    int row, col, heading;  ///< the state the primitive starts from
    int primitive;          ///< index into lattice->primitives.from(heading)
};

struct SearchOutcome {
    enum class Kind { found, exhausted, budget } kind = Kind::exhausted;
    std::vector<Step> steps;  ///< start to goal
    double cost = 0;
    int expansions = 0;
};

SearchOutcome search_lattice(const SearchProblem& problem);

}  // namespace detail
}  // namespace hybridtrav
