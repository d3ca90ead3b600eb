#pragma once
// Geometry of a grid on a fixed world lattice, and exact index <-> position conversions.
//
// Cell centres lie on the lattice {k * resolution : k integer} in both x and y. A map covers a
// window of that lattice: `rows` cells along y and `cols` cells along x, starting at the global
// lattice index `origin` (the cell with the smallest x and y). Because the window is stored as
// integers, moving the map never accumulates floating-point error, and a map 10 km from the start
// computes the same cell boundaries as one at the origin.
//
// Index convention (also nav2's OccupancyGrid order): a cell is (row, col); `col` grows with x and
// `row` grows with y; (0, 0) is the cell with the smallest x and y. A cell covers the half-open
// interval [centre - resolution/2, centre + resolution/2) on each axis.

#include <Eigen/Core>
#include <cstdint>
#include <optional>

namespace hybridtrav {

/// A cell of a map: its row (along y) and column (along x).
struct CellIndex {
    int row = 0;
    int col = 0;
    bool operator==(const CellIndex& other) const { return row == other.row && col == other.col; }
    bool operator!=(const CellIndex& other) const { return !(*this == other); }
};

/// Global lattice index of a cell: integer multiples of the resolution in x and y.
struct LatticeIndex {
    std::int64_t x = 0;
    std::int64_t y = 0;
};

/// Where a map lies on the world lattice. Plain value type; validated by `make_geometry`.
struct GridGeometry {
    double resolution = 1.0;  ///< metres per cell, > 0
    int rows = 0;             ///< cells along y
    int cols = 0;             ///< cells along x
    LatticeIndex origin;      ///< lattice index of cell (0, 0)

    /// Map size in metres (x, y).
    Eigen::Vector2d length() const { return {cols * resolution, rows * resolution}; }
    /// Position of the map centre (x, y); on a cell boundary when a dimension is even.
    Eigen::Vector2d center() const;
    /// True when (row, col) is a cell of the map.
    bool contains(const CellIndex& index) const {
        return index.row >= 0 && index.row < rows && index.col >= 0 && index.col < cols;
    }
    std::size_t cell_count() const { return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols); }
};

/// Build a geometry of `length` metres (x, y) centred as close as the lattice allows to `center`.
/// Throws std::invalid_argument when the resolution is not positive and finite, or a length is not a
/// positive multiple of the resolution (within 1e-6 of a cell).
GridGeometry make_geometry(const Eigen::Vector2d& length, double resolution, const Eigen::Vector2d& center);

/// Lattice index of the first cell so that a window of `cells` cells is centred near `position`.
std::int64_t lattice_origin_for_center(double position, int cells, double resolution);

/// `position / resolution`, snapped to the nearest half cell when within 1e-9 cells of it.
double lattice_units(double position, double resolution);

/// Lattice index of the cell containing coordinate `position` (one axis).
std::int64_t lattice_index_of(double position, double resolution);

/// Centre (x, y) of cell `index` (which need not lie inside the map).
Eigen::Vector2d position_of(const GridGeometry& geometry, const CellIndex& index);

/// Cell containing (x, y), or nothing when the position is outside the map or not finite.
std::optional<CellIndex> index_of(const GridGeometry& geometry, const Eigen::Vector2d& position);

}  // namespace hybridtrav
