// GridMap layers and moves, on small maps whose expected contents are written out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hybridtrav/grid_map.hpp"

using hybridtrav::CellIndex;
using hybridtrav::GridMap;
using hybridtrav::LayerMatrix;

namespace {

// A 4 x 3 map (x: 4 cols, y: 3 rows) at 1 m whose layer "v" holds 10 * row + col.
GridMap numbered_map(double cx = 0.0, double cy = 0.0) {
    GridMap map({4.0, 3.0}, 1.0, {cx, cy});
    map.add_layer("v");
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) map.set("v", {r, c}, static_cast<float>(10 * r + c));
    return map;
}

}  // namespace

TEST(GridMap, LayersStartAsFillValue) {
    GridMap map({2.0, 2.0}, 0.5, {0.0, 0.0});
    map.add_layer("elevation");
    map.add_layer("cost", 0.25f);
    EXPECT_EQ(map.layer_names(), (std::vector<std::string>{"elevation", "cost"}));
    EXPECT_TRUE(map.layer("elevation").array().isNaN().all());
    EXPECT_TRUE((map.layer("cost").array() == 0.25f).all());
    EXPECT_EQ(map.layer("cost").rows(), 4);
    EXPECT_THROW(map.add_layer("cost"), std::invalid_argument);
    EXPECT_THROW(map.add_layer(""), std::invalid_argument);
    EXPECT_THROW(map.layer("missing"), std::out_of_range);
    map.remove_layer("cost");
    EXPECT_FALSE(map.has_layer("cost"));
    EXPECT_THROW(map.remove_layer("cost"), std::out_of_range);
}

TEST(GridMap, LayerForOverwriteIsTheMapsStorageAndFollowsMoves) {
    GridMap map = numbered_map();
    float* w = map.add_layer_for_overwrite("w");
    EXPECT_EQ(w, map.raw_data("w"));
    EXPECT_EQ(map.layer("w").rows(), 3);
    EXPECT_EQ(map.layer("w").cols(), 4);
    EXPECT_EQ(map.layer_names(), (std::vector<std::string>{"v", "w"}));
    for (int i = 0; i < 12; ++i) w[i] = static_cast<float>(i);  // written in buffer order
    EXPECT_EQ(map.at("w", {2, 1}), 9.0f);
    map.move_to(map.center() + Eigen::Vector2d(1.0, 0.0));  // one column along x: the new column is unknown, the rest kept
    EXPECT_EQ(map.at("w", {2, 0}), 9.0f);
    EXPECT_TRUE(std::isnan(map.at("w", {2, 3})));
    EXPECT_THROW(map.add_layer_for_overwrite("v"), std::invalid_argument);
    EXPECT_THROW(map.add_layer_for_overwrite(""), std::invalid_argument);
}

TEST(GridMap, MoveByOneColumnAlongX) {
    GridMap map = numbered_map();
    const Eigen::Vector2d before = map.center();
    const CellIndex shift = map.move_to(before + Eigen::Vector2d(1.0, 0.0));
    EXPECT_EQ(shift, (CellIndex{0, 1}));
    EXPECT_EQ(map.center(), before + Eigen::Vector2d(1.0, 0.0));
    // The old column 1 is now column 0; the new last column is unknown.
    const LayerMatrix& v = map.layer("v");
    for (int r = 0; r < 3; ++r) {
        EXPECT_EQ(v(r, 0), 10 * r + 1);
        EXPECT_EQ(v(r, 1), 10 * r + 2);
        EXPECT_EQ(v(r, 2), 10 * r + 3);
        EXPECT_TRUE(std::isnan(v(r, 3)));
    }
}

TEST(GridMap, MoveDiagonallyBackwardsWithWrapAround) {
    GridMap map = numbered_map();
    const Eigen::Vector2d target = map.center() + Eigen::Vector2d(-2.0, -1.0);
    EXPECT_EQ(map.move_to(target), (CellIndex{-1, -2}));
    // New cell (r, c) is old cell (r - 1, c - 2): known only for r >= 1 and c >= 2.
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 4; ++c) {
            const float value = map.at("v", {r, c});  // logical access before normalizing
            if (r >= 1 && c >= 2) {
                EXPECT_EQ(value, 10 * (r - 1) + (c - 2)) << r << "," << c;
            } else {
                EXPECT_TRUE(std::isnan(value)) << r << "," << c;
            }
        }
    }
    EXPECT_FALSE(map.is_normalized());
    const LayerMatrix& v = map.layer("v");  // normalizes
    EXPECT_TRUE(map.is_normalized());
    EXPECT_EQ(v(2, 3), 11.0f);
    EXPECT_EQ(v(1, 2), 0.0f);
}

TEST(GridMap, SuccessiveMovesComposeAndNewLayersFollow) {
    GridMap map = numbered_map();
    const Eigen::Vector2d c0 = map.center();
    map.move_to(c0 + Eigen::Vector2d(1.0, 1.0));
    map.add_layer("late", 7.0f);  // added while the buffers are rotated
    map.move_to(c0 + Eigen::Vector2d(2.0, 1.0));
    // Net shift (row +1, col +2): new (r, c) = old (r + 1, c + 2).
    EXPECT_EQ(map.at("v", {0, 0}), 12.0f);
    EXPECT_EQ(map.at("v", {1, 1}), 23.0f);
    EXPECT_TRUE(std::isnan(map.at("v", {2, 0})));
    EXPECT_TRUE(std::isnan(map.at("v", {0, 2})));
    EXPECT_EQ(map.at("late", {0, 0}), 7.0f);  // inside after the second move (shift col 1)
    EXPECT_TRUE(std::isnan(map.at("late", {0, 3})));
    map.normalize();
    EXPECT_EQ(map.layer("v")(1, 1), 23.0f);
}

TEST(GridMap, MoveFartherThanTheMapClearsEverything) {
    GridMap map = numbered_map();
    map.move_to({100.0, 0.0});
    EXPECT_TRUE(map.layer("v").array().isNaN().all());
    EXPECT_TRUE(map.is_normalized());
}

TEST(GridMap, SubCellMoveKeepsTheMap) {
    GridMap map = numbered_map();
    const Eigen::Vector2d c0 = map.center();
    EXPECT_EQ(map.move_to(c0 + Eigen::Vector2d(0.3, -0.4)), (CellIndex{0, 0}));
    EXPECT_EQ(map.center(), c0);
    EXPECT_EQ(map.at("v", {2, 3}), 23.0f);
}

TEST(GridMap, MovingAwayAndBackIsExactAtTenKilometres) {
    // Walk to 10 km in 0.37 m steps and back: the geometry is integer, so it comes back exactly.
    GridMap map({8.0, 8.0}, 0.05, {0.0, 0.0});
    map.add_layer("v", 1.0f);
    const Eigen::Vector2d start = map.center();
    for (int i = 1; i <= 27028; ++i) map.move_to({0.37 * i, -0.37 * i});
    EXPECT_NEAR(map.center().x(), 10000.36, 0.025 + 1e-9);
    GridMap fresh({8.0, 8.0}, 0.05, {0.37 * 27028, -0.37 * 27028});
    EXPECT_EQ(map.geometry().origin.x, fresh.geometry().origin.x);
    EXPECT_EQ(map.geometry().origin.y, fresh.geometry().origin.y);
    EXPECT_EQ(map.center(), fresh.center());
    map.move_to(start);
    EXPECT_EQ(map.center(), start);
}
