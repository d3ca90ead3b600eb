// Geometric cost t_g (seed eq. 4): weights, the critical-value veto, unknown cells, bad configs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_maps.hpp"
#include "hybridtrav/geometric_traversability.hpp"

using namespace hybridtrav;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
GeometricConfig config() {
    GeometricConfig c;
    c.critical_slope = 0.5;
    c.critical_roughness = 0.1;
    c.critical_step = 0.2;
    c.weight_slope = 0.5;
    c.weight_roughness = 0.3;
    c.weight_step = 0.2;
    return c;
}
}  // namespace

TEST(GeometricCost, WeightedSumBelowTheCriticalValues) {
    const GeometricConfig c = config();
    EXPECT_FLOAT_EQ(geometric_cost(0.0f, 0.0f, 0.0f, c), 0.0f);
    EXPECT_FLOAT_EQ(geometric_cost(0.25f, 0.05f, 0.1f, c), 0.5f * 0.5f + 0.3f * 0.5f + 0.2f * 0.5f);
    EXPECT_FLOAT_EQ(geometric_cost(0.5f, 0.1f, 0.2f, c), 1.0f);  // all exactly critical: sum of weights
}

TEST(GeometricCost, IsOneExactlyWhenACriticalValueIsExceeded) {
    const GeometricConfig c = config();
    const float above = 1.0001f, below = 0.999f;
    EXPECT_EQ(geometric_cost(0.5f * above, 0.0f, 0.0f, c), 1.0f);
    EXPECT_EQ(geometric_cost(0.0f, 0.1f * above, 0.0f, c), 1.0f);
    EXPECT_EQ(geometric_cost(0.0f, 0.0f, 0.2f * above, c), 1.0f);
    EXPECT_NEAR(geometric_cost(0.5f * below, 0.0f, 0.0f, c), 0.5 * 0.999, 1e-6);
    EXPECT_LT(geometric_cost(0.5f * below, 0.1f * below, 0.2f * below, c), 1.0f);
    // Exactly at a limit is not over it, although 0.2f > 0.2 in double (the step filter stores
    // tau = h_crit for a step seen by too few cells; that must stay below lethal).
    EXPECT_NEAR(geometric_cost(0.0f, 0.0f, 0.2f, c), 0.2, 1e-6);
    EXPECT_NEAR(geometric_cost(0.0f, 0.1f, 0.0f, c), 0.3, 1e-6);
    EXPECT_NEAR(geometric_cost(0.5f, 0.0f, 0.0f, c), 0.5, 1e-6);
}

TEST(GeometricCost, UnknownPropertiesGiveUnknownUnlessAKnownOneIsLethal) {
    const GeometricConfig c = config();
    EXPECT_TRUE(std::isnan(geometric_cost(kNaN, 0.0f, 0.0f, c)));
    EXPECT_TRUE(std::isnan(geometric_cost(0.1f, 0.0f, kNaN, c)));
    EXPECT_EQ(geometric_cost(kNaN, kNaN, 0.5f, c), 1.0f);
}

TEST(GeometricTraversability, AddsTheFourLayersOnARamp) {
    GridMap map = geometry_test::plane(10.0, 0.0, 4.0, 0.1);
    GeometricConfig c = config();
    c.critical_step = 0.5;  // a 10 deg ramp rises 0.018 m per cell: the step layer sees the ramp
    compute_geometric_traversability(map, c);
    for (const char* name : {"slope", "roughness", "step_height", "geometric_cost"}) EXPECT_TRUE(map.has_layer(name));
    const double s = 10 * M_PI / 180;
    EXPECT_NEAR(map.at("slope", {20, 20}), s, 1e-5);
    EXPECT_NEAR(map.at("roughness", {20, 20}), 0.0, 1e-4);
    // step: max - min over a 3 x 3 window of a ramp = 2 cells x 0.1 m x tan(10 deg), below tau.
    const double step = 0.2 * std::tan(s);
    EXPECT_NEAR(map.at("step_height", {20, 20}), step, 1e-4);
    EXPECT_NEAR(map.at("geometric_cost", {20, 20}), 0.5 * s / 0.5 + 0.2 * step / 0.5, 1e-4);
    EXPECT_TRUE(std::isnan(map.at("geometric_cost", {0, 0})));  // corner: no plane fit
}

TEST(GeometricTraversability, AStepIsNotASlopeBesideIt) {
    // A 0.5 m ledge at x = 0 (docs/lethal.md, rules 2 and 3). Plane fit 5 x 5 (radius 0.3 m). Only
    // the two columns whose 3 x 3 window holds both levels are lethal (step 0.5, N = 14 >= 12).
    // One column further out the plane over 5 columns [0 0 0 0 0.5] has gradient 1 (45 deg > 0.5 rad)
    // and residuals [0.1 0 -0.1 -0.2 0.2] (std 0.14 > 0.1): both over their limits, but the cell's own
    // 3 x 3 range is 0 and a lethal step lies in its window, so they count at their limits:
    // t_g = 0.5 + 0.3 + 0.2 x 0 = 0.8, costly, not lethal. Two columns out the window is flat: 0.
    const GridMap flat_then_high = geometry_test::map_of(4.0, 0.1, [](double x, double) { return x < 0 ? 0.0 : 0.5; });
    GridMap map = flat_then_high;
    compute_geometric_traversability(map, config());
    const int edge = index_of(map.geometry(), {0.0, 0.0})->col;  // first high column (x = 0)
    const int row = 20;
    EXPECT_FLOAT_EQ(map.at("geometric_cost", {row, edge - 1}), 1.0f);
    EXPECT_FLOAT_EQ(map.at("geometric_cost", {row, edge}), 1.0f);
    for (int col : {edge - 2, edge + 1}) {
        EXPECT_NEAR(map.at("slope", {row, col}), M_PI / 4, 1e-4) << "col " << col;  // the layer keeps it
        EXPECT_NEAR(map.at("geometric_cost", {row, col}), 0.8, 1e-6) << "col " << col;
    }
    EXPECT_NEAR(map.at("geometric_cost", {row, edge - 3}), 0.0, 1e-6);
    EXPECT_NEAR(map.at("geometric_cost", {row, edge + 2}), 0.0, 1e-6);
}

TEST(GeometricTraversability, RefusesBadInput) {
    GridMap map({2.0, 2.0}, 0.1, {0.0, 0.0});
    EXPECT_THROW(compute_geometric_traversability(map, config()), std::invalid_argument);  // no elevation
    map.add_layer("elevation", 0.0f);
    auto refused = [&](auto&& change) {
        GeometricConfig c = config();
        change(c);
        EXPECT_THROW(compute_geometric_traversability(map, c), std::invalid_argument);
    };
    refused([](GeometricConfig& c) { c.critical_slope = 0; });
    refused([](GeometricConfig& c) { c.critical_slope = 2.0; });
    refused([](GeometricConfig& c) { c.critical_roughness = -0.1; });
    refused([](GeometricConfig& c) { c.critical_step = 0; });
    refused([](GeometricConfig& c) { c.weight_step = 0.1; });  // sum 0.9
    refused([](GeometricConfig& c) { c.weight_slope = -0.5; c.weight_roughness = 1.3; });
    refused([](GeometricConfig& c) { c.plane_fit_radius = 0; });
    refused([](GeometricConfig& c) { c.step_first_radius = -1; });
    refused([](GeometricConfig& c) { c.step_second_radius = std::nan(""); });
    refused([](GeometricConfig& c) { c.step_critical_cells = 0; });
    refused([](GeometricConfig& c) { c.min_valid_fraction = 0; });
    compute_geometric_traversability(map, config());  // a flat map: cost 0 inside
    EXPECT_FLOAT_EQ(map.at("geometric_cost", {10, 10}), 0.0f);
}
