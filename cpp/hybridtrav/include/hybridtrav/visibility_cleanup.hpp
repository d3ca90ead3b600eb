#pragma once
// Visibility clean-up: a ray that passes below a stored surface proves that surface is gone.
//
// The map is 2.5-D: a cell's elevation h claims "solid up to h". A ray from the sensor to a
// measured point that crosses the cell at a height below h - sigma_factor * sigma - height_margin
// therefore contradicts it, and the cell is cleared (set to unknown) so that the next measurement
// re-initialises it. Cells that received a surface in the current scan at or above the stored
// height (within the gate) are exempt: that is how overhangs seen in this scan survive. The last
// `end_margin_cells` of each ray are not checked (range noise along the beam).
//
// Cost: rays are subsampled (one per `ray_stride` points) and each is first walked on a coarse
// grid of block_cells x block_cells blocks holding the block's highest elevation; only the blocks
// where the ray dips below that height are walked cell by cell, and the part of a ray above the
// map's highest surface is not walked at all. On open ground most of a ray's length lies above the
// terrain, so the fine walk is a few cells near its end.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "hybridtrav/mapper_config.hpp"
#include "hybridtrav/scan_accumulator.hpp"

namespace hybridtrav {

/// The map and scan buffers the clean-up reads and writes (all indexed by buffer offset).
struct CleanupTarget {
    int rows = 0, cols = 0;
    const std::uint32_t* row_offset = nullptr;  ///< see ScanFrame
    const std::uint32_t* col_index = nullptr;
    float* elevation = nullptr;
    float* variance = nullptr;
    std::vector<float*> other_layers;  ///< cleared together with elevation and variance
    const ScanCell* scan = nullptr;
    std::uint32_t stamp = 0;
    float gate2 = 6.25f;
};

class VisibilityCleanup {
public:
    explicit VisibilityCleanup(const CleanupConfig& config) : config_(config) {}

    /// Cast the rays from `sensor` ((x, y) in cells from the map corner, z in m) to each of `ends`
    /// (same units) and clear the contradicted cells. Returns the number of cells cleared.
    std::size_t run(const CleanupTarget& target, const Eigen::Vector3f& sensor, const std::vector<Eigen::Vector3f>& ends);

    /// Fine cells visited by the last run (for the benchmark's note).
    std::size_t cells_visited() const { return cells_visited_; }

private:
    void build_block_maxima(const CleanupTarget& target);
    std::size_t cast(const CleanupTarget& target, const Eigen::Vector3f& sensor, const Eigen::Vector3f& end);

    CleanupConfig config_;
    int block_rows_ = 0, block_cols_ = 0;
    std::vector<float> block_max_;  ///< highest known elevation per block (-inf when none)
    float map_max_ = 0.0f;          ///< highest known elevation of the map
    std::size_t cells_visited_ = 0;
};

}  // namespace hybridtrav
