#pragma once
// Hand-made cost maps and shared checks for the lattice planner tests.
#include <gtest/gtest.h>

#include <cmath>

#include "hybridtrav/footprint_check.hpp"
#include "hybridtrav/lattice_planner.hpp"

namespace lattice_test {

using namespace hybridtrav;

/// A cost layer "cost" at 0.1 m, `fill` everywhere.
inline GridMap open_map(double length_x, double length_y, const Eigen::Vector2d& center, float fill = 0.0f) {
    GridMap map({length_x, length_y}, 0.1, center);
    map.add_layer("cost", fill);
    return map;
}

/// Set every cell whose centre lies in [x0, x1] x [y0, y1] to `value` (1 = lethal).
inline void paint(GridMap& map, double x0, double x1, double y0, double y1, float value = 1.0f) {
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const Eigen::Vector2d p = position_of(map.geometry(), {r, c});
            if (p.x() >= x0 - 1e-9 && p.x() <= x1 + 1e-9 && p.y() >= y0 - 1e-9 && p.y() <= y1 + 1e-9) {
                map.set("cost", {r, c}, value);
            }
        }
    }
}

/// A 1.55 x 0.55 m robot (long and narrow, so orientation matters), turning radius 1 m.
inline LatticePlannerSettings narrow_robot() {
    LatticePlannerSettings s;
    s.footprint_length = 1.55;
    s.footprint_width = 0.55;
    s.min_turning_radius = 1.0;
    s.cost_weight = 0.0;
    return s;
}

/// Every pose of a successful plan: no lethal cell under the exact footprint (footprint_check.hpp,
/// evaluated at the world pose), consecutive poses at most one cell apart.
inline void expect_path_safe(const GridMap& map, const PlanResult& result, const LatticePlannerSettings& s) {
    ASSERT_TRUE(result.ok()) << result.message;
    ASSERT_GE(result.poses.rows(), 1);
    FootprintCheckConfig config;
    config.unknown_policy = s.unknown_policy;
    config.unknown_cost = s.unknown_cost;
    config.max_unknown_fraction = s.max_unknown_fraction;
    config.lethal_cost = s.lethal_cost;
    const Footprint footprint = Footprint::rectangle(s.footprint_length, s.footprint_width);
    for (Eigen::Index i = 0; i < result.poses.rows(); ++i) {
        const Eigen::Vector3d pose = result.poses.row(i).transpose();
        const FootprintCheckResult check = check_footprint(map, "cost", pose, footprint, config);
        EXPECT_FALSE(check.lethal) << "pose " << i << " (" << pose.transpose() << "): " << check.reason;
        if (i > 0) {
            const double step = (result.poses.row(i).head<2>() - result.poses.row(i - 1).head<2>()).norm();
            EXPECT_LE(step, map.resolution() * (1 + 1e-9)) << "between poses " << i - 1 << " and " << i;
        }
    }
}

}  // namespace lattice_test
