// Step height: a known step, an isolated spike (second-window support count) and unknown cells.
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
