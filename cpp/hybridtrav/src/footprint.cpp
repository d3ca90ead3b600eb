#include "hybridtrav/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hybridtrav {
namespace {

struct CellRange {
    int row_begin, row_end, col_begin, col_end;  // half-open, clipped to the map
};

// Cells whose centres may lie in the axis-aligned box [lo, hi], widened by one cell on each side so
// that rounding in the divisions never drops a boundary cell (the exact tests decide), clipped.
CellRange candidate_cells(const GridGeometry& g, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
    auto first = [&](double v, std::int64_t origin, int size) {
        const double index = std::ceil(v / g.resolution) - static_cast<double>(origin) - 1.0;
        return static_cast<int>(std::clamp(index, 0.0, static_cast<double>(size)));
    };
    auto last = [&](double v, std::int64_t origin, int size) {
        const double index = std::floor(v / g.resolution) - static_cast<double>(origin) + 2.0;
        return static_cast<int>(std::clamp(index, 0.0, static_cast<double>(size)));
    };
    return {first(lo.y(), g.origin.y, g.rows), last(hi.y(), g.origin.y, g.rows),
            first(lo.x(), g.origin.x, g.cols), last(hi.x(), g.origin.x, g.cols)};
}

}  // namespace

std::vector<CellIndex> cells_in_circle(const GridGeometry& geometry, const Eigen::Vector2d& center, double radius) {
    if (!std::isfinite(radius) || radius < 0.0 || !center.allFinite()) {
        throw std::invalid_argument("cells_in_circle needs a finite centre and a finite radius >= 0");
    }
    const Eigen::Vector2d extent(radius, radius);
    const CellRange range = candidate_cells(geometry, center - extent, center + extent);
    std::vector<CellIndex> cells;
    // Distances are taken relative to the circle centre in lattice units, so they stay exact far
    // from the origin (no large coordinates are subtracted).
    const double cx = center.x() / geometry.resolution;
    const double cy = center.y() / geometry.resolution;
    const double r2 = (radius / geometry.resolution) * (radius / geometry.resolution);
    for (int row = range.row_begin; row < range.row_end; ++row) {
        const double dy = static_cast<double>(geometry.origin.y + row) - cy;
        for (int col = range.col_begin; col < range.col_end; ++col) {
            const double dx = static_cast<double>(geometry.origin.x + col) - cx;
            if (dx * dx + dy * dy <= r2 * (1.0 + 1e-12)) {
                cells.push_back({row, col});
            }
        }
    }
    return cells;
}

std::vector<CellIndex> cells_in_polygon(const GridGeometry& geometry, const Polygon& polygon) {
    if (polygon.size() < 3) {
        throw std::invalid_argument("cells_in_polygon needs at least 3 vertices, got " + std::to_string(polygon.size()));
    }
    Eigen::Vector2d lo = polygon.front(), hi = polygon.front();
    for (const auto& vertex : polygon) {
        if (!vertex.allFinite()) {
            throw std::invalid_argument("cells_in_polygon: polygon vertices must be finite");
        }
        lo = lo.cwiseMin(vertex);
        hi = hi.cwiseMax(vertex);
    }
    const CellRange range = candidate_cells(geometry, lo, hi);
    // Vertices relative to the first one, so that the crossing test works on small numbers.
    const Eigen::Vector2d anchor = polygon.front();
    std::vector<Eigen::Vector2d> local;
    local.reserve(polygon.size());
    for (const auto& vertex : polygon) {
        local.push_back(vertex - anchor);
    }
    std::vector<CellIndex> cells;
    for (int row = range.row_begin; row < range.row_end; ++row) {
        const double py = static_cast<double>(geometry.origin.y + row) * geometry.resolution - anchor.y();
        for (int col = range.col_begin; col < range.col_end; ++col) {
            const double px = static_cast<double>(geometry.origin.x + col) * geometry.resolution - anchor.x();
            bool inside = false;
            for (std::size_t i = 0, j = local.size() - 1; i < local.size(); j = i++) {
                const Eigen::Vector2d& a = local[i];
                const Eigen::Vector2d& b = local[j];
                if ((a.y() > py) != (b.y() > py) &&
                    px < (b.x() - a.x()) * (py - a.y()) / (b.y() - a.y()) + a.x()) {
                    inside = !inside;
                }
            }
            if (inside) {
                cells.push_back({row, col});
            }
        }
    }
    return cells;
}

Polygon rectangle_footprint(const Eigen::Vector2d& center, double yaw, double length, double width) {
    if (!(length > 0.0) || !(width > 0.0) || !std::isfinite(length) || !std::isfinite(width) || !std::isfinite(yaw)) {
        throw std::invalid_argument("rectangle_footprint needs a finite yaw and positive finite length and width");
    }
    const Eigen::Vector2d forward(std::cos(yaw), std::sin(yaw));
    const Eigen::Vector2d left(-forward.y(), forward.x());
    const Eigen::Vector2d half_l = 0.5 * length * forward;
    const Eigen::Vector2d half_w = 0.5 * width * left;
    return {center - half_l - half_w, center + half_l - half_w, center + half_l + half_w, center - half_l + half_w};
}

}  // namespace hybridtrav
