// Risk fusion and geometric exceedance in C++: one cell, distributions worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hybridtrav/class_counts.hpp"
#include "hybridtrav/geometric_uncertainty.hpp"
#include "hybridtrav/risk_fusion.hpp"

namespace hybridtrav {
namespace {

GridMap one_cell(float p_geo, float safe) {
    GridMap map(Eigen::Vector2d(1.0, 1.0), 1.0, Eigen::Vector2d(0.5, 0.5));
    map.add_layer("elevation", 0.0f);
    map.add_layer("geometric_lethal_probability", p_geo);
    map.add_layer("geometric_safe_cost", safe);
    return map;
}

RiskFusionConfig grass_and_water() {
    RiskFusionConfig config;
    config.class_ids = {3, 6};         // grass, water
    config.class_costs = {0.1, 1.0};
    config.prior = {0.5, 0.5};
    return config;
}

TEST(RiskFusion, CellSeenOnceIsPulledHalfwayToThePrior) {
    GridMap map = one_cell(0.0f, 0.0f);
    map.add_layer(class_count_layer(3), 1.0f);
    compute_risk(map, map, grass_and_water());
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 0}), 0.75f, 1e-6f);  // (1 + 0.5) / 2
    EXPECT_NEAR(map.at(kExpectedCost, {0, 0}), 0.25f + 0.75f * 0.05f, 1e-6f);
    EXPECT_FLOAT_EQ(map.at(kRiskCost, {0, 0}), 1.0f);  // the worst 10 % is water
}

TEST(RiskFusion, UnseenUnknownGeometryStaysUnknown) {
    GridMap map = one_cell(NAN, NAN);
    compute_risk(map, map, grass_and_water());
    EXPECT_TRUE(std::isnan(map.at(kRiskCost, {0, 0})));
}

TEST(RiskFusion, RefusesAlphaOutsideTheOpenInterval) {
    GridMap map = one_cell(0.0f, 0.0f);
    RiskFusionConfig config = grass_and_water();
    for (double alpha : {0.0, 1.0, -0.5, 2.0}) {
        config.cvar_alpha = alpha;
        EXPECT_THROW(compute_risk(map, map, config), std::invalid_argument);
    }
    config = grass_and_water();
    config.prior = {0.5, 0.4};
    EXPECT_THROW(compute_risk(map, map, config), std::invalid_argument);
}

TEST(GeometricUncertainty, GaussianTail) {
    EXPECT_NEAR(exceed_probability(0.15f, 0.05f, 0.2f), 0.158655f, 1e-5f);  // 1 - Phi(1)
    EXPECT_FLOAT_EQ(exceed_probability(0.25f, 0.0f, 0.2f), 1.0f);
    EXPECT_FLOAT_EQ(exceed_probability(0.0f, 0.01f, 0.2f), 0.0f);
    EXPECT_TRUE(std::isnan(exceed_probability(NAN, 0.1f, 0.2f)));
}

}  // namespace
}  // namespace hybridtrav
