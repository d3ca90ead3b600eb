#include "hybridtrav/grid_math.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace hybridtrav {
namespace {

// Lattice indices stay far below 2^53 so that index * resolution is exact to one rounding.
constexpr double kMaxLatticeIndex = 1e12;

int cells_for_length(double length, double resolution, const char* axis) {
    const double cells = length / resolution;
    const double rounded = std::round(cells);
    if (!std::isfinite(length) || length <= 0.0 || rounded < 1.0 || std::abs(cells - rounded) > 1e-6 ||
        rounded > 1e8) {
        std::ostringstream message;
        message << "GridMap length along " << axis << " must be a positive multiple of the resolution "
                << resolution << " m, got " << length << " m";
        throw std::invalid_argument(message.str());
    }
    return static_cast<int>(rounded);
}

}  // namespace

Eigen::Vector2d GridGeometry::center() const {
    // Computed from integers (twice the index) so that the result is as exact as one product.
    const double cx = (2.0 * static_cast<double>(origin.x) + (cols - 1)) * 0.5 * resolution;
    const double cy = (2.0 * static_cast<double>(origin.y) + (rows - 1)) * 0.5 * resolution;
    return {cx, cy};
}

double lattice_units(double position, double resolution) {
    // Snap to the nearest half cell when within 1e-9 cells of it, so that decimal positions that
    // are meant to lie on a boundary (0.25 m at 0.1 m, 10 km at 0.05 m) do so whatever the binary
    // rounding of the division; ties then always go to the upper cell.
    const double units = position / resolution;
    const double half_cells = std::round(2.0 * units) * 0.5;
    return std::abs(units - half_cells) < 1e-9 ? half_cells : units;
}

std::int64_t lattice_index_of(double position, double resolution) {
    return static_cast<std::int64_t>(std::floor(lattice_units(position, resolution) + 0.5));
}

std::int64_t lattice_origin_for_center(double position, int cells, double resolution) {
    // The first cell's centre sits (cells - 1) / 2 cells below the centre; ties go up.
    return static_cast<std::int64_t>(std::floor(lattice_units(position, resolution) - 0.5 * (cells - 1) + 0.5));
}

GridGeometry make_geometry(const Eigen::Vector2d& length, double resolution, const Eigen::Vector2d& center) {
    if (!std::isfinite(resolution) || resolution <= 0.0) {
        std::ostringstream message;
        message << "GridMap resolution must be a positive finite number of metres, got " << resolution;
        throw std::invalid_argument(message.str());
    }
    if (!center.allFinite() || (center.array().abs() / resolution).maxCoeff() > kMaxLatticeIndex) {
        std::ostringstream message;
        message << "GridMap center must be finite and within " << kMaxLatticeIndex * resolution
                << " m of the origin, got (" << center.x() << ", " << center.y() << ")";
        throw std::invalid_argument(message.str());
    }
    GridGeometry geometry;
    geometry.resolution = resolution;
    geometry.cols = cells_for_length(length.x(), resolution, "x");
    geometry.rows = cells_for_length(length.y(), resolution, "y");
    geometry.origin.x = lattice_origin_for_center(center.x(), geometry.cols, resolution);
    geometry.origin.y = lattice_origin_for_center(center.y(), geometry.rows, resolution);
    return geometry;
}

Eigen::Vector2d position_of(const GridGeometry& geometry, const CellIndex& index) {
    return {static_cast<double>(geometry.origin.x + index.col) * geometry.resolution,
            static_cast<double>(geometry.origin.y + index.row) * geometry.resolution};
}

std::optional<CellIndex> index_of(const GridGeometry& geometry, const Eigen::Vector2d& position) {
    if (!position.allFinite()) {
        return std::nullopt;
    }
    // Range-check in floating point first: a huge coordinate must not overflow the integer cast.
    const double col = std::floor(lattice_units(position.x(), geometry.resolution) + 0.5) -
                       static_cast<double>(geometry.origin.x);
    const double row = std::floor(lattice_units(position.y(), geometry.resolution) + 0.5) -
                       static_cast<double>(geometry.origin.y);
    if (col < 0.0 || col >= geometry.cols || row < 0.0 || row >= geometry.rows) {
        return std::nullopt;
    }
    return CellIndex{static_cast<int>(row), static_cast<int>(col)};
}

}  // namespace hybridtrav
