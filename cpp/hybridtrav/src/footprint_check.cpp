// Footprint safety check on a cost layer (see footprint_check.hpp for the unknown-cell policy).
#include "hybridtrav/footprint_check.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace hybridtrav {
namespace {

bool finite_polygon(const Polygon& polygon) {
    return std::all_of(polygon.begin(), polygon.end(), [](const Eigen::Vector2d& v) { return v.allFinite(); });
}

// The cells of the world lattice under the footprint, as a geometry that covers its bounding box
// (so that cells beyond the map edge are counted too), plus the cells themselves.
std::vector<CellIndex> lattice_cells(const GridGeometry& map, const Footprint& footprint, const Eigen::Vector3d& pose,
                                     GridGeometry& cover) {
    const Eigen::Vector2d center = pose.head<2>();
    Polygon polygon;
    if (footprint.shape == Footprint::Shape::rectangle) {
        polygon = rectangle_footprint(center, pose.z(), footprint.length, footprint.width);
    } else if (footprint.shape == Footprint::Shape::polygon) {
        const Eigen::Rotation2Dd rotation(pose.z());
        for (const auto& v : footprint.vertices) polygon.push_back(center + rotation * v);
    }
    Eigen::Vector2d low = center, high = center;
    if (footprint.shape == Footprint::Shape::circle) {
        low.array() -= footprint.radius;
        high.array() += footprint.radius;
    }
    for (const auto& v : polygon) {
        low = low.cwiseMin(v);
        high = high.cwiseMax(v);
    }
    const double r = map.resolution;
    cover.resolution = r;
    cover.origin = {lattice_index_of(low.x(), r) - 1, lattice_index_of(low.y(), r) - 1};
    cover.cols = static_cast<int>(lattice_index_of(high.x(), r) + 1 - cover.origin.x + 1);
    cover.rows = static_cast<int>(lattice_index_of(high.y(), r) + 1 - cover.origin.y + 1);
    return footprint.shape == Footprint::Shape::circle ? cells_in_circle(cover, center, footprint.radius)
                                                       : cells_in_polygon(cover, polygon);
}

}  // namespace

UnknownPolicy unknown_policy_from_name(const std::string& name) {
    if (name == "lethal") return UnknownPolicy::lethal;
    if (name == "ignore") return UnknownPolicy::ignore;
    if (name == "fixed_cost") return UnknownPolicy::fixed_cost;
    throw std::invalid_argument("unknown cell policy '" + name + "'; expected 'lethal', 'ignore' or 'fixed_cost'");
}

Footprint Footprint::rectangle(double length, double width) {
    Footprint f;
    f.shape = Shape::rectangle;
    f.length = length;
    f.width = width;
    f.validate();
    return f;
}

Footprint Footprint::circle(double radius) {
    Footprint f;
    f.shape = Shape::circle;
    f.radius = radius;
    f.validate();
    return f;
}

Footprint Footprint::polygon(const Polygon& vertices) {
    Footprint f;
    f.shape = Shape::polygon;
    f.vertices = vertices;
    f.validate();
    return f;
}

void Footprint::validate() const {
    auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    if (shape == Shape::rectangle && !(positive(length) && positive(width))) {
        throw std::invalid_argument("rectangle footprint needs positive length and width, got " +
                                    std::to_string(length) + " x " + std::to_string(width));
    }
    if (shape == Shape::circle && !positive(radius)) {
        throw std::invalid_argument("circle footprint needs a positive radius, got " + std::to_string(radius));
    }
    if (shape == Shape::polygon && (vertices.size() < 3 || !finite_polygon(vertices))) {
        throw std::invalid_argument("polygon footprint needs at least 3 finite vertices, got " +
                                    std::to_string(vertices.size()));
    }
}

void FootprintCheckConfig::validate() const {
    if (!(unknown_cost >= 0 && unknown_cost <= 1)) {
        throw std::invalid_argument("FootprintCheckConfig.unknown_cost must be in [0, 1], got " +
                                    std::to_string(unknown_cost));
    }
    if (!(max_unknown_fraction >= 0 && max_unknown_fraction <= 1)) {
        throw std::invalid_argument("FootprintCheckConfig.max_unknown_fraction must be in [0, 1], got " +
                                    std::to_string(max_unknown_fraction));
    }
    if (!(lethal_cost > 0 && lethal_cost <= 1)) {
        throw std::invalid_argument("FootprintCheckConfig.lethal_cost must be in (0, 1], got " +
                                    std::to_string(lethal_cost));
    }
}

FootprintCheckResult check_footprint(const GridMap& map, const std::string& cost_layer, const Eigen::Vector3d& pose,
                                     const Footprint& footprint, const FootprintCheckConfig& config) {
    if (!map.has_layer(cost_layer)) throw std::invalid_argument("GridMap has no layer '" + cost_layer + "'");
    if (!pose.allFinite()) throw std::invalid_argument("pose (x, y, yaw) must be finite");
    footprint.validate();
    config.validate();
    GridGeometry cover;
    const std::vector<CellIndex> cells = lattice_cells(map.geometry(), footprint, pose, cover);
    const GridGeometry& g = map.geometry();
    FootprintCheckResult result;
    double sum = 0;
    int counted = 0;
    double max_cost = -1;
    bool lethal_cell = false;
    for (const CellIndex& c : cells) {
        const CellIndex local{static_cast<int>(cover.origin.y + c.row - g.origin.y),
                              static_cast<int>(cover.origin.x + c.col - g.origin.x)};
        const float cost = g.contains(local) ? map.at(cost_layer, local) : std::numeric_limits<float>::quiet_NaN();
        ++result.cells;
        double value = cost;
        if (std::isnan(cost)) {
            ++result.unknown_cells;
            if (config.unknown_policy != UnknownPolicy::fixed_cost) continue;
            value = config.unknown_cost;
        }
        lethal_cell = lethal_cell || value >= config.lethal_cost;
        sum += value;
        ++counted;
        max_cost = std::max(max_cost, value);
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.unknown_fraction = result.cells ? static_cast<double>(result.unknown_cells) / result.cells : 1.0;
    result.mean_cost = counted ? sum / counted : nan;
    result.max_cost = counted ? max_cost : nan;
    if (lethal_cell) {
        result.reason = "a cell under the footprint is lethal";
    } else if (config.unknown_policy == UnknownPolicy::lethal && result.unknown_cells > 0) {
        result.reason = "unknown cells under the footprint (policy: lethal)";
    } else if (result.unknown_fraction > config.max_unknown_fraction) {
        result.reason = "unknown fraction " + std::to_string(result.unknown_fraction) + " exceeds " +
                        std::to_string(config.max_unknown_fraction);
    }
    result.lethal = !result.reason.empty();
    return result;
}

}  // namespace hybridtrav
