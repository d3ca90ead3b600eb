// Footprint iteration: circles and polygons on hand-drawn maps, including edges and far offsets.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hybridtrav/footprint.hpp"

using hybridtrav::cells_in_circle;
using hybridtrav::cells_in_polygon;
using hybridtrav::CellIndex;
using hybridtrav::GridGeometry;
using hybridtrav::make_geometry;
using hybridtrav::rectangle_footprint;

namespace {
bool has(const std::vector<CellIndex>& cells, int r, int c) {
    return std::find(cells.begin(), cells.end(), CellIndex{r, c}) != cells.end();
}
}  // namespace

TEST(Footprint, CircleOfOneCellRadiusIsAPlus) {
    // 5 x 5 cells at 1 m centred on (0, 0): cell (2, 2) is the centre.
    const GridGeometry g = make_geometry({5.0, 5.0}, 1.0, {0.0, 0.0});
    const auto cells = cells_in_circle(g, {0.0, 0.0}, 1.0);
    ASSERT_EQ(cells.size(), 5u);  // centre plus 4 neighbours at distance exactly 1 (boundary inside)
    EXPECT_TRUE(has(cells, 2, 2) && has(cells, 1, 2) && has(cells, 3, 2) && has(cells, 2, 1) && has(cells, 2, 3));
    EXPECT_EQ(cells_in_circle(g, {0.0, 0.0}, 1.5).size(), 9u);  // diagonal sqrt(2) < 1.5
    EXPECT_EQ(cells_in_circle(g, {0.0, 0.0}, 0.0).size(), 1u);
}

TEST(Footprint, CircleIsClippedAtTheMapEdge) {
    const GridGeometry g = make_geometry({5.0, 5.0}, 1.0, {0.0, 0.0});
    const auto cells = cells_in_circle(g, {-2.0, -2.0}, 1.0);  // on the corner cell (0, 0)
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_TRUE(has(cells, 0, 0) && has(cells, 0, 1) && has(cells, 1, 0));
    EXPECT_TRUE(cells_in_circle(g, {50.0, 0.0}, 2.0).empty());
}

TEST(Footprint, CircleFarFromTheOrigin) {
    const GridGeometry near = make_geometry({6.0, 6.0}, 0.1, {0.0, 0.0});
    const GridGeometry far = make_geometry({6.0, 6.0}, 0.1, {10000.0, 10000.0});
    EXPECT_EQ(cells_in_circle(near, {0.05, 0.0}, 0.73), cells_in_circle(far, {10000.05, 10000.0}, 0.73));
}

TEST(Footprint, AxisAlignedRectangle) {
    const GridGeometry g = make_geometry({5.0, 5.0}, 1.0, {0.0, 0.0});
    // 2.5 m long (x), 1.5 m wide (y) at the centre: centres with |x| <= 1.25 and |y| <= 0.75.
    const auto cells = cells_in_polygon(g, rectangle_footprint({0.0, 0.0}, 0.0, 2.5, 1.5));
    ASSERT_EQ(cells.size(), 3u);
    EXPECT_TRUE(has(cells, 2, 1) && has(cells, 2, 2) && has(cells, 2, 3));
}

TEST(Footprint, RotatedRectangleAndTriangle) {
    const GridGeometry g = make_geometry({5.0, 5.0}, 1.0, {0.0, 0.0});
    // The same rectangle turned by 90 degrees covers a column instead of a row.
    const auto turned = cells_in_polygon(g, rectangle_footprint({0.0, 0.0}, M_PI / 2, 2.5, 1.5));
    ASSERT_EQ(turned.size(), 3u);
    EXPECT_TRUE(has(turned, 1, 2) && has(turned, 2, 2) && has(turned, 3, 2));
    // Triangle whose hypotenuse is x + y = 0.1: exactly the 15 centres with x + y <= 0 (integers).
    const auto tri = cells_in_polygon(g, {{-2.5, -2.5}, {2.6, -2.5}, {-2.5, 2.6}});
    ASSERT_EQ(tri.size(), 15u);
    for (const auto& cell : tri) EXPECT_LE((cell.row - 2) + (cell.col - 2), 0);
}

TEST(Footprint, RefusesBadInput) {
    const GridGeometry g = make_geometry({5.0, 5.0}, 1.0, {0.0, 0.0});
    EXPECT_THROW(cells_in_circle(g, {0.0, 0.0}, -1.0), std::invalid_argument);
    EXPECT_THROW(cells_in_circle(g, {std::nan(""), 0.0}, 1.0), std::invalid_argument);
    EXPECT_THROW(cells_in_polygon(g, {{0.0, 0.0}, {1.0, 0.0}}), std::invalid_argument);
    EXPECT_THROW(rectangle_footprint({0.0, 0.0}, 0.0, -1.0, 1.0), std::invalid_argument);
}
