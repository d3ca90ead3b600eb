// Slope and roughness from moment-table plane fits: known planes, known noise, holes and edges.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "geometry_test_maps.hpp"
#include "hybridtrav/plane_fit.hpp"

using namespace hybridtrav;
using geometry_test::map_of;
using geometry_test::plane;

namespace {
constexpr double kDeg = M_PI / 180.0;

void fit(const GridMap& map, double radius, LayerMatrix& slope, LayerMatrix& roughness, double fraction = 0.5) {
    fit_local_planes(map.layer("elevation"), map.resolution(), window_half_width(radius, map.resolution()), fraction,
                     slope, roughness);
}
}  // namespace

TEST(PlaneFit, WindowHalfWidthMatchesTheDiscArea) {
    EXPECT_EQ(window_half_width(0.3, 0.1), 2);   // side sqrt(pi) 3 = 5.3 cells -> 5
    EXPECT_EQ(window_half_width(1.0, 0.05), 17); // 35.4 cells -> 35
    EXPECT_EQ(window_half_width(0.2, 0.05), 3);  // 7.1 -> 7
    EXPECT_EQ(window_half_width(0.01, 0.1), 1);  // never below a 3 x 3 window
    EXPECT_THROW(window_half_width(0.0, 0.1), std::invalid_argument);
    EXPECT_THROW(window_half_width(-1.0, 0.1), std::invalid_argument);
    EXPECT_EQ(min_valid_cells(2, 0.5), 13);      // half of 25, rounded up
    EXPECT_EQ(min_valid_cells(1, 0.1), 3);       // a plane needs 3 points
}

TEST(PlaneFit, KnownPlanesGiveTheirSlopeEverywhere) {
    for (double degrees : {0.0, 10.0, 30.0, 45.0}) {
        const GridMap map = plane(degrees);
        LayerMatrix slope, roughness;
        fit(map, 0.3, slope, roughness);
        double worst = 0;
        for (int r = 0; r < map.rows(); ++r) {
            for (int c = 0; c < map.cols(); ++c) {
                if (std::isnan(slope(r, c))) continue;
                worst = std::max(worst, std::abs(slope(r, c) - degrees * kDeg));
                EXPECT_NEAR(roughness(r, c), 0.0, 1e-4);
            }
        }
        EXPECT_LT(worst, 0.5 * kDeg) << degrees;
        EXPECT_NEAR(slope(20, 20), degrees * kDeg, 1e-5) << degrees;  // exact plane: exact up to float
    }
}

TEST(PlaneFit, NoiseOfKnownSigmaGivesThatRoughness) {
    // 35 x 35 windows (radius 1 m at 0.05 m): a sample std over n - 3 = 1222 dof has a relative
    // spread of 1 / sqrt(2 * 1222) = 2 %, so each cell lies within 10 % (5 spreads) and the median
    // within 3 %. On a 30 deg plane the vertical noise is sigma cos(30 deg) from the plane.
    const double sigma = 0.02;
    for (double degrees : {0.0, 30.0}) {
        std::mt19937 rng(42);
        std::normal_distribution<double> noise(0.0, sigma);
        const double g = std::tan(degrees * kDeg);
        const GridMap map = map_of(6.0, 0.05, [&](double x, double) { return g * x + noise(rng); });
        LayerMatrix slope, roughness;
        fit(map, 1.0, slope, roughness);
        const double expected = sigma * std::cos(degrees * kDeg);
        std::vector<float> values;
        for (int r = 17; r < map.rows() - 17; ++r) {
            for (int c = 17; c < map.cols() - 17; ++c) {
                EXPECT_NEAR(roughness(r, c), expected, 0.10 * expected);
                values.push_back(roughness(r, c));
            }
        }
        std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
        EXPECT_NEAR(values[values.size() / 2], expected, 0.03 * expected) << degrees;
        EXPECT_NEAR(slope(60, 60), degrees * kDeg, 0.5 * kDeg);
    }
}

TEST(PlaneFit, UnknownCellsStayUnknownAndHolesDoNotBiasTheFit) {
    GridMap map = plane(30.0);
    for (int r = 18; r <= 22; ++r) {
        for (int c = 18; c <= 22; ++c) map.set("elevation", {r, c}, std::numeric_limits<float>::quiet_NaN());
    }
    LayerMatrix slope, roughness;
    fit(map, 0.3, slope, roughness);  // 5 x 5 windows, at least 13 valid cells
    EXPECT_TRUE(std::isnan(slope(20, 20)));      // the hole itself stays unknown
    EXPECT_TRUE(std::isnan(roughness(20, 20)));
    EXPECT_NEAR(slope(17, 20), 30 * kDeg, 1e-5);  // next to the hole: 15 of 25 valid -> fitted
    EXPECT_NEAR(slope(23, 23), 30 * kDeg, 1e-5);  // diagonal to the hole: 21 of 25 valid
}

TEST(PlaneFit, MapEdgesCountAsUnknown) {
    const GridMap map = plane(10.0);
    LayerMatrix slope, roughness;
    fit(map, 0.3, slope, roughness);
    EXPECT_TRUE(std::isnan(slope(0, 0)));             // corner: 3 x 3 = 9 of 25 < 13
    EXPECT_TRUE(std::isnan(slope(1, 0)));             // 4 x 3 = 12 < 13
    EXPECT_NEAR(slope(0, 20), 10 * kDeg, 1e-5);       // edge: 3 x 5 = 15 >= 13
    EXPECT_NEAR(slope(1, 1), 10 * kDeg, 1e-5);        // 4 x 4 = 16
    LayerMatrix loose_slope, loose_roughness;
    fit(map, 0.3, loose_slope, loose_roughness, 0.3);  // 8 cells needed: the corner gets a fit
    EXPECT_NEAR(loose_slope(0, 0), 10 * kDeg, 1e-5);
}

TEST(PlaneFit, CollinearCellsGiveNoFit) {
    PlaneMoments m;
    for (int i = 0; i < 5; ++i) m += PlaneMoments::of_point(i, 2.0, 0.1 * i);
    EXPECT_FALSE(fit_plane(m, 0.1).valid);
    m += PlaneMoments::of_point(0, 3.0, 0.0);
    const PlaneFit f = fit_plane(m, 0.1);
    ASSERT_TRUE(f.valid);
    EXPECT_NEAR(f.gradient_x, 1.0, 1e-12);  // 0.1 m per cell over 0.1 m cells
    EXPECT_NEAR(f.gradient_y, 0.0, 1e-12);
    EXPECT_NEAR(f.slope, M_PI / 4, 1e-6);  // float atan
}

TEST(PlaneFit, FarFromTheOriginAndHighAboveSeaLevelGivesTheSameSlope) {
    // Heights of 2000 m: the tables subtract the mean height, so float elevations are the only limit.
    const GridMap map = map_of(4.0, 0.1, [](double x, double) { return 2000.0 + std::tan(20 * kDeg) * x; });
    LayerMatrix slope, roughness;
    fit(map, 0.5, slope, roughness);
    EXPECT_NEAR(slope(20, 20), 20 * kDeg, 1e-3);
    EXPECT_LT(roughness(20, 20), 1e-3);  // float quantisation of 2000 m is 0.12 mm
}
