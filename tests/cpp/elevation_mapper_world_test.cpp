// The elevation mapper against ground truth: a 10-scan drive over analytic terrain with an OS1-64-like
// sensor and 2 cm range noise; a box that moves away; terrain that leaves the view; map moves; a
// robot 10 km from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "elevation_mapper_world.hpp"
#include "hybridtrav/elevation_mapper.hpp"

using namespace hybridtrav;

namespace {

MapperConfig test_config() {
    MapperConfig c;
    c.length_x = c.length_y = 30.0;
    c.resolution = 0.1;
    c.sensor.type = SensorNoiseType::laser;
    c.sensor.range_sigma = 0.02;  // the simulated noise
    c.preprocessing.max_range = 30.0;
    // The test terrain's slopes are at most 0.08 per axis (about 0.05 rms); the default prior (0.1)
    // is meant for rougher ground.
    c.fusion.slope_prior = 0.07;
    return c;
}

constexpr double kSensorHeight = 1.8;

Eigen::Vector3d sensor_at(double x, double y) { return {x, y, world::terrain(x, y) + kSensorHeight}; }

struct Errors {
    int cells = 0;
    double sum_sq = 0.0;
    int within_2_sigma = 0;
};

/// Errors over known cells whose centre lies on open ground at least `margin` from the box.
Errors ground_errors(const GridMap& map, const world::World& w, double margin) {
    Errors e;
    for (int row = 0; row < map.rows(); ++row) {
        for (int col = 0; col < map.cols(); ++col) {
            const float h = map.at("elevation", {row, col});
            if (std::isnan(h)) continue;
            const Eigen::Vector2d p = position_of(map.geometry(), {row, col});
            if (w.box && w.box->contains_xy(p.x(), p.y(), margin)) continue;
            const double error = h - world::terrain(p.x(), p.y());
            const double sigma = std::sqrt(map.at("variance", {row, col}));
            ++e.cells;
            e.sum_sq += error * error;
            e.within_2_sigma += std::fabs(error) <= 2.0 * sigma;
        }
    }
    return e;
}

}  // namespace

TEST(ElevationMapperWorld, TenScanDriveIsAccurateAndCalibrated) {
    world::World w;
    w.box = world::Box{6.0, 7.0, -0.5, 0.5, 0.8};
    ElevationMapper mapper(test_config());
    std::mt19937 rng(42);
    for (int k = 0; k < 10; ++k) {
        const Eigen::Vector3d s = sensor_at(0.5 * k, 0.0);
        mapper.move_to(s.head<2>());  // robot-centric: the buffers wrap from the second scan on
        const auto points = world::scan(w, s, 0.05 * k, rng);
        mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.05 * k), nullptr, 0.1 * k);
    }
    const GridMap map = mapper.snapshot();
    const Errors e = ground_errors(map, w, 0.3);
    const double rmse = std::sqrt(e.sum_sq / e.cells);
    const double coverage = static_cast<double>(e.within_2_sigma) / e.cells;
    std::cout << "cells " << e.cells << " rmse " << rmse << " share within 2 sigma " << coverage << "\n";
    EXPECT_GT(e.cells, 10000);
    EXPECT_LE(rmse, 0.03);
    EXPECT_GE(coverage, 0.90);
    EXPECT_LE(coverage, 0.98);
    // The box top is mapped (its cells hold ~0.8 m).
    const auto top = index_of(map.geometry(), {6.5, 0.0});
    ASSERT_TRUE(top);
    EXPECT_NEAR(map.at("elevation", *top), 0.8, 0.05);
}

TEST(ElevationMapperWorld, ObstacleThatMovesAwayIsGoneWithinFiveScans) {
    world::World w;
    // Beyond the sensor's blind zone (the lowest beam meets the ground 6.4 m out), so the ground
    // under and behind the box is visible once it has gone.
    w.box = world::Box{8.0, 9.0, -0.5, 0.5, 0.6};
    ElevationMapper mapper(test_config());
    mapper.move_to({2.35, -1.15});  // wrapped buffers: clean-up and fusion index through the wrap
    std::mt19937 rng(3);
    const Eigen::Vector3d s = sensor_at(0.0, 0.0);
    for (int k = 0; k < 5; ++k) {
        const auto points = world::scan(w, s, 0.0, rng);
        mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.0), nullptr, 0.1 * k);
    }
    auto box_cells_high = [&](const GridMap& map) {
        int high = 0;
        for (double x = 8.05; x < 9.0; x += 0.1) {
            for (double y = -0.45; y < 0.5; y += 0.1) {
                const float h = map.at("elevation", *index_of(map.geometry(), {x, y}));
                high += !std::isnan(h) && h > world::terrain(x, y) + 0.2;
            }
        }
        return high;
    };
    ASSERT_GT(box_cells_high(mapper.snapshot()), 10);  // the box's visible top is in the map
    const world::Box old_box = *w.box;
    w.box.reset();  // the obstacle moves away
    int scans_needed = 0;
    for (int k = 1; k <= 5 && scans_needed == 0; ++k) {
        const auto points = world::scan(w, s, 0.0, rng);
        mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.0), nullptr, 1.0 + 0.1 * k);
        const int high = box_cells_high(mapper.snapshot());
        std::cout << "scan " << k << ": " << high << " box cells still high\n";
        if (high == 0) scans_needed = k;
    }
    std::cout << "box gone after " << scans_needed << " scans\n";
    EXPECT_GE(scans_needed, 1);
    EXPECT_LE(scans_needed, 5);
    (void)old_box;
}

TEST(ElevationMapperWorld, OutOfViewTerrainPersistsWithGrowingVariance) {
    MapperConfig config = test_config();
    config.preprocessing.max_range = 8.0;  // a short-range sensor: the start leaves the view
    world::World w;
    ElevationMapper mapper(config);
    std::mt19937 rng(5);
    Matrix6d covariance = Matrix6d::Zero();
    const Eigen::Vector2d probe(-7.0, 0.0);  // seen from the start only
    float h0 = 0.0f, v0 = 0.0f;
    for (int k = 0; k < 12; ++k) {
        const Eigen::Vector3d s = sensor_at(1.0 * k, 0.0);
        covariance.diagonal() << 1e-3 * k, 1e-3 * k, 1e-3 * k, 0.0, 0.0, 1e-4 * k;  // growing drift
        const auto points = world::scan(w, s, 0.0, rng);
        mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.0), &covariance, 0.1 * k);
        if (k == 0) {
            const GridMap first = mapper.snapshot();
            const auto cell = *index_of(first.geometry(), probe);
            h0 = first.at("elevation", cell);
            v0 = first.at("variance", cell);
            ASSERT_FALSE(std::isnan(h0));
        }
    }
    const GridMap map = mapper.snapshot();
    const auto cell = *index_of(map.geometry(), probe);
    EXPECT_EQ(map.at("elevation", cell), h0);  // last estimate kept bit for bit
    // 11 drift steps of 1e-3 m^2 in z each.
    EXPECT_NEAR(map.at("variance", cell), v0 + 11 * 1e-3, 1e-6);
    // x: no yaw lever arm on the robot's own line (y = 0); y: yaw drift 1e-4 rad^2 per step times the
    // squared distance from the robot, which stood at x = k - 1 when step k's drift was applied.
    EXPECT_NEAR(map.at("horizontal_variance_x", cell), 0.0025 + 11 * 1e-3, 1e-6);
    double expected_y = 0.0025;
    for (int k = 1; k <= 11; ++k) expected_y += 1e-3 + 1e-4 * (probe.x() - (k - 1)) * (probe.x() - (k - 1));
    EXPECT_NEAR(map.at("horizontal_variance_y", cell), expected_y, 1e-5);
    EXPECT_TRUE(std::isfinite(map.at("upper_bound", cell)));
}

TEST(ElevationMapperWorld, MovingTheMapKeepsOverlappingCellsBitIdentical) {
    world::World w;
    ElevationMapper mapper(test_config());
    std::mt19937 rng(9);
    const Eigen::Vector3d s = sensor_at(0.0, 0.0);
    const auto points = world::scan(w, s, 0.0, rng);
    mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.0), nullptr, 0.0);
    const GridMap before = mapper.snapshot();
    mapper.move_to({2.34, -1.27});
    const GridMap after = mapper.snapshot();
    const LatticeIndex shift{after.geometry().origin.x - before.geometry().origin.x,
                             after.geometry().origin.y - before.geometry().origin.y};
    ASSERT_EQ(shift.x, 23);
    ASSERT_EQ(shift.y, -13);
    int compared = 0, known = 0;
    for (int row = 0; row < after.rows(); ++row) {
        for (int col = 0; col < after.cols(); ++col) {
            const CellIndex old_cell{row + static_cast<int>(shift.y), col + static_cast<int>(shift.x)};
            for (const auto& layer : ElevationMapper::layer_names()) {
                const float a = after.at(layer, {row, col});
                if (!before.geometry().contains(old_cell)) {
                    EXPECT_TRUE(std::isnan(a));
                    continue;
                }
                const float b = before.at(layer, old_cell);
                EXPECT_EQ(std::memcmp(&a, &b, sizeof(float)), 0) << layer << " at " << row << ", " << col;
                ++compared;
                known += layer == "elevation" && !std::isnan(a);
            }
        }
    }
    EXPECT_GT(known, 5000);
    EXPECT_GT(compared, 0);
}

TEST(ElevationMapperWorld, RobotTenKilometresAwayGetsTheSameCells) {
    // The same relative scene at the origin and 10 km away: the terrain is evaluated relative to the robot.
    world::World w;
    std::mt19937 rng(11);
    const Eigen::Vector3d s(0.3, -0.2, kSensorHeight);
    const auto points = world::scan(w, s, 0.2, rng);
    const Eigen::Vector2d far(10000.0, -7000.0);
    ElevationMapper near_mapper(test_config(), s.head<2>());
    ElevationMapper far_mapper(test_config(), s.head<2>() + far);
    near_mapper.integrate(points.data(), points.size() / 3, world::pose(s, 0.2), nullptr, 0.0);
    const Eigen::Vector3d s_far = s + Eigen::Vector3d(far.x(), far.y(), 0.0);
    far_mapper.integrate(points.data(), points.size() / 3, world::pose(s_far, 0.2), nullptr, 0.0);
    const GridMap a = near_mapper.snapshot(), b = far_mapper.snapshot();
    ASSERT_EQ(b.geometry().origin.x - a.geometry().origin.x, 100000);
    int known = 0, differ = 0;
    for (int row = 0; row < a.rows(); ++row) {
        for (int col = 0; col < a.cols(); ++col) {
            const float ha = a.at("elevation", {row, col}), hb = b.at("elevation", {row, col});
            if (std::isnan(ha) != std::isnan(hb)) {
                ++differ;
                continue;
            }
            if (std::isnan(ha)) continue;
            ++known;
            differ += std::fabs(ha - hb) > 1e-6f ||
                      std::fabs(a.at("variance", {row, col}) - b.at("variance", {row, col})) > 1e-9f;
        }
    }
    EXPECT_GT(known, 5000);
    EXPECT_EQ(differ, 0);
}
