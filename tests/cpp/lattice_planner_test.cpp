// Lattice planner on hand-made maps with known answers: straight line, a corridor passable only
// lengthwise, a U-shaped trap, reversing, turning in place, uniform terrain cost, circular buffer.
#include <gtest/gtest.h>

#include <cmath>

#include "lattice_test_maps.hpp"

using namespace hybridtrav;
using namespace lattice_test;

namespace {

class BothHeuristics : public ::testing::TestWithParam<bool> {
protected:
    LatticePlannerSettings settings() const {
        LatticePlannerSettings s = narrow_robot();
        s.grid_heuristic = GetParam();
        return s;
    }
};

}  // namespace

TEST_P(BothHeuristics, OpenMapStraightLineHasExactlyTheDistanceAsLength) {
    const GridMap map = open_map(14.0, 6.0, {5.0, 0.0});
    LatticePlannerSettings s = settings();
    s.goal_tolerance_xy = 0.0;  // the goal cell only
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {10.0, 0.0});
    expect_path_safe(map, r, s);
    EXPECT_NEAR(r.length, 10.0, 1e-9);
    EXPECT_NEAR(r.cost, 10.0, 1e-9);
    for (Eigen::Index i = 0; i < r.poses.rows(); ++i) {
        EXPECT_NEAR(r.poses(i, 1), 0.0, 1e-12);
        EXPECT_NEAR(r.poses(i, 2), 0.0, 1e-12);
        EXPECT_EQ(r.direction(i), i == 0 ? 0 : 1);
    }
    EXPECT_NEAR(r.poses(r.poses.rows() - 1, 0), 10.0, 1e-9);
}

TEST_P(BothHeuristics, UniformTerrainCostScalesTheLength) {
    // cost = length * (1 + cost_weight * c) on uniform cost c, whatever the path.
    const GridMap map = open_map(14.0, 6.0, {5.0, 0.0}, 0.25f);
    LatticePlannerSettings s = settings();
    s.cost_weight = 4.0;
    s.goal_tolerance_xy = 0.0;
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {10.0, 0.0});
    expect_path_safe(map, r, s);
    EXPECT_NEAR(r.length, 10.0, 1e-9);
    EXPECT_NEAR(r.cost, 10.0 * (1 + 4.0 * 0.25), 1e-5);
}

TEST_P(BothHeuristics, CorridorNarrowerThanTheLengthIsDrivenLengthwise) {
    // A wall across the map at x in [5, 7] with a gap of 9 free cells (|y| <= 0.4, 0.9 m wide):
    // wider than the robot (0.55 m) and narrower than its length (1.55 m).
    GridMap map = open_map(12.0, 8.0, {6.0, 0.0});
    paint(map, 5.0, 7.0, -4.0, -0.45);
    paint(map, 5.0, 7.0, 0.45, 4.0);
    const LatticePlannerSettings s = settings();
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {2.0, 2.0, 0.0}, {10.0, -2.0});
    expect_path_safe(map, r, s);
    // Inside the corridor the robot is aligned with it: across it, even 0.3 rad would need
    // (1.55 sin + 0.55 cos) / 2 = 0.49 m of half gap where there is 0.45 m. (Near the ends, where
    // part of the footprint is already out of the wall's x range, it may be turning.)
    int in_corridor = 0;
    for (Eigen::Index i = 0; i < r.poses.rows(); ++i) {
        if (r.poses(i, 0) < 5.0 || r.poses(i, 0) > 7.0) continue;
        ++in_corridor;
        EXPECT_LT(std::abs(r.poses(i, 1)), 0.2) << "pose " << i;
        if (std::abs(r.poses(i, 0) - 6.0) <= 0.4) {
            EXPECT_LT(std::abs(r.poses(i, 2)), 0.15) << "pose " << i << " in the corridor is not aligned with it";
        }
    }
    EXPECT_GE(in_corridor, 20);  // it went through the corridor, pose by pose
    // Lower bound: straight to the corridor mouth, through it, straight to the goal.
    // (through the corridor's end cells at x = 5.0 and 7.0, poses one cell apart: minus 2 cells)
    const double bound = std::hypot(5.0 - 2.0, 2.0) + 2.0 + std::hypot(10.0 - 7.0, 2.0) - s.goal_tolerance_xy - 0.2;
    EXPECT_GE(r.length, bound - 1e-9);
    EXPECT_LE(r.length, 1.25 * bound);
}

TEST_P(BothHeuristics, CorridorNarrowerThanTheWidthIsRefused) {
    // Gap of 3 free cells (|y| <= 0.1): the 0.55 m wide footprint covers at least 5 cell centres across.
    GridMap map = open_map(12.0, 8.0, {6.0, 0.0});
    paint(map, 5.0, 7.0, -4.0, -0.15);
    paint(map, 5.0, 7.0, 0.15, 4.0);
    const PlanResult r = LatticePlanner(settings()).plan(map, "cost", {2.0, 2.0, 0.0}, {10.0, -2.0});
    EXPECT_EQ(r.status, PlanStatus::goal_enclosed) << r.message;
    EXPECT_EQ(r.poses.rows(), 0);
}

TEST_P(BothHeuristics, UShapedTrapIsLeftAroundItsArm) {
    // A U open towards the start: bottom x in [8.0, 8.3], |y| <= 3; arms at |y| in [2.7, 3.0] from x = 5.
    GridMap map = open_map(16.0, 12.0, {6.0, 0.0});
    paint(map, 8.0, 8.3, -3.0, 3.0);
    paint(map, 5.0, 8.3, 2.7, 3.0);
    paint(map, 5.0, 8.3, -3.0, -2.7);
    const LatticePlannerSettings s = settings();
    const Eigen::Vector2d start(6.0, 0.0), goal(11.0, 0.0);  // the start lies inside the U
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {start.x(), start.y(), 0.0}, goal);
    expect_path_safe(map, r, s);
    // The centre must cross the line |y| = 2.85 (wall cell centres for x in [5.0, 8.3]) at
    // x <= 5.0 - width/2, and the line x = 8.1 (wall cell centres for |y| <= 3.0) at |y| >= 3.0 +
    // width/2, each up to one cell (the poses lie one cell apart): the shortest such polyline is
    // start -> (x_max, 2.85) -> (8.1, y_min) -> goal (all three lengths are convex; both constraints bind).
    const double clear = 3.0 + 0.5 * s.footprint_width - map.resolution();
    const Eigen::Vector2d corner(5.0 - 0.5 * s.footprint_width + map.resolution(), 2.85), crossing(8.1, clear);
    const double bound = (corner - start).norm() + (crossing - corner).norm() + (goal - crossing).norm() -
                         s.goal_tolerance_xy;
    EXPECT_GE(r.length, bound);
    EXPECT_LE(r.length, 1.35 * bound);
    // cost_weight 0: the cost is the length plus rotation_cost per radian turned in place.
    double turned_in_place = 0;
    for (Eigen::Index i = 1; i < r.poses.rows(); ++i) {
        if (r.direction(i) == 0) turned_in_place += std::abs(wrap_angle(r.poses(i, 2) - r.poses(i - 1, 2)));
    }
    EXPECT_NEAR(r.cost, r.length + s.rotation_cost * turned_in_place, 1e-9);
    double min_x = 1e9;
    for (Eigen::Index i = 0; i < r.poses.rows(); ++i) min_x = std::min(min_x, r.poses(i, 0));
    EXPECT_LT(min_x, 5.0);  // it left through the mouth
}

INSTANTIATE_TEST_SUITE_P(Heuristic, BothHeuristics, ::testing::Bool(),
                         [](const auto& info) { return info.param ? "EuclidAndGrid" : "EuclidOnly"; });

TEST(LatticePlanner, GridHeuristicKeepsTheOptimumAndSavesExpansions) {
    GridMap map = open_map(16.0, 12.0, {6.0, 0.0}, 0.1f);
    paint(map, 8.0, 8.3, -3.0, 3.0);
    paint(map, 5.0, 8.3, 2.7, 3.0);
    paint(map, 5.0, 8.3, -3.0, -2.7);
    paint(map, 2.0, 4.0, -5.0, -1.0, 0.6f);  // a costly patch
    LatticePlannerSettings s = narrow_robot();
    s.cost_weight = 10.0;
    s.grid_heuristic = false;
    const PlanResult euclid = LatticePlanner(s).plan(map, "cost", {6.0, 0.0, 0.0}, {11.0, 0.0});
    s.grid_heuristic = true;
    const PlanResult grid = LatticePlanner(s).plan(map, "cost", {6.0, 0.0, 0.0}, {11.0, 0.0});
    ASSERT_TRUE(euclid.ok() && grid.ok()) << euclid.message << " / " << grid.message;
    EXPECT_NEAR(grid.cost, euclid.cost, 1e-6 * euclid.cost);
    EXPECT_LT(grid.expansions, euclid.expansions / 2);
    // Weighted A*: never cheaper than the optimum, at most heuristic_weight times it.
    s.heuristic_weight = 1.5;
    const PlanResult weighted = LatticePlanner(s).plan(map, "cost", {6.0, 0.0, 0.0}, {11.0, 0.0});
    expect_path_safe(map, weighted, s);
    EXPECT_GE(weighted.cost, euclid.cost - 1e-9);
    EXPECT_LE(weighted.cost, 1.5 * euclid.cost);
    EXPECT_LE(weighted.expansions, grid.expansions);
}

TEST(LatticePlanner, ReversesWhenTheGoalLiesBehindAndTurningIsDearer) {
    const GridMap map = open_map(10.0, 10.0, {0.0, 0.0});
    LatticePlannerSettings s = narrow_robot();
    s.allow_reverse = true;
    s.reverse_penalty = 1.5;
    s.allow_in_place_rotation = false;
    s.goal_tolerance_xy = 0.0;
    s.goal_tolerance_yaw = 0.1;
    // 2 m straight back, keeping the heading: 1.5 x 2 m; any forward manoeuvre ending at the same
    // heading needs a loop of at least 2 pi R = 6.3 m.
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {1.0, 0.0, 0.0}, {-1.0, 0.0}, 0.0);
    expect_path_safe(map, r, s);
    EXPECT_NEAR(r.length, 2.0, 1e-9);
    EXPECT_NEAR(r.cost, 3.0, 1e-9);
    for (Eigen::Index i = 1; i < r.poses.rows(); ++i) EXPECT_EQ(r.direction(i), -1);
}

TEST(LatticePlanner, TurnsInPlaceToFaceBackwards) {
    const GridMap map = open_map(10.0, 10.0, {0.0, 0.0});
    LatticePlannerSettings s = narrow_robot();
    s.rotation_cost = 0.5;  // m per rad
    s.goal_tolerance_xy = 0.0;
    s.goal_tolerance_yaw = 0.1;
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {0.0, 0.0}, M_PI);
    expect_path_safe(map, r, s);
    EXPECT_NEAR(r.length, 0.0, 1e-12);
    EXPECT_NEAR(r.cost, 0.5 * M_PI, 1e-9);
    EXPECT_NEAR(std::abs(r.poses(r.poses.rows() - 1, 2)), M_PI, 1e-9);
}

TEST(LatticePlanner, StartAtTheGoalIsAOnePosePath) {
    const GridMap map = open_map(6.0, 6.0, {0.0, 0.0});
    const PlanResult r = LatticePlanner(narrow_robot()).plan(map, "cost", {0.02, -0.03, 0.1}, {0.0, 0.0});
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_EQ(r.poses.rows(), 1);
    EXPECT_NEAR(r.poses(0, 0), 0.0, 1e-12);  // snapped to the cell centre and the nearest heading
    EXPECT_NEAR(r.poses(0, 2), 0.0, 1e-12);
    EXPECT_EQ(r.length, 0.0);
}

TEST(LatticePlanner, UnknownStripFollowsThePolicy) {
    GridMap map = open_map(12.0, 6.0, {5.0, 0.0});
    paint(map, 4.0, 4.5, -3.0, 3.0, std::numeric_limits<float>::quiet_NaN());
    LatticePlannerSettings s = narrow_robot();
    s.unknown_policy = UnknownPolicy::lethal;
    EXPECT_EQ(LatticePlanner(s).plan(map, "cost", {1.0, 0.0, 0.0}, {9.0, 0.0}).status, PlanStatus::goal_enclosed);
    s.unknown_policy = UnknownPolicy::fixed_cost;
    s.max_unknown_fraction = 1.0;
    s.cost_weight = 1.0;
    s.goal_tolerance_xy = 0.0;
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {1.0, 0.0, 0.0}, {9.0, 0.0});
    expect_path_safe(map, r, s);
    EXPECT_NEAR(r.length, 8.0, 1e-9);
    EXPECT_GT(r.cost, 8.0 + 1e-3);  // the unknown strip cost something
    EXPECT_LT(r.cost, 8.0 * (1 + s.unknown_cost));
}

TEST(LatticePlanner, RotatedCircularBufferPlansAsAFreshMap) {
    auto pattern = [](const Eigen::Vector2d& p) {
        return (p.x() > 3.0 && p.x() < 3.5 && p.y() > -1.5) ? 1.0f : 0.1f * static_cast<float>(std::abs(std::sin(p.y())));
    };
    GridMap moved = open_map(10.0, 8.0, {0.0, 0.0});
    moved.move_to({2.37, -0.81});
    GridMap fresh = open_map(10.0, 8.0, moved.center());
    for (GridMap* map : {&moved, &fresh}) {
        for (int r = 0; r < map->rows(); ++r) {
            for (int c = 0; c < map->cols(); ++c) map->set("cost", {r, c}, pattern(position_of(map->geometry(), {r, c})));
        }
    }
    ASSERT_FALSE(moved.is_normalized());
    LatticePlannerSettings s = narrow_robot();
    s.cost_weight = 5.0;
    const LatticePlanner planner(s);
    const PlanResult a = planner.plan(moved, "cost", {0.0, 0.0, 0.0}, {5.5, 0.0});
    const PlanResult b = planner.plan(fresh, "cost", {0.0, 0.0, 0.0}, {5.5, 0.0});
    expect_path_safe(moved, a, s);
    ASSERT_EQ(a.poses.rows(), b.poses.rows());
    EXPECT_TRUE(a.poses.isApprox(b.poses, 1e-12));
    EXPECT_DOUBLE_EQ(a.cost, b.cost);
}
