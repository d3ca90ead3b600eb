#pragma once
// Test-only synthetic world for the elevation mapper: analytic rolling terrain plus an optional box,
// and a ray caster with an OS1-64-like beam pattern and Gaussian range noise. Independent of the
// mapper's code so that the tests compare against ground truth, not against themselves.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

namespace world {

struct Box {
    double x0, x1, y0, y1, top;  ///< footprint [x0, x1] x [y0, y1], solid from below the terrain up to `top`
    bool contains_xy(double x, double y, double margin = 0.0) const {
        return x >= x0 - margin && x <= x1 + margin && y >= y0 - margin && y <= y1 + margin;
    }
};

/// Gentle sinusoidal hills: amplitude 0.25 m, wavelengths 12 m and 9 m (max slope about 0.2).
inline double terrain(double x, double y) {
    return 0.15 * std::sin(2.0 * M_PI * x / 12.0) + 0.10 * std::cos(2.0 * M_PI * y / 9.0);
}

struct World {
    std::optional<Box> box;

    double height(double x, double y) const {
        if (box && box->contains_xy(x, y)) return std::max(terrain(x, y), box->top);
        return terrain(x, y);
    }

    /// First hit of the ray origin + t * direction (unit), t in (0, max_range]; nothing when it misses.
    std::optional<double> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
        double best = std::numeric_limits<double>::infinity();
        if (box) {
            // Slab test against the box solid from z = -10 to top.
            double t0 = 0.0, t1 = max_range;
            const double lo[3] = {box->x0, box->y0, -10.0}, hi[3] = {box->x1, box->y1, box->top};
            bool hit = true;
            for (int k = 0; k < 3 && hit; ++k) {
                if (std::fabs(direction[k]) < 1e-12) {
                    hit = origin[k] >= lo[k] && origin[k] <= hi[k];
                    continue;
                }
                double a = (lo[k] - origin[k]) / direction[k], b = (hi[k] - origin[k]) / direction[k];
                if (a > b) std::swap(a, b);
                t0 = std::max(t0, a);
                t1 = std::min(t1, b);
                hit = t0 <= t1;
            }
            if (hit && t0 > 0.0) best = t0;
        }
        if (direction.z() < 0.0) {
            // Terrain: march from where the ray drops below the highest possible terrain (0.25 m),
            // then bisect the sign change of z - terrain(x, y).
            double t = std::max(0.0, (origin.z() - 0.26) / -direction.z());
            const double step = 0.05;
            auto above = [&](double s) {
                const Eigen::Vector3d p = origin + s * direction;
                return p.z() - terrain(p.x(), p.y());
            };
            double previous = t;
            while (t < std::min(best, max_range)) {
                if (above(t) < 0.0) {
                    double a = previous, b = t;
                    for (int i = 0; i < 30; ++i) {
                        const double m = 0.5 * (a + b);
                        (above(m) < 0.0 ? b : a) = m;
                    }
                    best = std::min(best, 0.5 * (a + b));
                    break;
                }
                previous = t;
                t += step;
            }
        }
        if (best <= max_range) return best;
        return std::nullopt;
    }
};

/// An OS1-64-like scan (64 beams over +-16.6 degrees, `columns` azimuths) from a level sensor at
/// `position` with heading `yaw`, in the sensor frame; misses are NaN rows (as an organised cloud).
inline std::vector<float> scan(const World& w, const Eigen::Vector3d& position, double yaw, std::mt19937& rng,
                               double range_sigma = 0.02, int columns = 1024, double max_range = 30.0) {
    std::normal_distribution<double> noise(0.0, range_sigma);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    std::vector<float> out;
    out.reserve(static_cast<std::size_t>(64 * columns * 3));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int beam = 0; beam < 64; ++beam) {
        const double elevation = (16.6 - 33.2 * beam / 63.0) * M_PI / 180.0;
        for (int column = 0; column < columns; ++column) {
            const double azimuth = 2.0 * M_PI * (column + 0.5 * (beam % 2)) / columns;
            const Eigen::Vector3d d_sensor(std::cos(elevation) * std::cos(azimuth),
                                           std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
            const auto hit = w.cast(position, R * d_sensor, max_range);
            if (!hit) {
                out.insert(out.end(), {nan, nan, nan});
                continue;
            }
            const Eigen::Vector3d p = (*hit + noise(rng)) * d_sensor;
            out.insert(out.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
        }
    }
    return out;
}

inline Eigen::Matrix4d pose(const Eigen::Vector3d& position, double yaw) {
    Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
    T.topLeftCorner<3, 3>() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.topRightCorner<3, 1>() = position;
    return T;
}

}  // namespace world
