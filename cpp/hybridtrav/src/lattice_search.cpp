// A* over the state lattice (see lattice_planner.hpp for the heuristic and its admissibility).
#include "lattice_search.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "search_state_table.hpp"

namespace hybridtrav {

LatticeSweeps::LatticeSweeps(const LatticePlannerSettings& s, double resolution) : primitives(s, resolution) {
    const double l = s.footprint_length, w = s.footprint_width;
    for (int h = 0; h < primitives.headings(); ++h) {
        std::vector<FootprintSweep> per_heading;
        for (const MotionPrimitive& p : primitives.from(h)) {
            per_heading.push_back(sweep_footprint(p.samples, l, w, resolution));
            const FootprintSweep& sweep = per_heading.back();
            reach = std::max(reach, sweep.reach);
            for (int i = 0; i < sweep.poses(); ++i) {
                footprint_cells = std::max(footprint_cells, static_cast<int>(sweep.pose_begin[i + 1] - sweep.pose_begin[i]));
            }
        }
        sweeps.push_back(std::move(per_heading));
        state_sweeps.push_back(sweep_footprint({Eigen::Vector3d(0, 0, primitives.yaw(h))}, l, w, resolution));
        reach = std::max(reach, state_sweeps.back().reach);
    }
}

namespace detail {
namespace {

struct OpenEntry {
    double f, g;
    std::uint32_t key;
    // Smallest f first; among equal f the deepest (largest g), which reaches the goal sooner.
    bool operator<(const OpenEntry& other) const { return f > other.f || (f == other.f && g < other.g); }
};

}  // namespace

SearchOutcome search_lattice(const SearchProblem& problem) {
    const PlanningCostGrid& grid = *problem.grid;
    const LatticeSweeps& lattice = *problem.lattice;
    const LatticePlannerSettings& s = *problem.settings;
    const std::uint32_t headings = static_cast<std::uint32_t>(lattice.primitives.headings());
    const std::uint32_t cols = static_cast<std::uint32_t>(grid.cols());
    auto key_of = [&](int row, int col, int heading) {
        return (static_cast<std::uint32_t>(row) * cols + static_cast<std::uint32_t>(col)) * headings +
               static_cast<std::uint32_t>(heading);
    };
    // Heuristic in metres of cost; the Euclidean part counts from the edge of the goal region.
    auto admissible = [&](int row, int col) {
        const double dr = row - problem.goal_row, dc = col - problem.goal_col;
        const double euclid = std::max(0.0, std::sqrt(dr * dr + dc * dc) - problem.goal_reach) * problem.resolution;
        if (!problem.grid_heuristic) return euclid;
        return std::max(euclid, static_cast<double>(problem.grid_heuristic->at(row, col)));
    };
    auto heuristic = [&](int row, int col) { return s.heuristic_weight * admissible(row, col); };

    SearchOutcome outcome;
    SearchStateTable table;
    std::priority_queue<OpenEntry> open;
    const std::uint32_t start_key = key_of(problem.start_row, problem.start_col, problem.start_heading);
    table.find_or_insert(start_key)->g = 0;
    open.push({heuristic(problem.start_row, problem.start_col), 0.0, start_key});
    std::uint32_t goal_key = SearchNode::kEmpty;
    while (!open.empty()) {
        const OpenEntry top = open.top();
        open.pop();
        SearchNode* node = table.find(top.key);
        if (node->closed || top.g > node->g) continue;  // a stale entry
        const int heading = static_cast<int>(top.key % headings);
        const int row = static_cast<int>(top.key / headings / cols);
        const int col = static_cast<int>(top.key / headings % cols);
        if (problem.goal_cells[static_cast<std::size_t>(row) * cols + static_cast<std::size_t>(col)] &&
            problem.goal_headings[static_cast<std::size_t>(heading)]) {
            goal_key = top.key;
            outcome.cost = node->g;
            break;
        }
        if (outcome.expansions >= s.max_expansions) {
            outcome.kind = SearchOutcome::Kind::budget;
            return outcome;
        }
        ++outcome.expansions;
        node->closed = true;
        const double g = node->g;
        const auto& primitives = lattice.primitives.from(heading);
        const auto& sweeps = lattice.sweeps[static_cast<std::size_t>(heading)];
        for (std::size_t i = 0; i < primitives.size(); ++i) {
            const MotionPrimitive& p = primitives[i];
            const int end_row = row + p.end_drow, end_col = col + p.end_dcol;
            if (!grid.inside(end_row, end_col)) continue;
            const std::uint32_t end_key = key_of(end_row, end_col, p.end_heading);
            // Terrain cost is >= 0, so g + base_cost bounds the candidate from below: skip the
            // footprint pass when that already loses.
            if (SearchNode* seen = table.find(end_key); seen && (seen->closed || seen->g <= g + p.base_cost)) continue;
            const SweepCost cost = cost_of_sweep(grid, row, col, sweeps[i], s);
            if (cost.blocked != BlockReason::none) continue;
            const double segment = p.base_cost / static_cast<double>(p.samples.size());
            const double candidate = g + p.base_cost + s.cost_weight * segment * cost.mean_cost_sum;
            SearchNode* next = table.find_or_insert(end_key);  // may move nodes: `node` is dead from here
            if (candidate >= next->g) continue;
            const double h = heuristic(end_row, end_col);
            if (!std::isfinite(h)) continue;  // the 2-D bound proved no path from there
            next->g = candidate;
            next->parent = top.key;
            next->primitive = static_cast<std::int16_t>(i);
            open.push({candidate + h, candidate, end_key});
        }
    }
    if (goal_key == SearchNode::kEmpty) return outcome;  // exhausted
    outcome.kind = SearchOutcome::Kind::found;
    for (std::uint32_t key = goal_key; key != start_key;) {
        const SearchNode* node = table.find(key);
        const std::uint32_t parent = node->parent;
        outcome.steps.push_back({static_cast<int>(parent / headings / cols), static_cast<int>(parent / headings % cols),
                                 static_cast<int>(parent % headings), node->primitive});
        key = parent;
    }
    std::reverse(outcome.steps.begin(), outcome.steps.end());
    return outcome;
}

}  // namespace detail
}  // namespace hybridtrav
