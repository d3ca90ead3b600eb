#include "hybridtrav/planning_cost_grid.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hybridtrav {

PlanningCostGrid::PlanningCostGrid(const GridMap& map, const std::string& layer, int margin)
    : rows_(map.rows()), cols_(map.cols()), margin_(margin), stride_(map.cols() + 2 * margin) {
    if (!map.has_layer(layer)) throw std::invalid_argument("GridMap has no layer '" + layer + "' to plan on");
    if (margin < 0) throw std::invalid_argument("PlanningCostGrid margin must be >= 0");
    data_.assign(static_cast<std::size_t>(stride_) * static_cast<std::size_t>(rows_ + 2 * margin), kOffMap);
    // The layer's storage may be a rotated circular buffer: each logical row is one buffer row whose
    // columns start at a fixed offset and wrap once.
    const float* raw = map.raw_data(layer);
    const std::size_t first = map.storage_offset({0, 0});
    const std::size_t col_shift = first % static_cast<std::size_t>(cols_);
    std::size_t infinite = 0, out_of_range = 0;
    int bad_row = -1, bad_col = -1;
    float bad_value = 0;
    for (int row = 0; row < rows_; ++row) {
        const std::size_t buffer_row = map.storage_offset({row, 0}) / static_cast<std::size_t>(cols_);
        const float* source = raw + buffer_row * static_cast<std::size_t>(cols_);
        float* target = data_.data() + index(row, 0);
        for (int col = 0; col < cols_; ++col) {
            std::size_t c = col_shift + static_cast<std::size_t>(col);
            c -= c >= static_cast<std::size_t>(cols_) ? static_cast<std::size_t>(cols_) : 0;
            const float v = source[c];
            target[col] = v;
            if (std::isnan(v) || (v >= 0.0f && v <= 1.0f)) continue;
            (std::isinf(v) ? infinite : out_of_range) += 1;
            if (bad_row < 0) {
                bad_row = row;
                bad_col = col;
                bad_value = v;
            }
        }
    }
    if (infinite + out_of_range > 0) {
        std::ostringstream message;
        message << "cost layer '" << layer << "' has " << infinite << " infinite cell(s) and " << out_of_range
                << " cell(s) outside [0, 1] (first at row " << bad_row << ", col " << bad_col << ": " << bad_value
                << "); planning costs must lie in [0, 1], or be NaN for unknown";
        throw std::invalid_argument(message.str());
    }
}

}  // namespace hybridtrav
