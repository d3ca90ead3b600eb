// Lattice headings and motion primitives (see motion_primitives.hpp for the design).
#include "hybridtrav/motion_primitives.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace hybridtrav {
namespace {

constexpr int kMaxDirectionComponent = 24;  // cells; bounds the shortest straight primitive

// The integer vector (a, b), a >= b >= 0, closest in angle to `alpha` in [0, pi/4]: among those
// within a quarter bin of it the shortest (short vectors give short primitives), else the closest.
Eigen::Vector2i octant_direction(double alpha, double tolerance) {
    Eigen::Vector2i best(1, 0), closest(1, 0);
    double best_norm = std::numeric_limits<double>::infinity(), closest_error = best_norm;
    for (int a = 1; a <= kMaxDirectionComponent; ++a) {
        for (int b = 0; b <= a; ++b) {
            if (std::gcd(a, b) != 1) continue;
            const double error = std::abs(std::atan2(b, a) - alpha);
            const double norm = std::hypot(a, b);
            if (error <= tolerance && norm < best_norm) {
                best_norm = norm;
                best = {a, b};
            }
            if (error < closest_error) {
                closest_error = error;
                closest = {a, b};
            }
        }
    }
    return std::isfinite(best_norm) ? best : closest;
}

std::vector<Eigen::Vector2i> lattice_directions(int bins) {
    const int per_octant = bins / 8;
    const double bin = 2.0 * M_PI / bins;
    std::vector<Eigen::Vector2i> octant;
    for (int k = 0; k <= per_octant; ++k) octant.push_back(octant_direction(k * bin, 0.25 * bin));
    std::vector<Eigen::Vector2i> quadrant(octant.begin(), octant.end());
    for (int k = per_octant - 1; k >= 1; --k) quadrant.emplace_back(octant[k].y(), octant[k].x());
    std::vector<Eigen::Vector2i> all;
    for (int turn = 0; turn < 4; ++turn) {
        for (Eigen::Vector2i v : quadrant) {
            for (int i = 0; i < turn; ++i) v = Eigen::Vector2i(-v.y(), v.x());
            all.push_back(v);
        }
    }
    return all;
}

// A turn: straight s0 along yaw0, an arc of radius r, straight s1 along yaw1.
struct TurnShape {
    double yaw0, yaw1, radius, s0, arc, s1;
    double sign() const { return wrap_angle(yaw1 - yaw0) >= 0 ? 1.0 : -1.0; }
    double length() const { return s0 + arc + s1; }
    Eigen::Vector3d pose_at(double s) const {
        const Eigen::Vector2d u0(std::cos(yaw0), std::sin(yaw0));
        if (s <= s0) return {s * u0.x(), s * u0.y(), yaw0};
        const double k = sign();
        auto arc_point = [&](double yaw) {
            return Eigen::Vector2d(s0 * u0 + k * radius * Eigen::Vector2d(std::sin(yaw) - std::sin(yaw0),
                                                                           std::cos(yaw0) - std::cos(yaw)));
        };
        if (s <= s0 + arc) {
            const double yaw = yaw0 + k * (s - s0) / radius;
            const Eigen::Vector2d p = arc_point(yaw);
            return {p.x(), p.y(), yaw};
        }
        const double yaw_end = yaw0 + k * arc / radius;
        const Eigen::Vector2d p = arc_point(yaw_end) + (s - s0 - arc) * Eigen::Vector2d(std::cos(yaw1), std::sin(yaw1));
        return {p.x(), p.y(), yaw1};
    }
};

// The shortest turn from yaw0 to yaw1 at least `min_length` long that ends on a cell centre.
bool solve_turn(double yaw0, double yaw1, double radius, double resolution, double min_length, TurnShape& shape,
                Eigen::Vector2i& end) {
    const double delta = wrap_angle(yaw1 - yaw0);
    const double k = delta >= 0 ? 1.0 : -1.0;
    const double arc = radius * std::abs(delta);
    const Eigen::Vector2d u0(std::cos(yaw0), std::sin(yaw0)), u1(std::cos(yaw1), std::sin(yaw1));
    const Eigen::Vector2d a = k * radius * Eigen::Vector2d(std::sin(yaw1) - std::sin(yaw0), std::cos(yaw0) - std::cos(yaw1));
    const double det = u0.x() * u1.y() - u0.y() * u1.x();
    const int reach = static_cast<int>(std::ceil((3.0 * std::max(min_length, arc) + radius) / resolution)) + 2;
    double best = std::numeric_limits<double>::infinity();
    for (int row = -reach; row <= reach; ++row) {
        for (int col = -reach; col <= reach; ++col) {
            const Eigen::Vector2d rhs = Eigen::Vector2d(col, row) * resolution - a;
            const double s0 = (rhs.x() * u1.y() - rhs.y() * u1.x()) / det;
            const double s1 = (u0.x() * rhs.y() - u0.y() * rhs.x()) / det;
            const double length = s0 + arc + s1;
            if (s0 < -1e-9 || s1 < -1e-9 || length < min_length - 1e-9 || length >= best) continue;
            best = length;
            shape = {yaw0, yaw1, radius, std::max(s0, 0.0), arc, std::max(s1, 0.0)};
            end = {col, row};
        }
    }
    return std::isfinite(best);
}

std::vector<Eigen::Vector3d> sample(const TurnShape& shape, const Eigen::Vector2i& end, double resolution) {
    const double length = shape.length();
    const int n = std::max(1, static_cast<int>(std::ceil(length / resolution - 1e-9)));
    std::vector<Eigen::Vector3d> samples;
    for (int i = 1; i < n; ++i) samples.push_back(shape.pose_at(length * i / n));
    samples.emplace_back(end.x() * resolution, end.y() * resolution, shape.yaw1);  // exactly the end state
    return samples;
}

MotionPrimitive reversed(MotionPrimitive p, double penalty) {
    p.kind = MotionPrimitive::Kind::reverse;
    p.end_dcol = -p.end_dcol;
    p.end_drow = -p.end_drow;
    p.base_cost = p.length * penalty;
    for (auto& s : p.samples) s.head<2>() = -s.head<2>();
    return p;
}

}  // namespace

double wrap_angle(double angle) {
    double a = std::remainder(angle, 2.0 * M_PI);  // [-pi, pi]
    return a <= -M_PI ? a + 2.0 * M_PI : a;
}

MotionPrimitiveSet::MotionPrimitiveSet(const LatticePlannerSettings& settings, double resolution)
    : resolution_(resolution) {
    settings.validate();
    if (!(resolution > 0) || !std::isfinite(resolution)) {
        throw std::invalid_argument("motion primitives need a positive map resolution, got " + std::to_string(resolution));
    }
    // Bounds that keep the primitive search and the footprint sweeps small (and the build quick).
    const double turn_reach = 3.0 * std::max(settings.step_length, 0.8 * settings.min_turning_radius) +
                              settings.min_turning_radius;
    if (turn_reach / resolution > 1000.0) {
        throw std::invalid_argument("step_length and min_turning_radius span " +
                                    std::to_string(static_cast<long>(turn_reach / resolution)) +
                                    " cells at resolution " + std::to_string(resolution) +
                                    "; at most 1000 (use a coarser map or shorter steps)");
    }
    if (std::hypot(settings.footprint_length, settings.footprint_width) / resolution > 500.0) {
        throw std::invalid_argument("the footprint spans more than 500 cells at resolution " +
                                    std::to_string(resolution) + "; use a coarser map");
    }
    directions_ = lattice_directions(settings.yaw_bins);
    for (const auto& v : directions_) yaws_.push_back(std::atan2(v.y(), v.x()));
    const int bins = headings();
    std::vector<int> turns{1};
    if (const int wide = static_cast<int>(std::lround(bins / 16.0)); wide > 1) turns.push_back(wide);
    by_heading_.resize(static_cast<std::size_t>(bins));
    const double circumradius = 0.5 * std::hypot(settings.footprint_length, settings.footprint_width);
    for (int h = 0; h < bins; ++h) {
        std::vector<MotionPrimitive> forward;
        // Straight: k times the heading's cell vector.
        const Eigen::Vector2i v = directions_[static_cast<std::size_t>(h)];
        const double unit = v.cast<double>().norm() * resolution;
        const int k = std::max(1, static_cast<int>(std::lround(settings.step_length / unit)));
        const TurnShape straight{yaws_[h], yaws_[h], settings.min_turning_radius, k * unit, 0.0, 0.0};
        forward.push_back({MotionPrimitive::Kind::forward, h, h, k * v.x(), k * v.y(), k * unit, k * unit,
                           sample(straight, k * v, resolution)});
        // Turns to the neighbouring headings (and the wider ones).
        for (int d : turns) {
            for (int side : {-1, 1}) {
                const int target = ((h + side * d) % bins + bins) % bins;
                TurnShape shape{};
                Eigen::Vector2i end;
                if (!solve_turn(yaws_[h], yaws_[target], settings.min_turning_radius, resolution,
                                settings.step_length, shape, end)) {
                    continue;
                }
                forward.push_back({MotionPrimitive::Kind::forward, h, target, end.x(), end.y(), shape.length(),
                                   shape.length(), sample(shape, end, resolution)});
            }
        }
        auto& out = by_heading_[static_cast<std::size_t>(h)];
        out = forward;
        if (settings.allow_reverse) {
            for (const auto& p : forward) out.push_back(reversed(p, settings.reverse_penalty));
        }
        if (settings.allow_in_place_rotation) {
            for (int side : {-1, 1}) {
                const int target = ((h + side) % bins + bins) % bins;
                const double delta = wrap_angle(yaws_[target] - yaws_[h]);
                const int n = std::max(1, static_cast<int>(std::ceil(circumradius * std::abs(delta) / resolution)));
                MotionPrimitive p{MotionPrimitive::Kind::rotate, h, target, 0, 0, 0.0,
                                  settings.rotation_cost * std::abs(delta), {}};
                for (int i = 1; i <= n; ++i) p.samples.emplace_back(0.0, 0.0, yaws_[h] + delta * i / n);
                p.samples.back().z() = yaws_[target];
                out.push_back(p);
            }
        }
    }
}

int MotionPrimitiveSet::nearest_heading(double yaw) const {
    int best = 0;
    double best_error = std::numeric_limits<double>::infinity();
    for (int h = 0; h < headings(); ++h) {
        const double error = std::abs(wrap_angle(yaws_[static_cast<std::size_t>(h)] - yaw));
        if (error < best_error) {
            best_error = error;
            best = h;
        }
    }
    return best;
}

}  // namespace hybridtrav
