#include "hybridtrav/footprint_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "hybridtrav/footprint.hpp"

namespace hybridtrav {
namespace {

CellOffset offset(std::int64_t drow, std::int64_t dcol) {
    constexpr std::int64_t limit = std::numeric_limits<std::int16_t>::max();
    if (std::abs(drow) > limit || std::abs(dcol) > limit) {
        throw std::invalid_argument("footprint sweep reaches more than 32767 cells from its start cell");
    }
    return {static_cast<std::int16_t>(drow), static_cast<std::int16_t>(dcol)};
}

// Costs of one pose's cells, with footprint_check.hpp's rules (off-map cells are lethal).
BlockReason cost_of_pose(const float* base, std::ptrdiff_t stride, const CellOffset* begin, const CellOffset* end,
                         const LatticePlannerSettings& s, double& mean) {
    const float lethal = static_cast<float>(s.lethal_cost);
    double sum = 0;
    int counted = 0, unknown = 0;
    for (const CellOffset* c = begin; c != end; ++c) {
        const float v = base[c->drow * stride + c->dcol];
        if (v >= lethal) return v == PlanningCostGrid::kOffMap ? BlockReason::off_map : BlockReason::lethal_cell;
        if (std::isnan(v)) {
            ++unknown;
            if (s.unknown_policy == UnknownPolicy::fixed_cost) {
                sum += s.unknown_cost;
                ++counted;
            }
            continue;
        }
        sum += v;
        ++counted;
    }
    const auto cells = static_cast<double>(end - begin);
    if (s.unknown_policy == UnknownPolicy::lethal && unknown > 0) return BlockReason::unknown_cell;
    if (cells == 0 || unknown / cells > s.max_unknown_fraction) return BlockReason::unknown_fraction;
    mean = counted ? sum / counted : 0.0;
    return BlockReason::none;
}

}  // namespace

const char* block_reason_name(BlockReason reason) {
    switch (reason) {
        case BlockReason::none: return "none";
        case BlockReason::lethal_cell: return "lethal_cell";
        case BlockReason::off_map: return "off_map";
        case BlockReason::unknown_cell: return "unknown_cell";
        case BlockReason::unknown_fraction: return "unknown_fraction";
    }
    return "none";
}

FootprintSweep sweep_footprint(const std::vector<Eigen::Vector3d>& poses, double length, double width,
                               double resolution) {
    if (poses.empty()) throw std::invalid_argument("sweep_footprint needs at least one pose");
    if (!(resolution > 0) || !std::isfinite(resolution)) {
        throw std::invalid_argument("sweep_footprint needs a positive resolution");
    }
    double extent = 0;
    for (const auto& p : poses) {
        if (!p.allFinite()) throw std::invalid_argument("sweep_footprint: poses must be finite");
        extent = std::max(extent, p.head<2>().cwiseAbs().maxCoeff());
    }
    // A window of the lattice around the start cell (index 0 at its centre) that holds every pose.
    const int half = static_cast<int>(std::ceil((extent + 0.5 * std::hypot(length, width)) / resolution)) + 2;
    GridGeometry window;
    window.resolution = resolution;
    window.rows = window.cols = 2 * half + 1;
    window.origin = {-half, -half};
    FootprintSweep sweep;
    std::map<std::pair<int, int>, double> weights;
    sweep.pose_begin.push_back(0);
    for (const auto& p : poses) {
        const std::vector<CellIndex> cells =
            cells_in_polygon(window, rectangle_footprint(p.head<2>(), p.z(), length, width));
        for (const CellIndex& c : cells) {
            const CellOffset o = offset(c.row - half, c.col - half);
            sweep.pose_cells.push_back(o);
            weights[{o.drow, o.dcol}] += cells.empty() ? 0.0 : 1.0 / static_cast<double>(cells.size());
            sweep.reach = std::max({sweep.reach, std::abs(static_cast<int>(o.drow)), std::abs(static_cast<int>(o.dcol))});
        }
        sweep.pose_begin.push_back(static_cast<std::uint32_t>(sweep.pose_cells.size()));
    }
    for (const auto& [cell, weight] : weights) {
        sweep.union_cells.push_back(offset(cell.first, cell.second));
        sweep.union_weights.push_back(static_cast<float>(weight));
    }
    return sweep;
}

SweepCost cost_of_sweep(const PlanningCostGrid& grid, int row, int col, const FootprintSweep& sweep,
                        const LatticePlannerSettings& settings) {
    const float* base = grid.data() + grid.index(row, col);
    const std::ptrdiff_t stride = grid.stride();
    const float lethal = static_cast<float>(settings.lethal_cost);
    SweepCost result;
    // One branch-free pass over the union (row-major: neighbouring offsets read neighbouring
    // memory): a NaN turns the sum NaN, and std::max skips NaN, so `highest` is the largest known cost.
    double sum = 0;
    float highest = 0;
    const CellOffset* cells = sweep.union_cells.data();
    const float* weights = sweep.union_weights.data();
    for (std::size_t i = 0, n = sweep.union_cells.size(); i < n; ++i) {
        const float v = base[cells[i].drow * stride + cells[i].dcol];
        sum += static_cast<double>(weights[i]) * v;
        highest = std::max(highest, v);
    }
    if (highest >= lethal) {
        result.blocked = highest == PlanningCostGrid::kOffMap ? BlockReason::off_map : BlockReason::lethal_cell;
        return result;
    }
    if (!std::isnan(sum)) {
        result.mean_cost_sum = sum;
        return result;
    }
    if (settings.unknown_policy == UnknownPolicy::lethal) {
        result.blocked = BlockReason::unknown_cell;
        return result;
    }
    for (int pose = 0; pose < sweep.poses(); ++pose) {
        double mean = 0;
        const CellOffset* cells = sweep.pose_cells.data();
        result.blocked = cost_of_pose(base, stride, cells + sweep.pose_begin[static_cast<std::size_t>(pose)],
                                      cells + sweep.pose_begin[static_cast<std::size_t>(pose) + 1], settings, mean);
        if (result.blocked != BlockReason::none) return result;
        result.mean_cost_sum += mean;
    }
    return result;
}

}  // namespace hybridtrav
