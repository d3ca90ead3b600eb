#pragma once
// Small synthetic elevation maps shared by the geometry tests.
#include <cmath>
#include <random>

#include "hybridtrav/grid_map.hpp"

namespace geometry_test {

/// A `size` x `size` metre map at `resolution`, centred on (0, 0), with elevation f(x, y).
template <typename F>
hybridtrav::GridMap map_of(double size, double resolution, F&& f) {
    hybridtrav::GridMap map({size, size}, resolution, {0.0, 0.0});
    map.add_layer("elevation");
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const Eigen::Vector2d p = hybridtrav::position_of(map.geometry(), {r, c});
            map.set("elevation", {r, c}, static_cast<float>(f(p.x(), p.y())));
        }
    }
    return map;
}

/// A plane inclined by `degrees` whose steepest ascent points along `heading` (radians).
inline hybridtrav::GridMap plane(double degrees, double heading = 0.3, double size = 4.0, double resolution = 0.1) {
    const double g = std::tan(degrees * M_PI / 180.0);
    return map_of(size, resolution, [&](double x, double y) {
        return 5.0 + g * (std::cos(heading) * x + std::sin(heading) * y);
    });
}

}  // namespace geometry_test
