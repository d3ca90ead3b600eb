// One LatticePlanner shared by several threads (the Python binding releases the GIL): the lazily
// built primitive cache and the searches must not race, and every thread gets the same path.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "lattice_test_maps.hpp"

using namespace hybridtrav;
using namespace lattice_test;

TEST(LatticePlannerConcurrency, ThreadsSharingOnePlannerGetTheSamePath) {
    GridMap map = open_map(12.0, 6.0, {5.0, 0.0}, 0.2f);
    paint(map, 4.0, 4.4, -3.0, 1.0);
    LatticePlannerSettings s = narrow_robot();
    s.cost_weight = 5.0;
    const LatticePlanner planner(s);  // primitives not built yet: the first plans race to build them
    std::vector<PlanResult> results(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < results.size(); ++i) {
        threads.emplace_back([&, i] { results[i] = planner.plan(map, "cost", {0.0, 0.0, 0.0}, {9.0, 0.0}); });
    }
    for (auto& t : threads) t.join();
    for (const PlanResult& r : results) {
        ASSERT_TRUE(r.ok()) << r.message;
        EXPECT_TRUE(r.poses == results[0].poses);
        EXPECT_EQ(r.cost, results[0].cost);
    }
    expect_path_safe(map, results[0], s);
}
