// Elevation mapper, piece by piece, with numbers worked out by hand: noise models, the rotation
// term, Kalman fusion, the gate, multi-height adoption, the variance floor, motion update, bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "hybridtrav/elevation_mapper.hpp"

using namespace hybridtrav;

namespace {

/// 2 m x 2 m at 0.5 m, laser with a purely range-dependent noise, no slope prior, no clean-up.
MapperConfig small_config(double range_sigma = 0.1) {
    MapperConfig c;
    c.length_x = c.length_y = 2.0;
    c.resolution = 0.5;
    c.sensor.type = SensorNoiseType::laser;
    c.sensor.range_sigma = range_sigma;
    c.fusion.slope_prior = 0.0;
    c.cleanup.enabled = false;
    c.preprocessing.min_range = 0.0;
    return c;
}

/// Sensor 3 m above the origin; one point straight below at height z (a vertical beam: u_z = -1).
Eigen::Matrix4d sensor_pose() {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 3) = 0.1;
    T(1, 3) = 0.1;
    T(2, 3) = 3.0;
    return T;
}

IntegrationStats integrate_points(ElevationMapper& m, const std::vector<float>& heights, const Matrix6d* cov = nullptr) {
    std::vector<float> xyz;
    for (float z : heights) xyz.insert(xyz.end(), {0.0f, 0.0f, z - 3.0f});
    return m.integrate(xyz.data(), heights.size(), sensor_pose(), cov, 0.0);
}

float cell(const ElevationMapper& m, const char* layer) {
    const GridMap g = m.snapshot();
    return g.at(layer, *index_of(g.geometry(), {0.1, 0.1}));
}

}  // namespace

TEST(SensorNoise, LaserSplitsRangeAndBeamNoiseByRayDirection) {
    SensorNoiseConfig c;
    c.range_sigma = 0.02;
    c.beam_constant = 0.001;
    c.beam_angle = 0.002;
    const NoiseCoefficients k = make_noise_coefficients(c);
    // Vertical beam: height variance is the range variance.
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::laser>(k, 10.0f, 0.0f, -1.0f).vertical, 0.0004f);
    // Horizontal beam: the lateral sigma 0.001 + 0.002 * 10 = 0.021.
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::laser>(k, 10.0f, 0.0f, 0.0f).vertical, 0.021f * 0.021f);
    // Horizontal trace: horizontal beam -> range^2 + lateral^2; vertical beam -> 2 lateral^2.
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::laser>(k, 10.0f, 0.0f, 0.0f).horizontal, 0.0004f + 0.021f * 0.021f);
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::laser>(k, 10.0f, 0.0f, 1.0f).horizontal, 2 * 0.021f * 0.021f);
}

TEST(SensorNoise, StructuredLightFollowsNguyenModel) {
    SensorNoiseConfig c;
    c.type = SensorNoiseType::structured_light;
    c.normal_a = 0.0012;
    c.normal_b = 0.0019;
    c.normal_c = 0.4;
    c.lateral_factor = 0.001;
    const NoiseCoefficients k = make_noise_coefficients(c);
    // Looking straight down along the optical axis (range = depth = 2, u_z = -1): sigma = a + b (2 - 0.4)^2.
    const float sigma = 0.0012f + 0.0019f * 1.6f * 1.6f;
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::structured_light>(k, 2.0f, 2.0f, -1.0f).vertical, sigma * sigma);
    // Horizontal ray: the lateral sigma 0.001 * depth.
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::structured_light>(k, 2.0f, 2.0f, 0.0f).vertical, 0.002f * 0.002f);
}

TEST(SensorNoise, StereoGrowsWithDepthSquared) {
    SensorNoiseConfig c;
    c.type = SensorNoiseType::stereo;
    c.focal_length_px = 400.0;
    c.baseline = 0.1;
    c.disparity_sigma_px = 0.2;
    c.lateral_factor = 0.0;
    const NoiseCoefficients k = make_noise_coefficients(c);
    // sigma_depth = d^2 * 0.2 / (400 * 0.1) = 0.005 d^2; at d = 4 m: 0.08 m.
    EXPECT_FLOAT_EQ(point_variance<SensorNoiseType::stereo>(k, 4.0f, 4.0f, -1.0f).vertical, 0.08f * 0.08f);
    c.baseline = 0.0;
    EXPECT_THROW(validate_sensor_noise(c), std::invalid_argument);
}

TEST(SensorNoise, NamesRoundTripAndUnknownNamesAreRefused) {
    for (auto t : {SensorNoiseType::perfect, SensorNoiseType::laser, SensorNoiseType::stereo,
                   SensorNoiseType::structured_light}) {
        EXPECT_EQ(parse_sensor_noise_type(to_string(t)), t);
    }
    EXPECT_THROW(parse_sensor_noise_type("sonar"), std::invalid_argument);
}

TEST(ElevationMapper, FirstPointInitialisesThenKalmanFuses) {
    ElevationMapper m(small_config());
    integrate_points(m, {1.0f});
    EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.0f);
    EXPECT_FLOAT_EQ(cell(m, "variance"), 0.01f);
    EXPECT_FLOAT_EQ(cell(m, "horizontal_variance_x"), 0.0625f);  // (0.5 / 2)^2
    // Second scan at 1.1, same variance: d^2 = 0.01 / 0.02 = 0.5 < 6.25 -> mean 1.05, variance 0.005.
    integrate_points(m, {1.1f});
    EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.05f);
    EXPECT_FLOAT_EQ(cell(m, "variance"), 0.005f);
}

TEST(ElevationMapper, HighestSurfaceWinsWithinAScan) {
    ElevationMapper m(small_config());
    // 0.0 and 1.0 in one scan: far apart (d^2 = 1 / 0.02 = 50) -> the higher one wins.
    integrate_points(m, {0.0f, 1.0f});
    EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.0f);
    ElevationMapper n(small_config());
    // Order does not matter: a lower point after a higher one is ignored.
    integrate_points(n, {1.0f, 0.0f});
    EXPECT_FLOAT_EQ(cell(n, "elevation"), 1.0f);
    // Close points of one scan are fused: 1.0 and 1.1 -> 1.05 with variance 0.005.
    ElevationMapper o(small_config());
    integrate_points(o, {1.0f, 1.1f});
    EXPECT_FLOAT_EQ(cell(o, "elevation"), 1.05f);
    EXPECT_FLOAT_EQ(cell(o, "variance"), 0.005f);
}

TEST(ElevationMapper, CellThatKeepsDisagreeingAdoptsTheNewHeight) {
    MapperConfig config = small_config();
    config.fusion.multi_height_noise = 0.001;
    ElevationMapper m(config);
    integrate_points(m, {1.0f});  // h = 1, var = 0.01
    // New scans at 2.0 (var 0.01): each adds max(0.001, 1^2 / (6.25 * 3)) = 0.053333 to the variance.
    const float step = 1.0f / (6.25f * 3.0f);
    float expected = 0.01f;
    for (int k = 0; k < 3; ++k) {
        const auto stats = integrate_points(m, {2.0f});
        expected += step;
        EXPECT_EQ(stats.disagreeing_cells, 1u);
        EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.0f);
        EXPECT_NEAR(cell(m, "variance"), expected, 1e-6);
    }
    // Fourth scan: 1 <= 6.25 * (0.17 + 0.01) -> fused, almost adopting 2.0: 1 + 0.17 / 0.18.
    const auto stats = integrate_points(m, {2.0f});
    EXPECT_EQ(stats.fused_cells, 1u);
    EXPECT_NEAR(cell(m, "elevation"), 1.0f + expected / (expected + 0.01f), 1e-5);
}

TEST(ElevationMapper, PerfectSensorWithZeroCovarianceLeavesNoHoles) {
    MapperConfig config = small_config();
    config.sensor.type = SensorNoiseType::perfect;
    ElevationMapper m(config);
    const Matrix6d zero = Matrix6d::Zero();
    for (int k = 0; k < 3; ++k) integrate_points(m, {1.0f, 1.0f, 1.0f}, &zero);
    EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.0f);
    EXPECT_FLOAT_EQ(cell(m, "variance"), static_cast<float>(config.fusion.min_variance));
    EXPECT_TRUE(std::isfinite(cell(m, "lower_bound")));
}

TEST(ElevationMapper, PitchUncertaintyGrowsWithHorizontalDistance) {
    MapperConfig config = small_config();
    config.sensor.type = SensorNoiseType::perfect;
    config.length_x = config.length_y = 30.0;
    ElevationMapper m(config);
    Matrix6d cov = Matrix6d::Zero();
    cov(4, 4) = 1e-4;  // pitch
    // A point 10 m ahead along x at sensor height: height variance = 1e-4 * 10^2 = 0.01.
    const std::vector<float> xyz{10.0f, 0.0f, 0.0f};
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(2, 3) = 1.0;
    m.integrate(xyz.data(), 1, T, &cov, 0.0);
    GridMap g = m.snapshot();
    EXPECT_FLOAT_EQ(g.at("variance", *index_of(g.geometry(), {10.0, 0.0})), 0.01f);
    // Roll does not move a point on the x axis: the floor remains.
    ElevationMapper n(config);
    cov.setZero();
    cov(3, 3) = 1e-4;
    n.integrate(xyz.data(), 1, T, &cov, 0.0);
    g = n.snapshot();
    EXPECT_FLOAT_EQ(g.at("variance", *index_of(g.geometry(), {10.0, 0.0})), static_cast<float>(config.fusion.min_variance));
}

TEST(ElevationMapper, PreprocessingCountsWhatItDrops) {
    MapperConfig config = small_config();
    config.preprocessing.min_range = 0.5;
    config.preprocessing.max_range = 5.0;
    config.preprocessing.min_height = -2.5;  // relative to the sensor at z = 3: keep z in [0.5, 3.5]
    config.preprocessing.max_height = 0.5;
    ElevationMapper m(config);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<float> xyz{0, 0, -2,    // kept (z = 1)
                                 nan, 0, 0,   // non-finite
                                 0, 0, -0.1f, // too close
                                 0, 0, -9,    // too far
                                 0, 0, -2.8f, // below the band (z = 0.2)
                                 3, 0, 0};    // inside the band, outside the 2 m map
    const auto s = m.integrate(xyz.data(), 6, sensor_pose(), nullptr, 0.0);
    EXPECT_EQ(s.input_points, 6u);
    EXPECT_EQ(s.accepted_points, 1u);
    EXPECT_EQ(s.nonfinite_points, 1u);
    EXPECT_EQ(s.range_rejected, 2u);
    EXPECT_EQ(s.height_rejected, 1u);
    EXPECT_EQ(s.outside_map, 1u);
}

TEST(ElevationMapper, VoxelDownsamplingMergesPointsOfOneVoxel) {
    const std::vector<float> xyz{0.01f, 0.01f, 0.01f, 0.03f, 0.03f, 0.03f, 1.01f, 0.01f, 0.01f};
    const auto out = voxel_downsample(xyz.data(), 3, 0.1);
    ASSERT_EQ(out.size(), 6u);  // two voxels, centroids
    float sx = out[0] + out[3];
    EXPECT_NEAR(sx, 0.02f + 1.01f, 1e-6);
}

TEST(ElevationMapper, BadInputIsRefusedAndLeavesTheMapUnchanged) {
    MapperConfig config = small_config();
    config.preprocessing.drop_nonfinite = false;
    ElevationMapper m(config);
    integrate_points(m, {1.0f});
    const GridMap before = m.snapshot();
    const std::vector<float> xyz{0, 0, -1};
    Eigen::Matrix4d scaled = sensor_pose();
    scaled(0, 0) = 2.0;
    EXPECT_THROW(m.integrate(xyz.data(), 1, scaled, nullptr, 0.0), std::invalid_argument);
    Eigen::Matrix4d nan_pose = sensor_pose();
    nan_pose(0, 3) = std::nan("");
    EXPECT_THROW(m.integrate(xyz.data(), 1, nan_pose, nullptr, 0.0), std::invalid_argument);
    Eigen::Matrix4d bad_row = sensor_pose();
    bad_row(3, 0) = 1.0;
    EXPECT_THROW(m.integrate(xyz.data(), 1, bad_row, nullptr, 0.0), std::invalid_argument);
    Eigen::Matrix4d mirror = sensor_pose();
    mirror(2, 2) = -1.0;
    EXPECT_THROW(m.integrate(xyz.data(), 1, mirror, nullptr, 0.0), std::invalid_argument);
    Matrix6d not_psd = Matrix6d::Identity();
    not_psd(0, 0) = -1.0;
    EXPECT_THROW(m.integrate(xyz.data(), 1, sensor_pose(), &not_psd, 0.0), std::invalid_argument);
    Matrix6d asymmetric = Matrix6d::Identity();
    asymmetric(0, 1) = 0.5;
    EXPECT_THROW(m.integrate(xyz.data(), 1, sensor_pose(), &asymmetric, 0.0), std::invalid_argument);
    EXPECT_THROW(m.predict(not_psd, 0.0), std::invalid_argument);
    EXPECT_THROW(m.integrate(xyz.data(), 1, sensor_pose(), nullptr, std::nan("")), std::invalid_argument);
    const std::vector<float> with_nan{0, 0, -1, 0, std::nanf(""), -1};
    EXPECT_THROW(m.integrate(with_nan.data(), 2, sensor_pose(), nullptr, 0.0), std::invalid_argument);
    const GridMap after = m.snapshot();
    for (const auto& layer : ElevationMapper::layer_names()) {
        const LayerMatrix& a = before.layer(layer);
        const LayerMatrix& b = after.layer(layer);
        EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(float) * a.size()), 0) << layer;
    }
    EXPECT_EQ(m.scan_count(), 1u);
}

TEST(MapperConfig, InvalidFieldsAreNamed) {
    MapperConfig c;
    c.fusion.min_variance = 0.0;
    try {
        c.validate();
        FAIL() << "expected invalid_argument";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("fusion.min_variance"), std::string::npos);
    }
    c = MapperConfig{};
    c.resolution = 0.3;  // 40 m is not a multiple of 0.3 m
    EXPECT_THROW(ElevationMapper{c}, std::invalid_argument);
    c = MapperConfig{};
    c.cleanup.ray_stride = 0;
    EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(ElevationMapper, DepthCameraLookingDownUsesItsAxialNoise) {
    for (const auto type : {SensorNoiseType::structured_light, SensorNoiseType::stereo}) {
        MapperConfig config = small_config();
        config.sensor.type = type;
        config.sensor.normal_a = 0.0012;
        config.sensor.normal_b = 0.0019;
        config.sensor.normal_c = 0.4;
        config.sensor.lateral_factor = 0.0;
        config.sensor.focal_length_px = 400.0;
        config.sensor.baseline = 0.1;
        config.sensor.disparity_sigma_px = 0.2;
        ElevationMapper m(config);
        // Optical frame rotated 180 degrees about x: the camera's z axis points down the map's -z.
        Eigen::Matrix4d T = sensor_pose();
        T(1, 1) = -1.0;
        T(2, 2) = -1.0;
        const std::vector<float> xyz{0.0f, 0.0f, 2.0f};  // 2 m along the optical axis: map z = 1
        m.integrate(xyz.data(), 1, T, nullptr, 0.0);
        const float sigma = type == SensorNoiseType::structured_light ? 0.0012f + 0.0019f * 1.6f * 1.6f
                                                                      : 0.005f * 4.0f;  // d^2 * 0.2 / 40
        EXPECT_FLOAT_EQ(cell(m, "elevation"), 1.0f) << to_string(type);
        EXPECT_FLOAT_EQ(cell(m, "variance"), sigma * sigma) << to_string(type);
    }
}
