// The height at a cell's centre (centre_height / centre_offset layers): the point nearest to the
// centre among those of the cell's surface, whatever the surface's own height; numbers by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hybridtrav/elevation_mapper.hpp"

using namespace hybridtrav;

namespace {

/// 2 m x 2 m at 0.5 m (cell centres on multiples of 0.5 m: the test cell is [-0.25, 0.25)^2 around
/// the origin), laser with 0.1 m range noise, no slope prior, no clean-up; sensor 3 m above (0.1, 0.1).
MapperConfig config() {
    MapperConfig c;
    c.length_x = c.length_y = 2.0;
    c.resolution = 0.5;
    c.sensor.type = SensorNoiseType::laser;
    c.sensor.range_sigma = 0.1;
    c.fusion.slope_prior = 0.0;
    c.cleanup.enabled = false;
    c.preprocessing.min_range = 0.0;
    return c;
}

/// One scan of map-frame points (x, y, z).
void scan(ElevationMapper& m, const std::vector<Eigen::Vector3f>& points) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T(0, 3) = 0.1;
    T(1, 3) = 0.1;
    T(2, 3) = 3.0;
    std::vector<float> xyz;
    for (const auto& p : points) xyz.insert(xyz.end(), {p.x() - 0.1f, p.y() - 0.1f, p.z() - 3.0f});
    m.integrate(xyz.data(), points.size(), T, nullptr, 0.0);
}

float cell(const ElevationMapper& m, const char* layer) {
    const GridMap g = m.snapshot();
    return g.at(layer, *index_of(g.geometry(), {0.0, 0.0}));
}

}  // namespace

TEST(ElevationMapperCentre, TheLayersAreAmongTheMappersLayers) {
    const auto& names = ElevationMapper::layer_names();
    EXPECT_NE(std::find(names.begin(), names.end(), "centre_height"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "centre_offset"), names.end());
}

TEST(ElevationMapperCentre, ThePointNearestTheCentreGivesTheCentreHeight) {
    ElevationMapper m(config());
    // A step's edge inside one cell: 1.0 m at (-0.2, -0.2), 0.28 m from the centre; 0.6 m at
    // (0.05, -0.05), 0.0707 m from it; 1.05 m at (0.2, 0.2), 0.28 m. The near-vertical
    // beams have about 0.01 m^2 of height variance each: 1.0 and 0.6 are 0.4 m apart, d^2 = 0.16 /
    // 0.02 = 8 > 6.25, so the higher surface wins and 1.05 fuses with it (1.025); the lower point is
    // no part of the surface but is the nearest to the centre: the centre is at 0.6.
    scan(m, {{-0.2f, -0.2f, 1.0f}, {0.05f, -0.05f, 0.6f}, {0.2f, 0.2f, 1.05f}});
    EXPECT_NEAR(cell(m, "elevation"), 1.025f, 1e-3);
    EXPECT_NEAR(cell(m, "centre_height"), 0.6f, 1e-5);
    EXPECT_NEAR(cell(m, "centre_offset"), 0.0707f, 1e-4);  // sqrt(0.05^2 + 0.05^2)
    // A later scan of the same surface with a point nearer the centre (0.0141 m): it replaces it.
    scan(m, {{0.01f, -0.01f, 1.0f}});
    EXPECT_NEAR(cell(m, "centre_height"), 1.0f, 1e-5);
    EXPECT_NEAR(cell(m, "centre_offset"), 0.0141f, 1e-4);
    // One farther from the centre (0.1 m) does not.
    scan(m, {{0.0f, 0.1f, 1.02f}});
    EXPECT_NEAR(cell(m, "centre_height"), 1.0f, 1e-5);
}

TEST(ElevationMapperCentre, AScanThatDisagreesWithTheSurfaceLeavesTheCentreAlone) {
    ElevationMapper m(config());
    scan(m, {{0.01f, -0.01f, 1.0f}});
    // 1.5 m above the stored surface, d^2 = 2.25 / 0.02 >> 6.25: the cell only inflates its variance.
    scan(m, {{0.0f, 0.0f, 2.5f}});
    EXPECT_NEAR(cell(m, "elevation"), 1.0f, 1e-5);
    EXPECT_NEAR(cell(m, "centre_height"), 1.0f, 1e-5);
}
