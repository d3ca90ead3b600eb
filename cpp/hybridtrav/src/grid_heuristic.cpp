#include "hybridtrav/grid_heuristic.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <utility>

#include "hybridtrav/sliding_extrema.hpp"
#include "hybridtrav/summed_area.hpp"

namespace hybridtrav {
namespace {

constexpr double kOctileToEuclid = 1.0823922002923940;  // sqrt(4 - 2 sqrt(2)): worst octile / Euclid ratio

// Half side (cells) of the square B of cells whose centres lie within width/2 - res/sqrt(2) of a
// cell centre: they lie under every footprint pose centred within res/sqrt(2) of it (inside its
// inscribed disc). -1 when there is no such square.
int sure_square_half(const LatticePlannerSettings& s, double resolution) {
    const double radius = 0.5 * s.footprint_width - resolution * M_SQRT1_2;
    return static_cast<int>(std::floor(radius / (resolution * M_SQRT2) - 1e-9));
}

// Cells no valid lattice path can pass (see the header): closer than width/2 - res/sqrt(2) to a
// lethal cell centre or to the map edge, or with so many unknown cells in their square B that
// every footprint pose around them exceeds max_unknown_fraction (B's unknown count over the most
// cells a footprint has).
std::vector<std::uint8_t> blocked_cells(const PlanningCostGrid& grid, double resolution,
                                        const LatticePlannerSettings& s, int footprint_cells) {
    const int rows = grid.rows(), cols = grid.cols();
    // One cell of off-map border around the map, so that the edge counts as lethal.
    cv::Mat free_cells(rows + 2, cols + 2, CV_8U, cv::Scalar(0));
    const float lethal = static_cast<float>(s.lethal_cost);
    for (int r = 0; r < rows; ++r) {
        auto* out = free_cells.ptr<std::uint8_t>(r + 1) + 1;
        for (int c = 0; c < cols; ++c) {
            const float v = grid.at(r, c);
            const bool is_lethal = v >= lethal || (std::isnan(v) && s.unknown_policy == UnknownPolicy::lethal);
            out[c] = is_lethal ? 0 : 1;
        }
    }
    cv::Mat distance;
    cv::distanceTransform(free_cells, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    const double clearance = (0.5 * s.footprint_width - resolution * M_SQRT1_2) / resolution - 1e-6;
    std::vector<std::uint8_t> blocked(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0);
    for (int r = 0; r < rows; ++r) {
        const float* d = distance.ptr<float>(r + 1) + 1;
        for (int c = 0; c < cols; ++c) {
            blocked[static_cast<std::size_t>(r) * cols + c] = d[c] == 0.0f || d[c] < clearance ? 1 : 0;
        }
    }
    const int half = sure_square_half(s, resolution);
    if (half < 0 || footprint_cells <= 0 || s.unknown_policy == UnknownPolicy::lethal) return blocked;
    SummedAreaTable<int> unknown;
    unknown.build(rows, cols, [&](int r, int c) { return std::isnan(grid.at(r, c)) ? 1 : 0; });
    const double limit = s.max_unknown_fraction * footprint_cells;
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (unknown.centered_sum(r, c, half) > limit) blocked[static_cast<std::size_t>(r) * cols + c] = 1;
        }
    }
    return blocked;
}

// Per cell k, a lower bound on the mean cost under any footprint pose centred within res/sqrt(2)
// of it. Every cell of such a footprint costs at least m = the minimum within its circumradius
// (+ res/sqrt(2)), and the footprint contains the square B of cells whose centres lie within
// width/2 - res/sqrt(2) of k (inside its inscribed disc). With N >= the footprint's cell count:
//   mean >= (sum_B + (N - |B|) m) / N = m + (sum_B - |B| m) / N.
// Under the "ignore" policy the mean is over known cells only and N is unknown: m alone is used.
LayerMatrix cost_lower_bound(const PlanningCostGrid& grid, double resolution, const LatticePlannerSettings& s,
                             int footprint_cells) {
    const int rows = grid.rows(), cols = grid.cols();
    LayerMatrix cost(rows, cols);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const float v = grid.at(r, c);
            cost(r, c) = std::isnan(v) && s.unknown_policy == UnknownPolicy::fixed_cost
                             ? static_cast<float>(s.unknown_cost) : v;
        }
    }
    const double slack = resolution * M_SQRT1_2;
    const double reach = 0.5 * std::hypot(s.footprint_length, s.footprint_width) + slack;
    LayerMatrix lower(rows, cols);
    sliding_min(cost, static_cast<int>(std::ceil(reach / resolution)), lower);
    lower = lower.unaryExpr([](float v) { return std::isnan(v) ? 0.0f : v; });
    const int half = sure_square_half(s, resolution);
    if (s.unknown_policy == UnknownPolicy::ignore || half < 0 || footprint_cells <= 0) return lower;
    SummedAreaTable<double> sums, counts;
    sums.build(rows, cols, [&](int r, int c) { return std::isnan(cost(r, c)) ? 0.0 : double(cost(r, c)); });
    counts.build(rows, cols, [&](int r, int c) { return std::isnan(cost(r, c)) ? 0.0 : 1.0; });
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const double m = lower(r, c);
            const double excess = sums.centered_sum(r, c, half) - counts.centered_sum(r, c, half) * m;
            lower(r, c) = static_cast<float>(m + std::max(0.0, excess) / footprint_cells);
        }
    }
    return lower;
}

}  // namespace

GridHeuristic::GridHeuristic(const PlanningCostGrid& grid, double resolution, const std::vector<CellIndex>& goal_cells,
                             const CellIndex& start, const LatticePlannerSettings& settings, int footprint_cells,
                             double stop_factor)
    : cols_(grid.cols()),
      distance_(static_cast<std::size_t>(grid.rows()) * static_cast<std::size_t>(grid.cols()), kUnreached) {
    const int rows = grid.rows(), cols = grid.cols();
    const std::vector<std::uint8_t> blocked = blocked_cells(grid, resolution, settings, footprint_cells);
    const LayerMatrix lower = settings.cost_weight > 0 ? cost_lower_bound(grid, resolution, settings, footprint_cells)
                                                       : LayerMatrix::Zero(rows, cols);
    // Dial's bucket queue: every edge costs at least `step`, so with buckets `step` wide a cell's
    // distance is final once its bucket comes up (relaxations only reach later buckets).
    const float step = static_cast<float>(resolution / kOctileToEuclid);
    const float diagonal = step * static_cast<float>(M_SQRT2);
    const float weight = static_cast<float>(settings.cost_weight);
    std::vector<std::vector<std::int32_t>> buckets(1);
    std::vector<std::uint8_t> done(distance_.size(), 0);
    for (const CellIndex& g : goal_cells) {
        const auto i = static_cast<std::size_t>(g.row) * cols + g.col;
        if (blocked[i] || distance_[i] == 0.0f) continue;
        distance_[i] = 0.0f;
        buckets[0].push_back(static_cast<std::int32_t>(i));
    }
    const auto start_index = static_cast<std::size_t>(start.row) * cols + start.col;
    std::size_t stop_bucket = std::numeric_limits<std::size_t>::max();
    std::size_t current = 0;
    for (; current < buckets.size() && current <= stop_bucket; ++current) {
        for (std::size_t k = 0; k < buckets[current].size(); ++k) {
            const std::int32_t index = buckets[current][k];
            const auto cell = static_cast<std::size_t>(index);
            if (done[cell]) continue;
            done[cell] = 1;
            const float d = distance_[cell];
            if (cell == start_index) {
                start_reachable_ = true;
                stop_bucket = static_cast<std::size_t>(stop_factor * d / step) + 1;
            }
            const int r = index / cols, c = index % cols;
            const float here = lower(r, c);
            for (int dr = -1; dr <= 1; ++dr) {
                for (int dc = -1; dc <= 1; ++dc) {
                    const int nr = r + dr, nc = c + dc;
                    if ((dr == 0 && dc == 0) || nr < 0 || nr >= rows || nc < 0 || nc >= cols) continue;
                    const auto n = static_cast<std::size_t>(nr) * cols + nc;
                    if (blocked[n] || done[n]) continue;
                    const float length = dr != 0 && dc != 0 ? diagonal : step;
                    const float candidate = d + length * (1.0f + weight * std::min(here, lower(nr, nc)));
                    if (candidate < distance_[n]) {
                        distance_[n] = candidate;
                        const std::size_t b = std::max(current + 1, static_cast<std::size_t>(candidate / step));
                        if (b >= buckets.size()) buckets.resize(b + 1);
                        buckets[b].push_back(static_cast<std::int32_t>(n));
                    }
                }
            }
        }
        std::vector<std::int32_t>().swap(buckets[current]);
    }
    // Every cell not yet final is at least `current` buckets away.
    settled_ = static_cast<float>(current) * step;
    exhausted_ = current >= buckets.size();
    if (exhausted_) settled_ = kUnreached;
}

}  // namespace hybridtrav
