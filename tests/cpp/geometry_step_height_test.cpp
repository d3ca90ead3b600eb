// Step height: a known step, an isolated spike (second-window support count) and unknown cells.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_maps.hpp"
#include "hybridtrav/geometric_traversability.hpp"
#include "hybridtrav/step_height.hpp"

using namespace hybridtrav;
using geometry_test::map_of;

TEST(StepHeight, AStepOf20cmReads20cmAlongItsEdge) {
    const GridMap map = map_of(4.0, 0.05, [](double x, double) { return x < 0 ? 1.0 : 1.2; });
    const int edge = index_of(map.geometry(), {0.0, 0.0})->col;  // first high column; edge - 1 is low
    LayerMatrix step;
    // Count height above the step: no correction. Only the two columns whose 3 x 3 wheel window holds
    // both levels read 0.2 (docs/lethal.md, rule 2); the flat ground beside them reads 0, however
    // close (the second window no longer spreads the step 3 more cells out).
    compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.3, 12}, step);
    EXPECT_NEAR(step(30, edge - 1), 0.2, 1e-6);
    EXPECT_NEAR(step(30, edge), 0.2, 1e-6);
    EXPECT_NEAR(step(30, edge - 2), 0.0, 1e-6);
    EXPECT_NEAR(step(30, edge + 1), 0.0, 1e-6);
    EXPECT_NEAR(step(0, edge), 0.2, 1e-6);       // map edge: the clipped window still sees the step
    // Count height below the step: an edge cell's 7 x 7 second window holds both edge columns over
    // 7 rows (N = 14 >= 12) and keeps 0.2; on the map's first row it holds 4 rows (N = 8): supported
    // 0.2 x 8 / 12 = 0.133 < tau, so it reads tau = 0.15. Beside the edge: 0.
    compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.15, 12}, step);
    EXPECT_NEAR(step(30, edge - 1), 0.2, 1e-6);
    EXPECT_NEAR(step(30, edge), 0.2, 1e-6);
    EXPECT_NEAR(step(30, edge - 2), 0.0, 1e-6);
    EXPECT_NEAR(step(30, edge + 1), 0.0, 1e-6);
    EXPECT_NEAR(step(0, edge), 0.15, 1e-6);
}

TEST(StepHeight, AnIsolatedSpikeIsDownWeighted) {
    // 2 x 2 m at 0.1 m; one cell 0.5 m high. First window 3 x 3: the 9 cells around it see dh = 0.5,
    // and every one of them has all 9 in its 7 x 7 second window (N = 9).
    GridMap map = map_of(2.0, 0.1, [](double, double) { return 0.0; });
    map.set("elevation", {10, 10}, 0.5f);
    StepWindows w{1, 3, 0.2, 12};
    LayerMatrix step;
    compute_step_height(map.layer("elevation"), w, step);
    EXPECT_NEAR(step(10, 10), 0.5 * 9 / 12, 1e-6);  // N = 9 of n_crit = 12 -> 0.375
    EXPECT_NEAR(step(11, 11), 0.5 * 9 / 12, 1e-6);  // a corner of the spike's wheel window: the same
    EXPECT_NEAR(step(10, 12), 0.0, 1e-6);           // its own 3 x 3 window misses the spike
    StepWindows strict{1, 3, 0.2, 9};
    compute_step_height(map.layer("elevation"), strict, step);
    EXPECT_NEAR(step(10, 10), 0.5, 1e-6);           // n_crit = 9: fully supported
    EXPECT_NEAR(step(9, 9), 0.5, 1e-6);
}

TEST(StepHeight, UnknownCellsStayUnknownAndAreIgnoredByNeighbours) {
    GridMap map = map_of(2.0, 0.1, [](double, double) { return 0.0; });
    map.set("elevation", {5, 5}, std::numeric_limits<float>::quiet_NaN());
    LayerMatrix step;
    compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.2, 12}, step);
    EXPECT_TRUE(std::isnan(step(5, 5)));
    EXPECT_NEAR(step(5, 6), 0.0, 1e-6);
    EXPECT_THROW(compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.0, 12}, step), std::invalid_argument);
    EXPECT_THROW(compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.2, 0}, step), std::invalid_argument);
}

namespace {

/// 5 rows x 6 columns at 0.1 m: a 0.25 m step between columns 2 and 3 seen as a real map sees it.
/// Columns 0-1 at 0.0 and 4-5 at 0.25 m; the two edge cells hold points of both levels, so their
/// elevations (cell means) are 0.08 and 0.17 while the heights at their centres are 0.0 and 0.25.
void mixed_edge(LayerMatrix& elevation, LayerMatrix& centre) {
    elevation = LayerMatrix::Zero(5, 6);
    elevation.rightCols(2).setConstant(0.25f);
    elevation.col(2).setConstant(0.08f);
    elevation.col(3).setConstant(0.17f);
    centre = elevation;
    centre.col(2).setConstant(0.0f);
    centre.col(3).setConstant(0.25f);
}

}  // namespace

TEST(StepHeight, CentreHeightsReadAStepThatCellMeansMix) {
    LayerMatrix elevation, centre, step;
    mixed_edge(elevation, centre);
    const StepWindows windows{1, 3, 0.2, 1};
    // Elevations only: the edge cells' windows span 0.17 - 0.0 = 0.17 and 0.25 - 0.08 = 0.17.
    compute_step_height(elevation, windows, step);
    EXPECT_NEAR(step(2, 2), 0.17f, 1e-6);
    EXPECT_NEAR(step(2, 3), 0.17f, 1e-6);
    // With the centre heights: 0.25 - 0.0 = 0.25 on both edge cells; beside them the larger of the
    // two ranges: column 1, elevations 0.0 .. 0.08 (centres 0.0 .. 0.0), column 4, 0.17 .. 0.25.
    compute_step_height(elevation, centre, windows, step);
    EXPECT_NEAR(step(2, 2), 0.25f, 1e-6);
    EXPECT_NEAR(step(2, 3), 0.25f, 1e-6);
    EXPECT_NEAR(step(2, 1), 0.08f, 1e-6);
    EXPECT_NEAR(step(2, 4), 0.08f, 1e-6);
    EXPECT_NEAR(step(2, 0), 0.0f, 1e-6);
}

TEST(StepHeight, UnknownCentreHeightsFallBackToTheElevation) {
    LayerMatrix elevation, centre, step, plain;
    mixed_edge(elevation, centre);
    centre.setConstant(std::numeric_limits<float>::quiet_NaN());
    const StepWindows windows{1, 3, 0.2, 1};
    compute_step_height(elevation, centre, windows, step);
    compute_step_height(elevation, windows, plain);
    EXPECT_TRUE(step.isApprox(plain));
    // An unknown elevation stays unknown, whatever its centre says.
    mixed_edge(elevation, centre);
    elevation(2, 2) = std::numeric_limits<float>::quiet_NaN();
    compute_step_height(elevation, centre, windows, step);
    EXPECT_TRUE(std::isnan(step(2, 2)));
    // Its neighbour's window still holds the low level in rows 1 and 3 of column 2: 0.25 - 0.0.
    EXPECT_NEAR(step(2, 3), 0.25f, 1e-6);
}

TEST(StepHeight, CentreHeightsOfAnotherShapeAreRefused) {
    LayerMatrix elevation, centre, step;
    mixed_edge(elevation, centre);
    const LayerMatrix wrong = LayerMatrix::Zero(4, 6);
    EXPECT_THROW(compute_step_height(elevation, wrong, StepWindows{1, 3, 0.2, 1}, step), std::invalid_argument);
}

TEST(StepHeight, TheGeometricFilterReadsTheMappersCentreHeights) {
    // A 1 x 1 m map at 0.1 m whose two edge columns (x = 0.0, 0.1) hold mixed cells as above.
    GridMap map = geometry_test::map_of(1.0, 0.1, [](double x, double) {
        return x < -0.05 ? 0.0 : x < 0.05 ? 0.08 : x < 0.15 ? 0.17 : 0.25;
    });
    const int low = index_of(map.geometry(), {0.0, 0.0})->col, row = index_of(map.geometry(), {0.0, 0.0})->row;
    GeometricConfig config;  // slope and roughness limits out of reach: the step alone decides
    config.step_critical_cells = 1;
    config.critical_slope = 1.5;
    config.critical_roughness = 1.0;
    compute_geometric_traversability(map, config);
    EXPECT_NEAR(map.at("step_height", {row, low}), 0.17f, 1e-6);  // 0.17 - 0.0: below h_crit 0.2
    EXPECT_LT(map.at("geometric_cost", {row, low}), 1.0f);
    map.add_layer("centre_height");
    map.layer("centre_height") = map.layer("elevation");
    map.layer("centre_height").col(low).setConstant(0.0f);
    map.layer("centre_height").col(low + 1).setConstant(0.25f);
    compute_geometric_traversability(map, config);
    EXPECT_NEAR(map.at("step_height", {row, low}), 0.25f, 1e-6);
    EXPECT_EQ(map.at("geometric_cost", {row, low}), 1.0f);
}
