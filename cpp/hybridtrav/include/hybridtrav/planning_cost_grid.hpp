#pragma once
// The planner's copy of one cost layer: validated, in logical order, padded so that footprint
// cells near the edge need no bounds check.
//
// A planning cost is NaN (unknown) or a number in [0, 1]; +-inf and finite values outside [0, 1]
// are refused (std::invalid_argument naming how many cells and the first of them): a cost map with
// those is broken upstream, and clipping them would hide it. The padding holds `kOffMap`, which
// is above every lethal threshold: the footprint may not leave the map.

#include <cstddef>
#include <string>
#include <vector>

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

class PlanningCostGrid {
public:
    static constexpr float kOffMap = 2.0f;

    /// Copy `layer` of `map` (whatever its circular-buffer state) with `margin` cells of padding on
    /// every side. Throws std::invalid_argument for a missing layer, bad values or a negative margin.
    PlanningCostGrid(const GridMap& map, const std::string& layer, int margin);

    int rows() const { return rows_; }
    int cols() const { return cols_; }
    int margin() const { return margin_; }
    std::ptrdiff_t stride() const { return stride_; }
    /// Flat index of a logical cell; rows and cols may reach `margin` cells beyond the map.
    std::ptrdiff_t index(int row, int col) const {
        return static_cast<std::ptrdiff_t>(row + margin_) * stride_ + (col + margin_);
    }
    float at(int row, int col) const { return data_[static_cast<std::size_t>(index(row, col))]; }
    const float* data() const { return data_.data(); }
    bool inside(int row, int col) const { return row >= 0 && row < rows_ && col >= 0 && col < cols_; }

private:
    int rows_, cols_, margin_;
    std::ptrdiff_t stride_;
    std::vector<float> data_;
};

}  // namespace hybridtrav
