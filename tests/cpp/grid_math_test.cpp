// Index <-> position conversions on small hand-computed maps.
#include <gtest/gtest.h>

#include <stdexcept>

#include "hybridtrav/grid_math.hpp"

using hybridtrav::CellIndex;
using hybridtrav::GridGeometry;
using hybridtrav::index_of;
using hybridtrav::make_geometry;
using hybridtrav::position_of;

TEST(GridMath, FourByTwoMapAtOrigin) {
    // 2 m x 1 m at 0.5 m: 4 columns (x), 2 rows (y). Centres on the lattice {k * 0.5}; the map
    // requested centre (0, 0) lies on a cell centre, so the map centre snaps up to (0.25, 0.25).
    const GridGeometry g = make_geometry({2.0, 1.0}, 0.5, {0.0, 0.0});
    EXPECT_EQ(g.cols, 4);
    EXPECT_EQ(g.rows, 2);
    EXPECT_EQ(g.origin.x, -1);  // floor(0 / 0.5 - 1.5 + 0.5) = -1 (ties go up)
    EXPECT_EQ(g.origin.y, 0);   // floor(0 - 0.5 + 0.5) = 0
    EXPECT_EQ(position_of(g, {0, 0}), Eigen::Vector2d(-0.5, 0.0));
    EXPECT_EQ(position_of(g, {1, 3}), Eigen::Vector2d(1.0, 0.5));
    EXPECT_EQ(g.center(), Eigen::Vector2d(0.25, 0.25));
    EXPECT_EQ(g.length(), Eigen::Vector2d(2.0, 1.0));
}

TEST(GridMath, OddSizedMapIsCentredOnACell) {
    const GridGeometry g = make_geometry({1.5, 1.5}, 0.5, {10.0, -4.0});
    EXPECT_EQ(g.cols, 3);
    EXPECT_EQ(g.center(), Eigen::Vector2d(10.0, -4.0));
    EXPECT_EQ(position_of(g, {1, 1}), Eigen::Vector2d(10.0, -4.0));
    EXPECT_EQ(position_of(g, {0, 0}), Eigen::Vector2d(9.5, -4.5));
}

TEST(GridMath, CellBoundariesAreHalfOpen) {
    const GridGeometry g = make_geometry({1.5, 1.5}, 0.5, {0.0, 0.0});  // cells centred at -0.5, 0, 0.5
    // Cell (1, 1) covers [-0.25, 0.25) on both axes.
    EXPECT_EQ(*index_of(g, {-0.25, -0.25}), (CellIndex{1, 1}));
    EXPECT_EQ(*index_of(g, {0.2499, 0.2499}), (CellIndex{1, 1}));
    EXPECT_EQ(*index_of(g, {0.25, 0.0}), (CellIndex{1, 2}));
    EXPECT_EQ(*index_of(g, {-0.75, -0.75}), (CellIndex{0, 0}));
    EXPECT_FALSE(index_of(g, {-0.7501, 0.0}).has_value());
    EXPECT_FALSE(index_of(g, {0.75, 0.0}).has_value());  // upper edge is outside
    EXPECT_FALSE(index_of(g, {0.0, std::nan("")}).has_value());
    EXPECT_FALSE(index_of(g, {1e300, 0.0}).has_value());
}

TEST(GridMath, RoundTripEveryCell) {
    const GridGeometry g = make_geometry({3.0, 2.0}, 0.1, {-7.3, 2.05});
    for (int r = 0; r < g.rows; ++r) {
        for (int c = 0; c < g.cols; ++c) {
            const auto index = index_of(g, position_of(g, {r, c}));
            ASSERT_TRUE(index.has_value());
            EXPECT_EQ(*index, (CellIndex{r, c}));
        }
    }
}

TEST(GridMath, ExactTenKilometresAway) {
    // The same map built 10 km away has the same cell offsets relative to its centre.
    const GridGeometry near = make_geometry({4.0, 4.0}, 0.05, {0.0, 0.0});
    const GridGeometry far = make_geometry({4.0, 4.0}, 0.05, {10000.0, -10000.0});
    EXPECT_EQ(far.origin.x - near.origin.x, 200000);
    EXPECT_EQ(far.origin.y - near.origin.y, -200000);
    for (int r = 0; r < near.rows; r += 7) {
        for (int c = 0; c < near.cols; c += 5) {
            const Eigen::Vector2d p = position_of(far, {r, c});
            EXPECT_NEAR(p.x() - 10000.0, position_of(near, {r, c}).x(), 1e-9);
            EXPECT_EQ(*index_of(far, p), (CellIndex{r, c}));
        }
    }
}

TEST(GridMath, RefusesBadGeometry) {
    EXPECT_THROW(make_geometry({1.0, 1.0}, 0.0, {0, 0}), std::invalid_argument);
    EXPECT_THROW(make_geometry({1.0, 1.0}, -0.1, {0, 0}), std::invalid_argument);
    EXPECT_THROW(make_geometry({1.0, 1.0}, std::nan(""), {0, 0}), std::invalid_argument);
    EXPECT_THROW(make_geometry({1.05, 1.0}, 0.1, {0, 0}), std::invalid_argument);  // not a multiple
    EXPECT_THROW(make_geometry({0.0, 1.0}, 0.1, {0, 0}), std::invalid_argument);
    EXPECT_THROW(make_geometry({1.0, -1.0}, 0.1, {0, 0}), std::invalid_argument);
    EXPECT_THROW(make_geometry({1.0, 1.0}, 0.1, {std::nan(""), 0}), std::invalid_argument);
    try {
        make_geometry({1.05, 1.0}, 0.1, {0, 0});
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("multiple of the resolution"), std::string::npos);
    }
}
