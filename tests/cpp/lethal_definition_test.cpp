// The lethal definition's geometric uncertainty in the core (LethalEvent::kDefinition) and its
// vectorised normal tail, against values worked out by hand (docs/risk.md section 2b).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "hybridtrav/gaussian_tail_rows.hpp"
#include "hybridtrav/geometric_traversability.hpp"
#include "hybridtrav/geometric_uncertainty.hpp"

namespace hybridtrav {
namespace {


constexpr double kDeg = 3.14159265358979323846 / 180.0;

double q(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }  // P(X > z), X ~ N(0, 1)

// The Warthog's geometric limits at 0.1 m: h_crit 0.2 m over a 3 x 3 wheel window, s_crit 0.5236 rad
// over one-sided differences of 4 cells (the 9 x 9 plane fit's half-width).
GeometricUncertaintyConfig definition(double share) {
    GeometricUncertaintyConfig config;
    config.geometry.plane_fit_radius = 0.5;
    config.lethal_event = LethalEvent::kDefinition;
    config.step_ground_share = share;
    return config;
}

// elevation(r, c) from `height`, sigma everywhere, bounds -/+ 2 sigma; the filter's layers computed.
template <typename Height>
GridMap terrain(int rows, int cols, float sigma, Height height, const GeometricConfig& geometry) {
    GridMap map(Eigen::Vector2d(cols * 0.1, rows * 0.1), 0.1, Eigen::Vector2d(0.0, 0.0));
    for (const char* name : {"elevation", "variance", "lower_bound", "upper_bound"}) map.add_layer(name);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const float z = height(r, c);
            map.set("elevation", {r, c}, z);
            map.set("variance", {r, c}, sigma * sigma);
            map.set("lower_bound", {r, c}, z - 2.0f * sigma);
            map.set("upper_bound", {r, c}, z + 2.0f * sigma);
        }
    }
    compute_geometric_traversability(map, geometry);
    return map;
}

TEST(GaussianTailRow, WithinFourTenMillionthsOfTheExactTailOnADenseSweep) {
    std::vector<float> z;
    for (int i = -100000; i <= 100000; ++i) z.push_back(static_cast<float>(i) * 1e-4f);  // [-10, 10]
    z.push_back(NAN);
    std::vector<float> q_row(z.size());
    gaussian_upper_tail_row(z.data(), q_row.data(), static_cast<int>(z.size()));
    double worst = 0.0;
    for (std::size_t i = 0; i + 1 < z.size(); ++i) worst = std::max(worst, std::abs(q_row[i] - q(z[i])));
    EXPECT_LT(worst, 4e-7);  // measured 2.9e-7 (float rounding of the A & S polynomial near Q = 0.5)
    EXPECT_GT(worst, 1e-9);  // (it is an approximation: a test that cannot fail would say nothing)
    EXPECT_EQ(q_row[0], 1.0f);        // z = -10
    EXPECT_EQ(q_row[z.size() - 2], 0.0f);  // z = 10
    EXPECT_TRUE(std::isnan(q_row.back()));
}

TEST(LethalDefinition, ALedgeIsLethalOnlyWhereTheWheelWindowHoldsBothLevels) {
    const GeometricUncertaintyConfig config = definition(1.0);
    GridMap map = terrain(20, 30, 0.001f, [](int, int c) { return c >= 15 ? 0.5f : 0.0f; }, config.geometry);
    compute_geometric_uncertainty(map, config);
    for (int c = 10; c < 20; ++c) {  // only columns 14 and 15 hold both levels in their 3 x 3 window
        const float expected = (c == 14 || c == 15) ? 1.0f : 0.0f;
        EXPECT_EQ(map.at(kStepExceedProbability, {10, c}), expected) << c;
        EXPECT_EQ(map.at(kSlopeExceedProbability, {10, c}), 0.0f) << c;  // one-sided differences disagree: level
        EXPECT_EQ(map.at(kGeometricLethalProbability, {10, c}), expected) << c;
    }
    GridMap shared = terrain(20, 30, 0.001f, [](int, int c) { return c >= 15 ? 0.5f : 0.0f; }, config.geometry);
    compute_geometric_uncertainty(shared, definition(0.52));  // only 52 % of such steps are the ground's
    EXPECT_FLOAT_EQ(shared.at(kGeometricLethalProbability, {10, 14}), 0.52f);
}

TEST(LethalDefinition, AStepBelowTheLimitWhoseUpperBoundIsAbove) {
    const GeometricUncertaintyConfig config = definition(1.0);
    GridMap map = terrain(9, 9, 0.05f, [](int, int c) { return c >= 5 ? 0.15f : 0.0f; }, config.geometry);
    compute_geometric_uncertainty(map, config);
    // range 0.15 m, upper bound 0.25 - (-0.10) = 0.35 m: sd = 0.2 / (2 sqrt 2) = 0.0707, P = Q(0.707) = 0.2398
    const double sd = 0.2 / (2.0 * std::sqrt(2.0));
    EXPECT_NEAR(map.at(kStepExceedProbability, {4, 4}), q(0.05 / sd), 1e-6);
    EXPECT_NEAR(q(0.05 / sd), 0.2398, 1e-4);
    EXPECT_NEAR(map.at(kStepExceedProbability, {4, 1}), q(0.2 / sd), 1e-6);  // one level: range 0
}

TEST(LethalDefinition, ANoisyInclineNearTheLimitCombinesSlopeAndStepWithoutRoughness) {
    // 25 deg, sigma 5 cm. Slope: one-sided differences over 0.4 m, variance 2 * 0.0025 / 0.16 per
    // axis, |g| = tan 25 = 0.46631: P_s = Q((tan 0.5236 - 0.46631) / 0.17678) = 0.2649. Step: the
    // wheel window rises 0.2 tan 25 = 0.0933 m, its bounds 4 sigma more: P = Q(1.5096) = 0.0656, times
    // g = 0.52. P_lethal = 1 - (1 - 0.2649)(1 - 0.0341) = 0.2899.
    const GeometricUncertaintyConfig config = definition(0.52);
    const float rise = static_cast<float>(0.1 * std::tan(25.0 * kDeg));
    GridMap map = terrain(20, 20, 0.05f, [rise](int, int c) { return c * rise; }, config.geometry);
    compute_geometric_uncertainty(map, config);
    const double t25 = std::tan(25.0 * kDeg), p_slope = q((std::tan(0.5236) - t25) / std::sqrt(2 * 0.0025 / 0.16));
    const double p_step = 0.52 * q((0.2 - 0.2 * t25) / (0.2 / (2.0 * std::sqrt(2.0))));
    EXPECT_NEAR(p_slope, 0.2649, 1e-4);
    EXPECT_NEAR(p_step, 0.0341, 1e-4);
    EXPECT_NEAR(map.at(kSlopeExceedProbability, {10, 10}), p_slope, 2e-6);
    EXPECT_NEAR(map.at(kStepExceedProbability, {10, 10}), p_step, 1e-6);
    EXPECT_NEAR(map.at(kGeometricLethalProbability, {10, 10}), 1.0 - (1.0 - p_slope) * (1.0 - p_step), 2e-6);
}

TEST(LethalDefinition, TheStepReadsTheCentreHeightsAsTheCostLayerDoes) {
    // Across a step's edge the elevations are means over both levels: here they rise 0.1 m (under
    // h_crit = 0.2 m) where the centre heights rise 0.25 m. sigma 2 cm, bounds -/+ 2 sigma. At column 14
    // the wheel window (columns 13-15) holds both levels: the cost layer's step is the centre heights'
    // 0.25 m (docs/lethal.md fix 6), and so is the risk's, with the spread of the elevations' range
    // under the bounds: u1 - r1 = 4 sigma, sd = 4 sigma / (2 sqrt 2) = 0.028284 m, P = Q((0.2 - 0.25) /
    // sd) = Q(-1.7678) = 0.96145. The elevations alone: Q(0.1 / sd) = Q(3.5355) = 2.03e-4. The slope's
    // one-sided differences disagree (0 behind, 0.25 ahead): level, P_slope = 0, P_lethal = P_step.
    const GeometricUncertaintyConfig config = definition(1.0);
    const auto rise = [](int, int c) { return c >= 15 ? 0.1f : 0.0f; };
    GridMap plain = terrain(20, 30, 0.02f, rise, config.geometry);
    GridMap centred = plain;
    centred.add_layer("centre_height");
    for (int r = 0; r < 20; ++r) {
        for (int c = 0; c < 30; ++c) centred.set("centre_height", {r, c}, c >= 15 ? 0.25f : 0.0f);
    }
    GridMap fallback = centred;  // an unknown centre height stands for its elevation
    for (int r = 0; r < 20; ++r) fallback.set("centre_height", {r, 15}, NAN);
    for (GridMap* map : {&plain, &centred, &fallback}) {
        compute_geometric_traversability(*map, config.geometry);
        compute_geometric_uncertainty(*map, config);
    }
    const double sd = 4.0 * 0.02 / (2.0 * std::sqrt(2.0));
    EXPECT_NEAR(q((0.2 - 0.25) / sd), 0.96145, 1e-5);
    EXPECT_NEAR(q(0.1 / sd), 2.03e-4, 1e-6);
    EXPECT_EQ(centred.at("step_height", {10, 14}), 0.25f);  // eq. 5's step
    EXPECT_NEAR(centred.at(kStepExceedProbability, {10, 14}), q((0.2 - 0.25) / sd), 1e-5);
    EXPECT_NEAR(centred.at(kGeometricLethalProbability, {10, 14}), q((0.2 - 0.25) / sd), 1e-5);
    EXPECT_NEAR(centred.at(kStepExceedProbability, {10, 12}), 0.0, 1e-9);  // one level in the window
    EXPECT_EQ(plain.at("step_height", {10, 14}), 0.1f);
    EXPECT_NEAR(plain.at(kStepExceedProbability, {10, 14}), q(0.1 / sd), 1e-6);
    // column 14 with column 15's centre heights unknown: 0, 0 and the elevation 0.1 m
    EXPECT_NEAR(fallback.at(kStepExceedProbability, {10, 14}), q(0.1 / sd), 1e-6);
    EXPECT_NEAR(fallback.at(kStepExceedProbability, {10, 16}), q((0.2 - 0.15) / sd), 1e-5);  // 0.1, 0.25, 0.25
}

TEST(LethalDefinition, KeepsTheFiltersKnownCellsRoughnessAndSafeCost) {
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0.0f, 0.03f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const GeometricUncertaintyConfig config = definition(0.52);
    const auto height = [&](int r, int c) {
        return unit(rng) < 0.1f ? NAN : 0.3f * std::sin(c / 7.0f) * std::cos(r / 5.0f) + noise(rng);
    };
    GridMap filter = terrain(60, 70, 0.03f, height, config.geometry);
    GridMap defined = filter;
    GeometricUncertaintyConfig windows = config;
    windows.lethal_event = LethalEvent::kFilterWindows;
    compute_geometric_uncertainty(filter, windows);
    compute_geometric_uncertainty(defined, config);
    int differ = 0;
    for (int r = 0; r < 60; ++r) {
        for (int c = 0; c < 70; ++c) {
            const float a = filter.at(kGeometricLethalProbability, {r, c}), b = defined.at(kGeometricLethalProbability, {r, c});
            EXPECT_EQ(std::isnan(a), std::isnan(b)) << r << "," << c;
            differ += (a != b && !std::isnan(a)) ? 1 : 0;
            for (const char* same : {kRoughnessExceedProbability, kGeometricSafeCost}) {
                const float x = filter.at(same, {r, c}), y = defined.at(same, {r, c});
                EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << same;
            }
        }
    }
    EXPECT_GT(differ, 100);  // and the event itself is another one
}

TEST(LethalDefinition, RefusesAGroundShareOutsideZeroToOne) {
    GeometricUncertaintyConfig config = definition(1.0);
    GridMap map = terrain(9, 9, 0.01f, [](int, int) { return 0.0f; }, config.geometry);
    for (double share : {0.0, -0.1, 1.5, static_cast<double>(NAN)}) {
        config.step_ground_share = share;
        EXPECT_THROW(compute_geometric_uncertainty(map, config), std::invalid_argument) << share;
    }
}

}  // namespace
}  // namespace hybridtrav
