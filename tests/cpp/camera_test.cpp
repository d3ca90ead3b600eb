// PinholeCamera: hand-computed projections, the pixel convention, the fold radius, scaling, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "hybridtrav/camera.hpp"

using hybridtrav::Distortion;
using hybridtrav::PinholeCamera;

namespace {

Eigen::Matrix3d make_K(double fx, double fy, double cx, double cy) {
    Eigen::Matrix3d K;
    K << fx, 0, cx, 0, fy, cy, 0, 0, 1;
    return K;
}

const PinholeCamera kCamera(make_K(500, 400, 320, 240), 640, 480);

}  // namespace

TEST(PinholeCamera, ProjectsByHand) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(kCamera.project({1.0, 0.5, 5.0}, uv));
    EXPECT_DOUBLE_EQ(uv.x(), 500 * 0.2 + 320);  // 420
    EXPECT_DOUBLE_EQ(uv.y(), 400 * 0.1 + 240);  // 280
    ASSERT_TRUE(kCamera.project({0.0, 0.0, 2.0}, uv));
    EXPECT_DOUBLE_EQ(uv.x(), 320);
    EXPECT_DOUBLE_EQ(uv.y(), 240);
}

TEST(PinholeCamera, BehindAndOutside) {
    Eigen::Vector2d uv(-7, -7);
    EXPECT_FALSE(kCamera.project({0, 0, -1}, uv));
    EXPECT_FALSE(kCamera.project({0, 0, 0}, uv));
    EXPECT_DOUBLE_EQ(uv.x(), -7);  // untouched when not projectable
    EXPECT_TRUE(kCamera.project_to_plane({10, 0, 1}, uv));
    EXPECT_DOUBLE_EQ(uv.x(), 5320);
    EXPECT_FALSE(kCamera.project({10, 0, 1}, uv));
}

TEST(PinholeCamera, PixelCentreConvention) {
    // (0, 0) is the centre of the first pixel: the image spans [-0.5, width - 0.5).
    EXPECT_TRUE(kCamera.in_image({-0.5, -0.5}));
    EXPECT_FALSE(kCamera.in_image({-0.5001, 0}));
    EXPECT_TRUE(kCamera.in_image({639.4999, 479.4999}));
    EXPECT_FALSE(kCamera.in_image({639.5, 0}));
    EXPECT_FALSE(kCamera.in_image({0, 479.5}));
}

TEST(PinholeCamera, DistortionByHand) {
    Distortion d;
    d.k1 = 0.1;
    d.p1 = 0.01;
    d.p2 = 0.02;
    const PinholeCamera camera(make_K(500, 400, 320, 240), 640, 480, d);
    Eigen::Vector2d uv;
    ASSERT_TRUE(camera.project({0.2, 0.1, 1.0}, uv));
    // r2 = 0.05, radial = 1.005; xd = 0.201 + 0.0004 + 0.0026 = 0.204; yd = 0.1005 + 0.0007 + 0.0008 = 0.102
    EXPECT_NEAR(uv.x(), 500 * 0.204 + 320, 1e-9);
    EXPECT_NEAR(uv.y(), 400 * 0.102 + 240, 1e-9);
    EXPECT_TRUE(std::isinf(kCamera.max_radius_squared()));
}

TEST(PinholeCamera, FoldRadiusOfTheRellisLens) {
    Distortion d;
    d.k1 = -0.134313;
    d.k2 = -0.025905;
    d.p1 = 0.002181;
    d.p2 = 0.00084;
    const PinholeCamera camera(make_K(2813.643275, 2808.326079, 969.285772, 624.049972), 1920, 1200, d);
    // 1 + 3 k1 s + 5 k2 s^2 = 0  ->  s = (0.402939 - sqrt(0.402939^2 + 4 * 0.129525)) / (-2 * 0.129525)
    EXPECT_NEAR(camera.max_radius_squared(), 1.628878, 1e-5);
    Eigen::Vector2d uv;
    EXPECT_TRUE(camera.project_to_plane({1.2, 0.0, 1.0}, uv));
    // 1.5 rad off-axis ratio: the polynomial would fold it back into the image; refused.
    EXPECT_FALSE(camera.project_to_plane({1.5, 0.0, 1.0}, uv));
}

TEST(PinholeCamera, ScaledKeepsPixelCentresAligned) {
    const PinholeCamera full(make_K(2813.643275, 2808.326079, 969.285772, 624.049972), 1920, 1200);
    const PinholeCamera small = full.scaled(640, 400);
    EXPECT_EQ(small.width(), 640);
    EXPECT_EQ(small.height(), 400);
    EXPECT_DOUBLE_EQ(small.fx(), 2813.643275 / 3);
    EXPECT_DOUBLE_EQ(small.fy(), 2808.326079 / 3);
    EXPECT_DOUBLE_EQ(small.cx(), (969.285772 + 0.5) / 3 - 0.5);
    EXPECT_DOUBLE_EQ(small.cy(), (624.049972 + 0.5) / 3 - 0.5);
    // Full-resolution pixels 0, 1, 2 are small pixel 0: centre 1 (full) <-> centre 0 (small).
    Eigen::Vector2d a, b;
    const Eigen::Vector3d p(0.3, -0.2, 4.0);
    ASSERT_TRUE(full.project(p, a));
    ASSERT_TRUE(small.project(p, b));
    EXPECT_NEAR(b.x(), (a.x() + 0.5) / 3 - 0.5, 1e-9);
    EXPECT_NEAR(b.y(), (a.y() + 0.5) / 3 - 0.5, 1e-9);
    EXPECT_THROW(full.scaled(0, 400), std::invalid_argument);
}

TEST(PinholeCamera, RefusesBadIntrinsics) {
    EXPECT_THROW(PinholeCamera(make_K(0, 400, 320, 240), 640, 480), std::invalid_argument);   // not invertible
    EXPECT_THROW(PinholeCamera(make_K(500, -1, 320, 240), 640, 480), std::invalid_argument);
    EXPECT_THROW(PinholeCamera(make_K(NAN, 400, 320, 240), 640, 480), std::invalid_argument);
    Eigen::Matrix3d skewed = make_K(500, 400, 320, 240);
    skewed(0, 1) = 1.0;
    EXPECT_THROW(PinholeCamera(skewed, 640, 480), std::invalid_argument);
    Eigen::Matrix3d bottom = make_K(500, 400, 320, 240);
    bottom(2, 2) = 2.0;
    EXPECT_THROW(PinholeCamera(bottom, 640, 480), std::invalid_argument);
    EXPECT_THROW(PinholeCamera(make_K(500, 400, 320, 240), 0, 480), std::invalid_argument);
    Distortion bad;
    bad.k2 = INFINITY;
    EXPECT_THROW(PinholeCamera(make_K(500, 400, 320, 240), 640, 480, bad), std::invalid_argument);
    try {
        PinholeCamera(make_K(0, 400, 320, 240), 640, 480);
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("not invertible"), std::string::npos) << e.what();
    }
}
