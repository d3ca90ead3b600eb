// Footprint check: lethal cells, mean and max cost, the unknown-cell policies, rotation, map edge.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "hybridtrav/footprint_check.hpp"

using namespace hybridtrav;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 2.1 x 2.1 m at 0.1 m (21 x 21 cells, centres at -1.0 ... 1.0, cell (10, 10) at the origin), cost 0.2.
GridMap cost_map() {
    GridMap map({2.1, 2.1}, 0.1, {0.0, 0.0});
    map.add_layer("cost", 0.2f);
    return map;
}
FootprintCheckConfig policy(UnknownPolicy p, double max_unknown = 0.5) {
    FootprintCheckConfig c;
    c.unknown_policy = p;
    c.max_unknown_fraction = max_unknown;
    return c;
}
}  // namespace

TEST(FootprintCheck, MeanAndMaxOnKnownCells) {
    GridMap map = cost_map();
    map.set("cost", {10, 10}, 0.8f);  // the origin
    // 0.3 x 0.3 rectangle at the origin: the 3 x 3 cells around (10, 10).
    const auto r = check_footprint(map, "cost", {0.0, 0.0, 0.0}, Footprint::rectangle(0.3, 0.3), policy(UnknownPolicy::ignore));
    EXPECT_FALSE(r.lethal);
    EXPECT_EQ(r.cells, 9);
    EXPECT_NEAR(r.mean_cost, (8 * 0.2 + 0.8) / 9, 1e-6);
    EXPECT_NEAR(r.max_cost, 0.8, 1e-6);
    const auto circle = check_footprint(map, "cost", {0.0, 0.0, 0.0}, Footprint::circle(0.1), policy(UnknownPolicy::ignore));
    EXPECT_EQ(circle.cells, 5);  // centre and its 4 neighbours
    EXPECT_NEAR(circle.mean_cost, (4 * 0.2 + 0.8) / 5, 1e-6);
}

TEST(FootprintCheck, OneLethalCellMakesThePoseLethalAndYawMatters) {
    GridMap map = cost_map();
    map.set("cost", {12, 10}, 1.0f);  // 0.2 m to the left (+y) of the origin
    const Footprint bar = Footprint::rectangle(0.5, 0.1);  // 5 cells along body x
    auto r = check_footprint(map, "cost", {0.0, 0.0, 0.0}, bar, policy(UnknownPolicy::ignore));
    EXPECT_FALSE(r.lethal);
    EXPECT_EQ(r.cells, 5);
    r = check_footprint(map, "cost", {0.0, 0.0, M_PI / 2}, bar, policy(UnknownPolicy::ignore));
    EXPECT_TRUE(r.lethal);
    EXPECT_EQ(r.cells, 5);
    EXPECT_NEAR(r.max_cost, 1.0, 1e-9);
    const Footprint triangle = Footprint::polygon({{-0.15, -0.15}, {0.15, -0.15}, {0.0, 0.3}});
    r = check_footprint(map, "cost", {0.0, 0.0, 0.0}, triangle, policy(UnknownPolicy::ignore));
    EXPECT_TRUE(r.lethal);  // its apex (0, 0.3) passes over (0, 0.2)
}

TEST(FootprintCheck, UnknownCellPolicies) {
    GridMap map = cost_map();
    map.set("cost", {9, 9}, kNaN);
    map.set("cost", {9, 10}, kNaN);  // 2 of the 9 cells around (10, 10) unknown
    const Footprint square = Footprint::rectangle(0.3, 0.3);
    const Eigen::Vector3d pose(0.0, 0.0, 0.0);
    auto r = check_footprint(map, "cost", pose, square, policy(UnknownPolicy::ignore));
    EXPECT_FALSE(r.lethal);
    EXPECT_EQ(r.unknown_cells, 2);
    EXPECT_NEAR(r.unknown_fraction, 2.0 / 9, 1e-12);
    EXPECT_NEAR(r.mean_cost, 0.2, 1e-6);
    FootprintCheckConfig fixed = policy(UnknownPolicy::fixed_cost);
    fixed.unknown_cost = 0.65;
    r = check_footprint(map, "cost", pose, square, fixed);
    EXPECT_NEAR(r.mean_cost, (7 * 0.2 + 2 * 0.65) / 9, 1e-6);
    EXPECT_NEAR(r.max_cost, 0.65, 1e-9);
    r = check_footprint(map, "cost", pose, square, policy(UnknownPolicy::lethal));
    EXPECT_TRUE(r.lethal);
    r = check_footprint(map, "cost", pose, square, policy(UnknownPolicy::ignore, 0.2));
    EXPECT_TRUE(r.lethal);  // 22 % unknown > 20 %
}

TEST(FootprintCheck, CellsBeyondTheMapEdgeAreUnknown) {
    GridMap map = cost_map();
    // 0.3 x 0.3 at the corner cell (-1.0, -1.0): 4 of its 9 cells lie inside the map.
    const Footprint square = Footprint::rectangle(0.3, 0.3);
    auto r = check_footprint(map, "cost", {-1.0, -1.0, 0.0}, square, policy(UnknownPolicy::ignore, 0.6));
    EXPECT_EQ(r.cells, 9);
    EXPECT_EQ(r.unknown_cells, 5);
    EXPECT_FALSE(r.lethal);  // 5/9 = 0.56 <= 0.6
    EXPECT_NEAR(r.mean_cost, 0.2, 1e-6);
    r = check_footprint(map, "cost", {-1.0, -1.0, 0.0}, square, policy(UnknownPolicy::ignore, 0.5));
    EXPECT_TRUE(r.lethal);
    r = check_footprint(map, "cost", {5.0, 5.0, 0.0}, square, policy(UnknownPolicy::ignore, 1.0));
    EXPECT_EQ(r.unknown_cells, 9);  // entirely outside: all unknown, nothing to average
    EXPECT_FALSE(r.lethal);
    EXPECT_TRUE(std::isnan(r.mean_cost));
    EXPECT_TRUE(check_footprint(map, "cost", {5.0, 5.0, 0.0}, square, policy(UnknownPolicy::ignore)).lethal);
}

TEST(FootprintCheck, RefusesBadInput) {
    GridMap map = cost_map();
    const Footprint square = Footprint::rectangle(0.3, 0.3);
    EXPECT_THROW(check_footprint(map, "missing", {0, 0, 0}, square, FootprintCheckConfig{}), std::invalid_argument);
    EXPECT_THROW(check_footprint(map, "cost", {std::nan(""), 0, 0}, square, FootprintCheckConfig{}),
                 std::invalid_argument);
    EXPECT_THROW(Footprint::rectangle(0.0, 1.0), std::invalid_argument);
    EXPECT_THROW(Footprint::circle(-1.0), std::invalid_argument);
    EXPECT_THROW(Footprint::polygon({{0, 0}, {1, 0}}), std::invalid_argument);
    FootprintCheckConfig bad;
    bad.max_unknown_fraction = 1.5;
    EXPECT_THROW(check_footprint(map, "cost", {0, 0, 0}, square, bad), std::invalid_argument);
    EXPECT_THROW(unknown_policy_from_name("maybe"), std::invalid_argument);
}
