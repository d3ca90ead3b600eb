// Bellone's traversability functions (eqs. 10, 12, 13-14, 17) on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_maps.hpp"
#include "hybridtrav/bellone_traversability.hpp"

using namespace hybridtrav;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
}

TEST(Bellone, CostFromTraversabilityIsTheOneConversion) {
    EXPECT_EQ(cost_from_traversability(1.0f), 0.0f);
    EXPECT_EQ(cost_from_traversability(0.0f), 1.0f);
    EXPECT_FLOAT_EQ(cost_from_traversability(0.25f), 0.75f);
    EXPECT_EQ(cost_from_traversability(1.5f), 0.0f);  // clipped
    EXPECT_TRUE(std::isnan(cost_from_traversability(kNaN)));
}

TEST(Bellone, BinaryAndElevation) {
    EXPECT_EQ(binary_traversability(0.25f, 0.25), 1.0f);  // |z| <= z_max is free
    EXPECT_EQ(binary_traversability(-0.2501f, 0.25), 0.0f);
    EXPECT_TRUE(std::isnan(binary_traversability(kNaN, 0.3)));
    EXPECT_FLOAT_EQ(elevation_traversability(0.15f, 0.3), 0.5f);
    EXPECT_FLOAT_EQ(elevation_traversability(-0.075f, 0.3), 0.75f);
    EXPECT_EQ(elevation_traversability(0.45f, 0.3), 0.0f);  // beyond z_max: clipped at 0
}

TEST(Bellone, ElevationLayersUseTheReferenceHeight) {
    GridMap map = geometry_test::map_of(1.0, 0.1, [](double x, double) { return x < 0 ? 10.0 : 10.15; });
    BelloneConfig c;
    c.z_max = 0.3;
    c.reference_height = 10.0;
    compute_bellone_cost(map, BelloneMethod::binary, c);
    compute_bellone_cost(map, BelloneMethod::elevation, c);
    EXPECT_EQ(map.at("binary_cost", {5, 2}), 0.0f);
    EXPECT_NEAR(map.at("elevation_cost", {5, 2}), 0.0, 1e-6);
    EXPECT_NEAR(map.at("elevation_cost", {5, 7}), 0.5, 1e-4);  // z = 0.15 of 0.3
    c.z_max = 0.1;
    compute_bellone_cost(map, BelloneMethod::binary, c);
    EXPECT_EQ(map.at("binary_cost", {5, 7}), 1.0f);
}

TEST(Bellone, RoughnessIndexOverTheFootprint) {
    // A 3 x 3 footprint (0.3 m at 0.1 m) over heights {0 x 6, 0.3 x 3}: mean 0.1, E z^2 = 0.03,
    // B = sqrt(0.03 - 0.01) = 0.1414; with B_max = 0.2: T = 0.2929, cost 0.7071.
    GridMap map = geometry_test::map_of(1.0, 0.1, [](double, double) { return 0.0; });
    for (int c = 0; c < map.cols(); ++c) {
        for (int r = 6; r < map.rows(); ++r) map.set("elevation", {r, c}, 0.3f);  // around row 5: rows 4-6
    }
    BelloneConfig c;
    c.footprint_length = 0.3;
    c.footprint_width = 0.3;
    c.b_max = 0.2;
    compute_bellone_cost(map, BelloneMethod::roughness_index, c);
    EXPECT_NEAR(map.at("roughness_index", {5, 5}), std::sqrt(0.02), 1e-5);
    EXPECT_NEAR(map.at("roughness_index_cost", {5, 5}), std::sqrt(0.02) / 0.2, 1e-4);
    EXPECT_NEAR(map.at("roughness_index", {2, 5}), 0.0, 1e-6);
    const auto cells = cells_in_polygon(map.geometry(), rectangle_footprint(position_of(map.geometry(), {5, 5}), 0.0, 0.3, 0.3));
    ASSERT_EQ(cells.size(), 9u);
    EXPECT_NEAR(roughness_index(map, "elevation", cells), std::sqrt(0.02), 1e-6);  // the same eq. 13 per pose
}

TEST(Bellone, UpdTraversabilityIsZetaGatedByInclination) {
    EXPECT_FLOAT_EQ(upd_traversability(1.0f, 0.1f, 0.0, 0.5), 1.0f);   // even: traversable
    EXPECT_FLOAT_EQ(upd_traversability(0.8f, 0.1f, 0.0, 0.5), 0.8f);
    EXPECT_FLOAT_EQ(upd_traversability(0.95f, 0.1f, 0.9, 0.5), 0.5f);  // rescaled above zeta_min
    EXPECT_EQ(upd_traversability(0.85f, 0.1f, 0.9, 0.5), 0.0f);
    EXPECT_EQ(upd_traversability(1.0f, 0.6f, 0.0, 0.5), 0.0f);          // too steep
    EXPECT_TRUE(std::isnan(upd_traversability(kNaN, 0.1f, 0.0, 0.5)));
}

TEST(Bellone, RefusesBadInput) {
    GridMap map({1.0, 1.0}, 0.1, {0.0, 0.0});
    BelloneConfig c;
    EXPECT_THROW(compute_bellone_cost(map, BelloneMethod::elevation, c), std::invalid_argument);  // no elevation
    EXPECT_THROW(compute_bellone_cost(map, BelloneMethod::upd, c), std::invalid_argument);        // no upd layers
    map.add_layer("elevation", 0.0f);
    c.z_max = 0;
    EXPECT_THROW(compute_bellone_cost(map, BelloneMethod::binary, c), std::invalid_argument);
    c = BelloneConfig{};
    c.b_max = -1;
    EXPECT_THROW(compute_bellone_cost(map, BelloneMethod::roughness_index, c), std::invalid_argument);
    EXPECT_THROW(bellone_method_from_name("fuzzy"), std::invalid_argument);
    EXPECT_EQ(bellone_method_from_name("roughness_index"), BelloneMethod::roughness_index);
}
