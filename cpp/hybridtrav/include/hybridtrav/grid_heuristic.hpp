#pragma once
// A 2-D lower bound on the lattice search's cost to go: Dijkstra from the goal cells over the
// cells a lattice path can pass, 8-connected.
//
// Why it is (close to) a lower bound: the footprint contains its inscribed disc (radius = half its
// width), so a pose whose centre lies closer than that to a lethal cell centre is lethal at every
// heading. A lattice path's poses lie at most one cell apart, and the cells nearest to them form an
// 8-connected chain whose cells lie at most res/sqrt(2) from a pose; a cell closer than
// width/2 - res/sqrt(2) to a lethal cell (or the map edge) can therefore be on no valid path, and
// is the only kind of cell blocked here. An 8-connected chain is at most 1.0824 times longer than
// the motion (the octile vs Euclidean worst case), so distances are divided by that. The terrain
// term uses, per cell, a bound built from the minimum cost within the footprint's circumradius
// (+ res/sqrt(2)), which is at most the mean under any footprint pose nearby, raised by the cells that surely lie under it
// (see cost_lower_bound in the source); this part is a lower bound only up to the
// discretisation (a pose's cost is not attributed to chain cells one by one), which the tests check
// by comparing with the Euclidean heuristic. Unreachable cells (no chain at all) are exact: the
// planner reports the goal enclosed without searching.
//
// The Dijkstra stops once it has settled the start and passed `stop_factor` times its value;
// unsettled cells get the last settled value, still a lower bound for them.

#include <algorithm>
#include <limits>
#include <vector>

#include "hybridtrav/grid_math.hpp"
#include "hybridtrav/lattice_planner_settings.hpp"
#include "hybridtrav/planning_cost_grid.hpp"

namespace hybridtrav {

class GridHeuristic {
public:
    /// Cost-to-go bounds on `grid` towards `goal_cells` (inside the map), from `start`;
    /// `footprint_cells` >= the number of cells under the footprint at any pose (0: unknown).
    GridHeuristic(const PlanningCostGrid& grid, double resolution, const std::vector<CellIndex>& goal_cells,
                  const CellIndex& start, const LatticePlannerSettings& settings, int footprint_cells,
                  double stop_factor = 1.5);

    /// Lower bound (m-equivalent cost) from cell (row, col) to the goal; +inf when no chain exists.
    float at(int row, int col) const {
        const float d = distance_[static_cast<std::size_t>(row) * static_cast<std::size_t>(cols_) +
                                  static_cast<std::size_t>(col)];
        return exhausted_ ? d : std::min(d, settled_);
    }
    bool start_reachable() const { return start_reachable_; }

    static constexpr float kUnreached = std::numeric_limits<float>::infinity();

private:
    int cols_;
    std::vector<float> distance_;
    float settled_ = 0;      ///< every cell with a smaller distance is final
    bool exhausted_ = false; ///< the queue ran empty: unreached cells are unreachable
    bool start_reachable_ = false;
};

}  // namespace hybridtrav
