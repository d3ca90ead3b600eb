// Motion update and confidence bounds with hand-computed numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "hybridtrav/confidence_bounds.hpp"
#include "hybridtrav/elevation_mapper.hpp"
#include "hybridtrav/motion_update.hpp"

using namespace hybridtrav;

namespace {

GridMap mapper_layers(double length, double resolution) {
    GridMap g({length, length}, resolution, {0.0, 0.0});
    for (const auto& name : ElevationMapper::layer_names()) g.add_layer(name);
    return g;
}

}  // namespace

TEST(MotionUpdate, ReducesToXyzYawAndClampsShrinkingCovariance) {
    Matrix6d c = Matrix6d::Zero();
    c.diagonal() << 1, 2, 3, 4, 5, 6;
    c(0, 5) = c(5, 0) = 0.5;
    const Eigen::Matrix4d r = reduce_to_xyz_yaw(c);
    EXPECT_EQ(r(0, 0), 1);
    EXPECT_EQ(r(2, 2), 3);
    EXPECT_EQ(r(3, 3), 6);
    EXPECT_EQ(r(0, 3), 0.5);
    // A covariance that shrank adds nothing.
    const Eigen::Matrix4d d = drift_covariance(r, 0.5 * r);
    EXPECT_NEAR(d.cwiseAbs().maxCoeff(), 0.0, 1e-12);
    const Eigen::Matrix4d g = drift_covariance(r, 2.0 * r);
    EXPECT_NEAR((g - r).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(MotionUpdate, YawDriftGrowsHorizontalVarianceWithTheLeverArm) {
    GridMap g = mapper_layers(10.0, 1.0);
    const CellIndex cell = *index_of(g.geometry(), {3.0, 4.0});  // 3 m along x and 4 m along y from the robot
    g.set("elevation", cell, 0.5f);
    g.set("variance", cell, 0.01f);
    g.set("horizontal_variance_x", cell, 0.0f);
    g.set("horizontal_variance_y", cell, 0.0f);
    g.set("horizontal_variance_xy", cell, 0.0f);
    Eigen::Matrix4d drift = Eigen::Matrix4d::Zero();
    drift(2, 2) = 0.002;  // z
    drift(3, 3) = 0.01;   // yaw
    FusionConfig fusion;
    fusion.max_horizontal_variance = 100.0;
    apply_motion_update(g, drift, {0.0, 0.0}, fusion);
    EXPECT_FLOAT_EQ(g.at("variance", cell), 0.012f);
    EXPECT_FLOAT_EQ(g.at("horizontal_variance_x", cell), 0.01f * 16.0f);   // r_y^2 sigma_yaw^2
    EXPECT_FLOAT_EQ(g.at("horizontal_variance_y", cell), 0.01f * 9.0f);    // r_x^2 sigma_yaw^2
    EXPECT_FLOAT_EQ(g.at("horizontal_variance_xy", cell), -0.01f * 12.0f);  // -r_x r_y sigma_yaw^2
    // Unknown cells stay unknown.
    EXPECT_TRUE(std::isnan(g.at("variance", {0, 0})));
    // Capped, never +inf (out of view is not forgotten).
    drift(2, 2) = 1e9;
    apply_motion_update(g, drift, {0.0, 0.0}, fusion);
    EXPECT_FLOAT_EQ(g.at("variance", cell), static_cast<float>(fusion.max_variance));
    EXPECT_FLOAT_EQ(g.at("elevation", cell), 0.5f);
}

TEST(ElevationMapper, PredictUsesTheDriftSinceTheLastCovariance) {
    MapperConfig config;
    config.length_x = config.length_y = 4.0;
    config.resolution = 0.5;
    config.cleanup.enabled = false;
    config.preprocessing.min_range = 0.0;
    config.fusion.slope_prior = 0.0;
    config.sensor.range_sigma = 0.1;
    ElevationMapper m(config);
    const std::vector<float> xyz{0, 0, -1};
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 3) = T(1, 3) = 0.1;
    T(2, 3) = 1.0;
    Matrix6d c = Matrix6d::Zero();
    c(2, 2) = 0.5;
    m.integrate(xyz.data(), 1, T, &c, 0.0);  // the first covariance is the reference: no drift
    auto at = [&](const char* layer) {
        const GridMap g = m.snapshot();
        return g.at(layer, *index_of(g.geometry(), {0.1, 0.1}));
    };
    EXPECT_FLOAT_EQ(at("variance"), 0.01f);
    c(2, 2) = 0.52;
    m.predict(c, 1.0);
    EXPECT_FLOAT_EQ(at("variance"), 0.03f);
    m.predict(c, 2.0);  // no change of covariance, no drift
    EXPECT_FLOAT_EQ(at("variance"), 0.03f);
}

TEST(ConfidenceBounds, LoneCellAndNeighbourhoodEnvelope) {
    GridMap g = mapper_layers(5.0, 1.0);  // 5 x 5 cells
    const CellIndex centre{2, 2};
    g.set("elevation", centre, 1.0f);
    g.set("variance", centre, 0.01f);  // sigma 0.1
    g.set("horizontal_variance_x", centre, 0.01f);
    g.set("horizontal_variance_y", centre, 0.01f);
    g.set("horizontal_variance_xy", centre, 0.0f);
    BoundsConfig config;
    compute_confidence_bounds(g, config);
    // sigma_h = 0.1 m -> radius round(0.2 / 1) = 0: h -/+ 2 sigma.
    EXPECT_FLOAT_EQ(g.at("lower_bound", centre), 0.8f);
    EXPECT_FLOAT_EQ(g.at("upper_bound", centre), 1.2f);
    EXPECT_FLOAT_EQ(g.at("fused_elevation", centre), 1.0f);
    EXPECT_TRUE(std::isnan(g.at("lower_bound", {0, 0})));

    // A neighbour at 3.0 (sigma 0.2) and a horizontal sigma of 0.5 m (radius 1 cell).
    const CellIndex right{2, 3};
    g.set("elevation", right, 3.0f);
    g.set("variance", right, 0.04f);
    g.set("horizontal_variance_x", right, 0.0f);
    g.set("horizontal_variance_y", right, 0.0f);
    g.set("horizontal_variance_xy", right, 0.0f);
    g.set("horizontal_variance_x", centre, 0.25f);
    g.set("horizontal_variance_y", centre, 0.25f);
    compute_confidence_bounds(g, config);
    EXPECT_FLOAT_EQ(g.at("lower_bound", centre), 0.8f);
    EXPECT_FLOAT_EQ(g.at("upper_bound", centre), 3.4f);
    // Weights 1 (itself) and exp(-1 / (2 * 0.25)) = exp(-2) for the neighbour 1 m away.
    const float w = std::exp(-2.0f);
    EXPECT_NEAR(g.at("fused_elevation", centre), (1.0f + 3.0f * w) / (1.0f + w), 1e-6);
    // The neighbour itself is certain horizontally: its own bounds only.
    EXPECT_FLOAT_EQ(g.at("upper_bound", right), 3.4f);
    EXPECT_FLOAT_EQ(g.at("lower_bound", right), 2.6f);
}

TEST(ConfidenceBounds, RegionLeavesOtherCellsAlone) {
    GridMap g = mapper_layers(5.0, 1.0);
    for (int r = 0; r < 5; ++r) {
        for (int c = 0; c < 5; ++c) {
            g.set("elevation", {r, c}, 1.0f);
            g.set("variance", {r, c}, 0.01f);
            g.set("horizontal_variance_x", {r, c}, 0.0f);
            g.set("horizontal_variance_y", {r, c}, 0.0f);
            g.set("horizontal_variance_xy", {r, c}, 0.0f);
        }
    }
    compute_confidence_bounds(g, CellRegion{1, 1, 2, 2}, BoundsConfig{});
    EXPECT_FLOAT_EQ(g.at("lower_bound", {1, 1}), 0.8f);
    EXPECT_FLOAT_EQ(g.at("lower_bound", {2, 2}), 0.8f);
    EXPECT_TRUE(std::isnan(g.at("lower_bound", {0, 0})));
    EXPECT_TRUE(std::isnan(g.at("lower_bound", {3, 3})));
}

TEST(MotionUpdate, SameResultOnAMovedCircularBuffer) {
    // Fill a map, move it (the buffers wrap), and compare the update cell by cell, by world position.
    GridMap a = mapper_layers(6.0, 1.0);
    for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) {
            for (const char* layer : {"elevation", "variance", "horizontal_variance_x", "horizontal_variance_y",
                                      "horizontal_variance_xy"}) {
                a.set(layer, {r, c}, 0.1f * static_cast<float>(r * 6 + c));
            }
        }
    }
    GridMap b = a;
    b.move_to({2.0, -1.0});
    ASSERT_FALSE(b.is_normalized());
    Eigen::Matrix4d drift = Eigen::Matrix4d::Zero();
    drift.diagonal() << 0.01, 0.02, 0.03, 0.004;
    drift(0, 3) = drift(3, 0) = 0.001;
    FusionConfig fusion;
    fusion.max_horizontal_variance = 1e3;
    apply_motion_update(a, drift, {0.5, 0.5}, fusion);
    apply_motion_update(b, drift, {0.5, 0.5}, fusion);
    int compared = 0;
    for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) {
            const Eigen::Vector2d p = position_of(b.geometry(), {r, c});
            const auto in_a = index_of(a.geometry(), p);
            for (const char* layer : {"variance", "horizontal_variance_x", "horizontal_variance_y", "horizontal_variance_xy"}) {
                if (!in_a) {
                    EXPECT_TRUE(std::isnan(b.at(layer, {r, c})));
                    continue;
                }
                EXPECT_FLOAT_EQ(b.at(layer, {r, c}), a.at(layer, *in_a)) << layer << " " << r << "," << c;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 4 * 4 * 5);
}
