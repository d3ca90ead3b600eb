// Lattice planner: why no path (start or goal blocked and how, goal enclosed, budget), and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "lattice_test_maps.hpp"

using namespace hybridtrav;
using namespace lattice_test;

namespace {

// `f` throws std::invalid_argument whose message contains `text`.
template <typename F>
void expect_invalid(F&& f, const std::string& text) {
    try {
        f();
        ADD_FAILURE() << "no exception; expected one mentioning '" << text << "'";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
}

GridMap boxed_goal_map() {
    // A closed square wall (0.3 m thick) around the goal (10, 0).
    GridMap map = open_map(16.0, 8.0, {6.0, 0.0});
    paint(map, 8.5, 11.5, 1.2, 1.5);
    paint(map, 8.5, 11.5, -1.5, -1.2);
    paint(map, 8.5, 8.8, -1.5, 1.5);
    paint(map, 11.2, 11.5, -1.5, 1.5);
    return map;
}

}  // namespace

TEST(LatticePlannerStatus, GoalBehindAClosedWallIsEnclosed) {
    const GridMap map = boxed_goal_map();
    LatticePlannerSettings s = narrow_robot();
    const PlanResult proved = LatticePlanner(s).plan(map, "cost", {2.0, 0.0, 0.0}, {10.0, 0.0});
    EXPECT_EQ(proved.status, PlanStatus::goal_enclosed);
    EXPECT_EQ(proved.expansions, 0);  // the 2-D pre-search proves it
    EXPECT_NE(proved.message.find("walled off"), std::string::npos) << proved.message;
    s.grid_heuristic = false;  // the lattice search alone exhausts every reachable state
    const PlanResult searched = LatticePlanner(s).plan(map, "cost", {2.0, 0.0, 0.0}, {10.0, 0.0});
    EXPECT_EQ(searched.status, PlanStatus::goal_enclosed) << searched.message;
    EXPECT_GT(searched.expansions, 1000);
    EXPECT_LT(searched.expansions, s.max_expansions);
}

TEST(LatticePlannerStatus, LethalStartSaysWhy) {
    GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    paint(map, 0.3, 0.5, -0.1, 0.1);  // under the front of the robot at the origin
    const PlanResult r = LatticePlanner(narrow_robot()).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0});
    EXPECT_EQ(r.status, PlanStatus::start_blocked);
    EXPECT_EQ(r.block_reason, BlockReason::lethal_cell);
    EXPECT_NE(r.message.find("lethal"), std::string::npos) << r.message;
    EXPECT_EQ(r.expansions, 0);
}

TEST(LatticePlannerStatus, UnknownStartSaysWhichRule) {
    GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    paint(map, -0.1, 0.1, -0.1, 0.1, std::numeric_limits<float>::quiet_NaN());  // 9 unknown cells
    LatticePlannerSettings s = narrow_robot();
    s.unknown_policy = UnknownPolicy::lethal;
    const PlanResult lethal = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0});
    EXPECT_EQ(lethal.status, PlanStatus::start_blocked);
    EXPECT_EQ(lethal.block_reason, BlockReason::unknown_cell);
    s.unknown_policy = UnknownPolicy::fixed_cost;
    s.max_unknown_fraction = 0.05;  // 9 of the 75 cells (15 x 5) under the footprint are unknown
    const PlanResult fraction = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0});
    EXPECT_EQ(fraction.status, PlanStatus::start_blocked);
    EXPECT_EQ(fraction.block_reason, BlockReason::unknown_fraction);
    s.max_unknown_fraction = 0.2;
    EXPECT_TRUE(LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}).ok());
}

TEST(LatticePlannerStatus, StartWithTheFootprintOffTheMapSaysSo) {
    const GridMap map = open_map(10.0, 6.0, {3.0, 0.0});  // x in [-2, 8)
    const PlanResult r = LatticePlanner(narrow_robot()).plan(map, "cost", {-1.7, 0.0, 0.0}, {6.0, 0.0});
    EXPECT_EQ(r.status, PlanStatus::start_blocked);
    EXPECT_EQ(r.block_reason, BlockReason::off_map);
}

TEST(LatticePlannerStatus, LethalGoalIsGoalBlocked) {
    GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    paint(map, 5.5, 6.5, -0.5, 0.5);
    const PlanResult r = LatticePlanner(narrow_robot()).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0});
    EXPECT_EQ(r.status, PlanStatus::goal_blocked);
    EXPECT_EQ(r.block_reason, BlockReason::lethal_cell);
}

TEST(LatticePlannerStatus, BudgetExhaustionIsReportedWithTheExpansions) {
    const GridMap map = open_map(14.0, 6.0, {5.0, 0.0});
    LatticePlannerSettings s = narrow_robot();
    s.max_expansions = 5;
    const PlanResult r = LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {10.0, 0.0});
    EXPECT_EQ(r.status, PlanStatus::budget_exhausted);
    EXPECT_EQ(r.expansions, 5);
    EXPECT_NE(r.message.find("max_expansions"), std::string::npos) << r.message;
}

TEST(LatticePlannerBadInput, StartOrGoalOutsideTheMap) {
    const GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    const LatticePlanner planner(narrow_robot());
    expect_invalid([&] { planner.plan(map, "cost", {-5.0, 0.0, 0.0}, {6.0, 0.0}); }, "start (-5, 0) lies outside the map");
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 30.0}); }, "goal (6, 30) lies outside");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expect_invalid([&] { planner.plan(map, "cost", {0.0, nan, 0.0}, {6.0, 0.0}); }, "start pose");
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {nan, 0.0}); }, "goal position must be finite");
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}, nan); }, "goal yaw");
    expect_invalid([&] { planner.plan(map, "nope", {0.0, 0.0, 0.0}, {6.0, 0.0}); }, "no layer 'nope'");
}

TEST(LatticePlannerBadInput, InfiniteOrOutOfRangeCostsNameTheCells) {
    GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    const LatticePlanner planner(narrow_robot());
    map.set("cost", {3, 4}, std::numeric_limits<float>::infinity());
    map.set("cost", {5, 6}, -std::numeric_limits<float>::infinity());
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}); },
                   "2 infinite cell(s) and 0 cell(s) outside [0, 1] (first at row 3, col 4");
    map.fill("cost", 0.0f);
    map.set("cost", {7, 8}, 1.5f);
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}); }, "1 cell(s) outside [0, 1]");
    map.set("cost", {7, 8}, -0.1f);
    expect_invalid([&] { planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}); }, "1 cell(s) outside [0, 1]");
    map.set("cost", {7, 8}, std::numeric_limits<float>::quiet_NaN());  // NaN = unknown is legal
    EXPECT_TRUE(planner.plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}).ok());
}

TEST(LatticePlannerBadInput, SettingsNameTheField) {
    auto with = [](auto change) {
        LatticePlannerSettings s = narrow_robot();
        change(s);
        return s;
    };
    const std::pair<LatticePlannerSettings, std::string> cases[] = {
        {with([](auto& s) { s.footprint_length = 0.0; }), "footprint_length"},
        {with([](auto& s) { s.footprint_width = -0.5; }), "footprint_width"},
        {with([](auto& s) { s.footprint_width = std::numeric_limits<double>::quiet_NaN(); }), "footprint_width"},
        {with([](auto& s) { s.min_turning_radius = 0.0; }), "min_turning_radius"},
        {with([](auto& s) { s.step_length = -1.0; }), "step_length"},
        {with([](auto& s) { s.max_expansions = 0; }), "max_expansions"},
        {with([](auto& s) { s.yaw_bins = 12; }), "yaw_bins"},
        {with([](auto& s) { s.cost_weight = -1.0; }), "cost_weight"},
        {with([](auto& s) { s.reverse_penalty = 0.5; }), "reverse_penalty"},
        {with([](auto& s) { s.unknown_cost = 1.0; }), "unknown_cost"},
        {with([](auto& s) { s.max_unknown_fraction = 1.5; }), "max_unknown_fraction"},
        {with([](auto& s) { s.goal_tolerance_yaw = 4.0; }), "goal_tolerance_yaw"},
        {with([](auto& s) { s.heuristic_weight = 0.9; }), "heuristic_weight"},
    };
    for (const auto& [settings, field] : cases) {
        expect_invalid([&] { LatticePlanner planner(settings); }, "LatticePlannerSettings." + field);
    }
}

TEST(LatticePlannerBadInput, PrimitivesTooLargeForTheMapResolution) {
    const GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    LatticePlannerSettings s = narrow_robot();
    s.step_length = 200.0;  // 2000 cells: the primitive search would take minutes
    expect_invalid([&] { LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}); }, "at most 1000");
}

TEST(LatticePlannerBadInput, GoalYawToleranceWithNoHeadingInside) {
    const GridMap map = open_map(10.0, 6.0, {3.0, 0.0});
    LatticePlannerSettings s = narrow_robot();
    s.goal_tolerance_yaw = 0.01;  // headings at 0 and 0.46 rad: none within 0.01 of 0.2
    expect_invalid([&] { LatticePlanner(s).plan(map, "cost", {0.0, 0.0, 0.0}, {6.0, 0.0}, 0.2); },
                   "goal_tolerance_yaw");
}
