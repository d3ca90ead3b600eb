// Step height: a known step, an isolated spike (second-window correction) and unknown cells.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry_test_maps.hpp"
#include "hybridtrav/step_height.hpp"

using namespace hybridtrav;
using geometry_test::map_of;

TEST(StepHeight, AStepOf20cmReads20cmAlongItsEdge) {
    const GridMap map = map_of(4.0, 0.05, [](double x, double) { return x < 0 ? 1.0 : 1.2; });
    const int edge = index_of(map.geometry(), {0.0, 0.0})->col;  // first high column; edge - 1 is low
    LayerMatrix step;
    // Count height above the step: no correction; dh = 0.2 in cols 39-40, dilated by h2 = 3.
    compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.3, 12}, step);
    for (int c = edge - 4; c <= edge + 3; ++c) EXPECT_NEAR(step(30, c), 0.2, 0.01) << "col " << c;
    EXPECT_NEAR(step(30, edge - 5), 0.0, 1e-6);  // h1 + h2 = 4 cells away and beyond: flat
    EXPECT_NEAR(step(30, edge + 4), 0.0, 1e-6);
    EXPECT_NEAR(step(0, edge), 0.2, 1e-6);       // map edge: the clipped window still sees the step
    // Count height below the step: cells whose 7 x 7 window holds both edge columns (N = 14 >= 12)
    // keep 0.2; one column (N = 7) or the map edge (N = 2 x 4 = 8) fall back to tau = 0.15.
    compute_step_height(map.layer("elevation"), StepWindows{1, 3, 0.15, 12}, step);
    for (int c = edge - 3; c <= edge + 2; ++c) EXPECT_NEAR(step(30, c), 0.2, 0.01) << "col " << c;
    EXPECT_NEAR(step(30, edge - 4), 0.15, 1e-6);
    EXPECT_NEAR(step(30, edge + 3), 0.15, 1e-6);
    EXPECT_NEAR(step(0, edge), 0.15, 1e-6);
}

TEST(StepHeight, AnIsolatedSpikeIsDownWeighted) {
    // 2 x 2 m at 0.1 m; one cell 0.5 m high. First window 3 x 3: 9 cells see dh = 0.5.
    GridMap map = map_of(2.0, 0.1, [](double, double) { return 0.0; });
    map.set("elevation", {10, 10}, 0.5f);
    StepWindows w{1, 3, 0.2, 12};
    LayerMatrix step;
    compute_step_height(map.layer("elevation"), w, step);
    EXPECT_NEAR(step(10, 10), 0.5 * 9 / 12, 1e-6);  // N = 9 of n_crit = 12 -> 0.375
    EXPECT_NEAR(step(10, 14), 0.2, 1e-6);           // N = 3: 0.125 < tau, floored at tau
    EXPECT_NEAR(step(10, 15), 0.0, 1e-6);           // no dh > 0 in the second window
    StepWindows strict{1, 3, 0.2, 9};
    compute_step_height(map.layer("elevation"), strict, step);
    EXPECT_NEAR(step(10, 10), 0.5, 1e-6);           // n_crit = 9: fully supported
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
