#pragma once
// The oriented footprint along a motion, precomputed once as cell offsets, and its cost on a grid.
//
// The lattice is regular, so the cells under the footprint at a pose (start cell centre + d, yaw)
// are the cells under it at (d, yaw) around the origin, shifted by the start cell: they are found
// once per primitive with the exact rectangle test of footprint.hpp (cell centres inside the
// rotated rectangle) and reused at every expansion. Costing follows footprint_check.hpp per pose:
// lethal if a cell is >= lethal_cost (or off the map), by the unknown policy, or when the unknown
// share exceeds max_unknown_fraction; otherwise the mean cost of the cells under it.
//
// For speed the sweep also keeps the union of all the poses' cells with a weight per cell
// (sum over the poses containing it of 1 / cells of that pose): on fully known terrain, the sum
// over poses of their mean costs is then one pass over the union. Poses with unknown cells are
// costed one by one (the unknown fraction is per pose).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hybridtrav/lattice_planner_settings.hpp"
#include "hybridtrav/planning_cost_grid.hpp"

namespace hybridtrav {

/// Why a pose may not be driven (none: it may).
enum class BlockReason { none, lethal_cell, off_map, unknown_cell, unknown_fraction };

/// "none", "lethal_cell", "off_map", "unknown_cell", "unknown_fraction".
const char* block_reason_name(BlockReason reason);

struct CellOffset {
    std::int16_t drow = 0;
    std::int16_t dcol = 0;
};

struct FootprintSweep {
    std::vector<CellOffset> union_cells;
    std::vector<float> union_weights;
    std::vector<CellOffset> pose_cells;        ///< all poses' cells, pose after pose
    std::vector<std::uint32_t> pose_begin;     ///< pose i owns pose_cells[pose_begin[i], pose_begin[i + 1])
    int reach = 0;                             ///< largest |drow| or |dcol|
    int poses() const { return static_cast<int>(pose_begin.size()) - 1; }
};

/// The sweep of a `length` x `width` rectangle over `poses` (x, y, yaw relative to a cell centre)
/// on a lattice of `resolution`. Throws std::invalid_argument for an empty pose list, bad sizes,
/// or offsets beyond the int16 range.
FootprintSweep sweep_footprint(const std::vector<Eigen::Vector3d>& poses, double length, double width,
                               double resolution);

struct SweepCost {
    BlockReason blocked = BlockReason::none;
    double mean_cost_sum = 0;  ///< sum over the poses of their mean cost (valid when not blocked)
};

/// Cost of `sweep` started at cell (row, col) of `grid`; the cell must lie inside the map and the
/// grid's margin must be at least sweep.reach.
SweepCost cost_of_sweep(const PlanningCostGrid& grid, int row, int col, const FootprintSweep& sweep,
                        const LatticePlannerSettings& settings);

}  // namespace hybridtrav
