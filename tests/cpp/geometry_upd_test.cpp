// UPD on point clouds: planes are even whatever their slope, a ridge is not, and the Fig. 8 point:
// a regular ramp is traversable under UPD but uneven under the roughness index.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_maps.hpp"
#include "hybridtrav/bellone_traversability.hpp"
#include "hybridtrav/upd.hpp"

using namespace hybridtrav;

namespace {
constexpr double kDeg = M_PI / 180.0;

// Points on z = f(x, y) on a regular grid of `step` metres over [-half, half]^2.
template <typename F>
PointMatrix surface(double half, double step, F&& f) {
    const int n = static_cast<int>(std::lround(2 * half / step)) + 1;
    PointMatrix points(n * n, 3);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const double x = -half + i * step, y = -half + j * step;
            points.row(i * n + j) << static_cast<float>(x), static_cast<float>(y), static_cast<float>(f(x, y));
        }
    }
    return points;
}

int nearest(const PointMatrix& points, double x, double y) {
    int best = 0;
    double best_d = 1e30;
    for (int i = 0; i < points.rows(); ++i) {
        const double d = std::hypot(points(i, 0) - x, points(i, 1) - y);
        if (d < best_d) { best_d = d; best = i; }
    }
    return best;
}

UpdConfig config() {
    UpdConfig c;
    c.voxel_size = 0.0;
    c.normal_radius = 0.15;
    c.descriptor_radius = 0.3;
    return c;
}
}  // namespace

TEST(Upd, APlaneIsPerfectlyEvenAndItsInclinationIsTheta) {
    for (double degrees : {0.0, 15.0, 30.0}) {
        const double g = std::tan(degrees * kDeg);
        const UpdResult upd = compute_upd(surface(1.0, 0.05, [&](double x, double) { return -g * x; }), config());
        const int centre = nearest(upd.points, 0.0, 0.0);
        EXPECT_NEAR(upd.zeta(centre), 1.0, 1e-4) << degrees;
        EXPECT_NEAR(upd.theta(centre), degrees * kDeg, 0.2 * kDeg) << degrees;
        EXPECT_GT(upd.normals(centre, 2), 0.0f);  // oriented towards +z
        // pi 0.3^2 / 0.05^2 = 113 points in plan view, fewer on a slope (3-D distances are longer).
        EXPECT_GT(upd.neighbours(centre), 80);
    }
}

TEST(Upd, ARidgeIsUneven) {
    // Two 30 deg faces meeting at x = 0: near the ridge half the normals lean each way, so
    // |sum| / k tends to cos(30 deg) = 0.866 there (normals within the normal radius of the ridge
    // are blended, so it stays above), while far from it the faces are even.
    const double g = std::tan(30 * kDeg);
    const UpdResult upd = compute_upd(surface(1.0, 0.05, [&](double x, double) { return -g * std::abs(x); }), config());
    EXPECT_LT(upd.zeta(nearest(upd.points, 0.0, 0.0)), 0.95);
    EXPECT_GT(upd.zeta(nearest(upd.points, 0.0, 0.0)), 0.86);
    EXPECT_NEAR(upd.zeta(nearest(upd.points, 0.7, 0.0)), 1.0, 1e-4);
    EXPECT_NEAR(upd.theta(nearest(upd.points, 0.0, 0.0)), 0.0, 1 * kDeg);  // the mean surface is level
}

TEST(Upd, RampIsTraversableUnderUpdButUnevenUnderTheRoughnessIndex) {
    // Bellone's Fig. 8: a regular 15 deg ramp. UPD: zeta = 1, theta = 15 deg < theta_max, cost 0.
    // Roughness index over a 1.5 m footprint: B = tan(15 deg) * std of x over 15 cells of 0.1 m
    // = 0.268 * 0.432 = 0.116 m > B_max = 0.05 m, cost 1.
    const double g = std::tan(15 * kDeg);
    BelloneConfig bellone;
    bellone.b_max = 0.05;
    bellone.theta_max = 30 * kDeg;
    bellone.footprint_length = 1.5;
    bellone.footprint_width = 1.5;
    GridMap map = geometry_test::map_of(4.0, 0.1, [&](double x, double) { return g * x; });
    UpdConfig c = config();
    c.voxel_size = 0.05;
    const UpdResult upd = compute_upd(surface(2.0, 0.05, [&](double x, double) { return g * x; }), c);
    rasterize_upd(map, upd, bellone);
    compute_bellone_cost(map, BelloneMethod::roughness_index, bellone);
    EXPECT_NEAR(map.at("upd_zeta", {20, 20}), 1.0, 1e-3);
    EXPECT_NEAR(map.at("upd_theta", {20, 20}), 15 * kDeg, 0.5 * kDeg);
    EXPECT_NEAR(map.at("upd_cost", {20, 20}), 0.0, 1e-3);
    EXPECT_NEAR(map.at("roughness_index", {20, 20}), g * 0.1 * std::sqrt((15.0 * 15.0 - 1) / 12), 1e-4);
    EXPECT_EQ(map.at("roughness_index_cost", {20, 20}), 1.0f);
}

TEST(Upd, RasterisingLeavesCellsWithoutPointsUnknown) {
    GridMap map({4.0, 4.0}, 0.1, {0.0, 0.0});
    const UpdResult upd = compute_upd(surface(0.5, 0.05, [](double, double) { return 0.0; }), config());
    rasterize_upd(map, upd, BelloneConfig{});
    EXPECT_TRUE(std::isnan(map.at("upd_zeta", {0, 0})));
    EXPECT_TRUE(std::isnan(map.at("upd_cost", {0, 0})));
    EXPECT_NEAR(map.at("upd_zeta", {20, 20}), 1.0, 1e-4);
    EXPECT_NEAR(map.at("upd_cost", {20, 20}), 0.0, 1e-4);
}

TEST(Upd, RefusesBadInput) {
    PointMatrix points = surface(0.2, 0.05, [](double, double) { return 0.0; });
    points(3, 1) = std::numeric_limits<float>::quiet_NaN();
    try {
        compute_upd(points, config());
        FAIL() << "a NaN point was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("points[3]"), std::string::npos) << e.what();
    }
    EXPECT_THROW(compute_upd(PointMatrix(0, 3), config()), std::invalid_argument);
    UpdConfig c = config();
    c.descriptor_radius = 0;
    EXPECT_THROW(compute_upd(surface(0.2, 0.05, [](double, double) { return 0.0; }), c), std::invalid_argument);
    c = config();
    c.normal_radius = -1;
    EXPECT_THROW(compute_upd(surface(0.2, 0.05, [](double, double) { return 0.0; }), c), std::invalid_argument);
    c = config();
    c.voxel_size = 1e-4;  // 2^31 voxels over a 2 km cloud
    PointMatrix wide(2, 3);
    wide << -1000, -1000, 0, 1000, 1000, 10;
    EXPECT_THROW(compute_upd(wide, c), std::invalid_argument);
}
