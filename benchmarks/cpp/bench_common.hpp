#pragma once
// Shared pieces of the C++ benchmarks: timing, JSON rows for benchmarks/run.py, a synthetic
// OS1-64-like scan, and the trivial lower bound for point-cloud integration.
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace bench {

/// Median wall time in milliseconds of `repeats` calls of `f` (after one warm-up call).
template <typename F>
double median_ms(int repeats, F&& f) {
    f();
    std::vector<double> times;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    return times[times.size() / 2];
}

inline void row(const std::string& figure, double value, const std::string& unit, const std::string& target = "",
                const std::string& note = "") {
    std::printf("{\"figure\": \"%s\", \"value\": %.6g, \"unit\": \"%s\", \"target\": \"%s\", \"note\": \"%s\"}\n",
                figure.c_str(), value, unit.c_str(), target.c_str(), note.c_str());
    std::fflush(stdout);
}

/// An OS1-64-like scan in the sensor frame: 64 beams over 33.2 degrees x 2048 columns, hitting a
/// gently rolling ground 1.8 m below the sensor, ranges capped at 60 m (131,072 points, as the sensor).
inline std::vector<Eigen::Vector3f> synthetic_os1_scan() {
    std::vector<Eigen::Vector3f> points;
    points.reserve(64 * 2048);
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    for (int beam = 0; beam < 64; ++beam) {
        const double elevation = (16.6 - 33.2 * beam / 63.0) * M_PI / 180.0;
        for (int column = 0; column < 2048; ++column) {
            const double azimuth = 2.0 * M_PI * column / 2048.0;
            // Downward beams hit the ground; upward ones hit a 12 m high "wall" of trees at 40 m.
            double range = elevation < -0.01 ? std::min(60.0, 1.8 / std::sin(-elevation)) : 40.0 / std::cos(elevation);
            range += 0.3 * std::sin(3.0 * azimuth);
            const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                            std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
            points.emplace_back((range * direction).cast<float>() + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)));
        }
    }
    return points;
}

/// The trivial lower bound of integrating a scan into a map: transform each point by a rigid pose,
/// find its cell, update that cell's running mean height. No noise model, no gating, no layers.
struct LowerBoundMap {
    int size;
    float resolution;
    Eigen::Vector2f origin;  // position of the corner of cell (0, 0)
    std::vector<float> mean;
    std::vector<float> count;

    LowerBoundMap(int cells, float res)
        : size(cells), resolution(res), origin(-0.5f * cells * res, -0.5f * cells * res),
          mean(static_cast<std::size_t>(cells) * cells, 0.0f), count(static_cast<std::size_t>(cells) * cells, 0.0f) {}

    void integrate(const std::vector<Eigen::Vector3f>& points, const Eigen::Isometry3f& pose) {
        const float inverse_resolution = 1.0f / resolution;
        for (const auto& p : points) {
            const Eigen::Vector3f q = pose * p;
            const int col = static_cast<int>(std::floor((q.x() - origin.x()) * inverse_resolution));
            const int row = static_cast<int>(std::floor((q.y() - origin.y()) * inverse_resolution));
            if (col < 0 || col >= size || row < 0 || row >= size) continue;
            const std::size_t i = static_cast<std::size_t>(row) * size + col;
            count[i] += 1.0f;
            mean[i] += (q.z() - mean[i]) / count[i];
        }
    }
};

}  // namespace bench
