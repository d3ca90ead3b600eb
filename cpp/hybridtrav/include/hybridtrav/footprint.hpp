#pragma once
// Cells under a robot footprint: a circle or a polygon (a rotated rectangle is a polygon).
//
// A cell belongs to a footprint when its centre lies inside it (on the boundary counts as inside
// for circles; polygons use the even-odd rule on cell centres). Cells outside the map are skipped,
// so a footprint near the edge yields only the cells the map has. Results come in row-major order.

#include <Eigen/Core>
#include <vector>

#include "hybridtrav/grid_math.hpp"

namespace hybridtrav {

using Polygon = std::vector<Eigen::Vector2d>;

/// Cells whose centres lie within `radius` metres of `center`. Throws std::invalid_argument for a
/// negative or non-finite radius or a non-finite centre.
std::vector<CellIndex> cells_in_circle(const GridGeometry& geometry, const Eigen::Vector2d& center, double radius);

/// Cells whose centres lie inside `polygon` (at least 3 finite vertices, either winding). Throws
/// std::invalid_argument otherwise.
std::vector<CellIndex> cells_in_polygon(const GridGeometry& geometry, const Polygon& polygon);

/// Corners of a `length` x `width` rectangle centred at `center`, its length along heading `yaw`
/// (radians, counter-clockwise from +x), counter-clockwise from the rear-right corner.
Polygon rectangle_footprint(const Eigen::Vector2d& center, double yaw, double length, double width);

}  // namespace hybridtrav
