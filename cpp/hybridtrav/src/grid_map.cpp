#include "hybridtrav/grid_map.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace hybridtrav {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

int wrap(int value, int size) {
    const int wrapped = value % size;
    return wrapped < 0 ? wrapped + size : wrapped;
}

[[noreturn]] void throw_missing_layer(const std::string& name, const std::vector<std::string>& known) {
    std::string message = "GridMap has no layer '" + name + "'; layers are [";
    for (std::size_t i = 0; i < known.size(); ++i) {
        message += (i ? ", '" : "'") + known[i] + "'";
    }
    throw std::out_of_range(message + "]");
}

}  // namespace

GridMap::GridMap(const Eigen::Vector2d& length, double resolution, const Eigen::Vector2d& center)
    : geometry_(make_geometry(length, resolution, center)) {}

void GridMap::add_layer(const std::string& name, float fill) {
    add_layer_for_overwrite(name);
    find_layer(name).setConstant(fill);
}

float* GridMap::add_layer_for_overwrite(const std::string& name) {
    if (name.empty()) {
        throw std::invalid_argument("GridMap layer name must not be empty");
    }
    if (has_layer(name)) {
        throw std::invalid_argument("GridMap already has a layer '" + name + "'");
    }
    // (Eigen leaves a matrix sized by its constructor uninitialised)
    LayerMatrix& added = layers_.emplace(name, LayerMatrix(geometry_.rows, geometry_.cols)).first->second;
    layer_order_.push_back(name);
    return added.data();
}

void GridMap::remove_layer(const std::string& name) {
    find_layer(name);  // throws with the list of layers
    layers_.erase(name);
    layer_order_.erase(std::find(layer_order_.begin(), layer_order_.end(), name));
}

LayerMatrix& GridMap::find_layer(const std::string& name) {
    auto it = layers_.find(name);
    if (it == layers_.end()) {
        throw_missing_layer(name, layer_order_);
    }
    return it->second;
}

const LayerMatrix& GridMap::find_layer(const std::string& name) const {
    auto it = layers_.find(name);
    if (it == layers_.end()) {
        throw_missing_layer(name, layer_order_);
    }
    return it->second;
}

LayerMatrix& GridMap::layer(const std::string& name) {
    LayerMatrix& matrix = find_layer(name);
    normalize();
    return matrix;
}

const LayerMatrix& GridMap::layer(const std::string& name) const {
    const LayerMatrix& matrix = find_layer(name);
    if (!is_normalized()) {
        throw std::logic_error("GridMap::layer() const needs a normalized map; call normalize() after move_to()");
    }
    return matrix;
}

std::size_t GridMap::storage_offset(const CellIndex& index) const {
    assert(geometry_.contains(index));
    int row = index.row + start_.row;
    int col = index.col + start_.col;
    row -= row >= geometry_.rows ? geometry_.rows : 0;
    col -= col >= geometry_.cols ? geometry_.cols : 0;
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(geometry_.cols) + static_cast<std::size_t>(col);
}

float GridMap::at(const std::string& name, const CellIndex& index) const {
    return find_layer(name).data()[storage_offset(index)];
}

void GridMap::set(const std::string& name, const CellIndex& index, float value) {
    find_layer(name).data()[storage_offset(index)] = value;
}

float* GridMap::raw_data(const std::string& name) { return find_layer(name).data(); }

const float* GridMap::raw_data(const std::string& name) const { return find_layer(name).data(); }

CellIndex GridMap::move_to(const Eigen::Vector2d& position) {
    if (!position.allFinite()) {
        throw std::invalid_argument("GridMap::move_to needs a finite position");
    }
    const GridGeometry target = make_geometry(geometry_.length(), geometry_.resolution, position);
    const std::int64_t shift_x = target.origin.x - geometry_.origin.x;
    const std::int64_t shift_y = target.origin.y - geometry_.origin.y;
    const CellIndex shift{static_cast<int>(std::clamp<std::int64_t>(shift_y, -geometry_.rows, geometry_.rows)),
                          static_cast<int>(std::clamp<std::int64_t>(shift_x, -geometry_.cols, geometry_.cols))};
    geometry_.origin = target.origin;
    if (shift.row == 0 && shift.col == 0) {
        return shift;
    }
    if (std::abs(shift.row) >= geometry_.rows || std::abs(shift.col) >= geometry_.cols) {
        clear_all();
        start_ = CellIndex{};
        return shift;
    }
    // Logical cell (r, c) of the moved map is the old logical cell (r + shift.row, c + shift.col).
    start_.row = wrap(start_.row + shift.row, geometry_.rows);
    start_.col = wrap(start_.col + shift.col, geometry_.cols);
    if (shift.row > 0) clear_rows(geometry_.rows - shift.row, shift.row);
    if (shift.row < 0) clear_rows(0, -shift.row);
    if (shift.col > 0) clear_cols(geometry_.cols - shift.col, shift.col);
    if (shift.col < 0) clear_cols(0, -shift.col);
    return shift;
}

void GridMap::clear_rows(int first_logical_row, int count) {
    for (auto& entry : layers_) {
        for (int r = first_logical_row; r < first_logical_row + count; ++r) {
            entry.second.row(wrap(r + start_.row, geometry_.rows)).setConstant(kUnknown);
        }
    }
}

void GridMap::clear_cols(int first_logical_col, int count) {
    for (auto& entry : layers_) {
        for (int c = first_logical_col; c < first_logical_col + count; ++c) {
            entry.second.col(wrap(c + start_.col, geometry_.cols)).setConstant(kUnknown);
        }
    }
}

void GridMap::normalize() {
    if (is_normalized()) {
        return;
    }
    const auto rows = static_cast<std::ptrdiff_t>(geometry_.rows);
    const auto cols = static_cast<std::ptrdiff_t>(geometry_.cols);
    for (auto& entry : layers_) {
        float* data = entry.second.data();
        // Rotate whole rows, then each row's columns: both in place, linear time.
        std::rotate(data, data + start_.row * cols, data + rows * cols);
        if (start_.col != 0) {
            for (std::ptrdiff_t r = 0; r < rows; ++r) {
                std::rotate(data + r * cols, data + r * cols + start_.col, data + (r + 1) * cols);
            }
        }
    }
    start_ = CellIndex{};
}

void GridMap::fill(const std::string& name, float value) { find_layer(name).setConstant(value); }

void GridMap::clear_all() {
    for (auto& entry : layers_) {
        entry.second.setConstant(kUnknown);
    }
}

}  // namespace hybridtrav
