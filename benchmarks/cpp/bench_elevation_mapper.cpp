// Elevation mapper speed, single thread, against the trivial lower bound measured in the same run:
// one 131,072-point OS1-64-like scan into a 40 m x 40 m map at 0.1 m (400 x 400 cells), and the motion
// update plus confidence bounds of that map.
#include <string>

#include "bench_common.hpp"
#include "hybridtrav/elevation_mapper.hpp"

namespace {

using hybridtrav::ElevationMapper;
using hybridtrav::MapperConfig;
using hybridtrav::Matrix6d;

Eigen::Matrix4d bench_pose() {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    pose.translation() = Eigen::Vector3d(0.4, -0.2, 1.8);
    return pose.matrix();
}

MapperConfig os1_config(bool cleanup) {
    MapperConfig config;  // 40 m x 40 m at 0.1 m by default
    config.sensor.type = hybridtrav::SensorNoiseType::laser;
    config.sensor.range_sigma = 0.02;
    config.sensor.beam_constant = 0.0;
    config.sensor.beam_angle = 0.003;
    config.cleanup.enabled = cleanup;
    return config;
}

/// Pose covariance whose drift grows a little each call, so the motion update has work to do.
Matrix6d covariance(int step) {
    Matrix6d c = Matrix6d::Zero();
    const double k = 1.0 + 0.01 * step;
    c.diagonal() << 1e-4 * k, 1e-4 * k, 1e-4 * k, 1e-5, 1e-5, 1e-4 * k;
    return c;
}

double elapsed_ms(const std::chrono::steady_clock::time_point& t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

/// Median times of the lower bound and of the mapper, measured alternately scan by scan so that both
/// see the same machine load (this 2-core machine is shared).
std::pair<double, double> time_integration(const std::vector<Eigen::Vector3f>& scan, bool cleanup,
                                           bool with_covariance, hybridtrav::IntegrationStats& stats) {
    ElevationMapper mapper(os1_config(cleanup));
    bench::LowerBoundMap lower(400, 0.1f);
    const Eigen::Matrix4d pose = bench_pose();
    const Eigen::Isometry3f pose_f(pose.cast<float>());
    const float* xyz = scan.front().data();
    std::vector<double> lower_ms, mapper_ms;
    for (int step = -1; step < 60; ++step) {  // step -1: warm-up
        auto t0 = std::chrono::steady_clock::now();
        lower.integrate(scan, pose_f);
        if (step >= 0) lower_ms.push_back(elapsed_ms(t0));
        const Matrix6d c = covariance(step + 1);
        t0 = std::chrono::steady_clock::now();
        stats = mapper.integrate(xyz, scan.size(), pose, with_covariance ? &c : nullptr, 0.1 * (step + 1));
        if (step >= 0) mapper_ms.push_back(elapsed_ms(t0));
    }
    return {median(lower_ms), median(mapper_ms)};
}

}  // namespace

int main() {
    const auto scan = bench::synthetic_os1_scan();
    static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "the scan must be packed xyz");
    const double points = static_cast<double>(scan.size());

    hybridtrav::IntegrationStats stats;
    const auto [lower_ms, full_ms] = time_integration(scan, true, true, stats);
    bench::row("lower bound: transform + cell + running mean, 131072 points", lower_ms, "ms", "",
               "bench::LowerBoundMap, 400 x 400 cells at 0.1 m, single thread, median of 60, timed alternately "
               "with the full mapper row");
    const std::string what_full =
        "all points transformed and checked (" + std::to_string(stats.accepted_points) +
        " fall inside the 40 m map); per accepted point: laser noise (range + beam divergence) + slope-prior term "
        "+ roll/pitch covariance propagation, highest-surface reduction with gate; per cell: Mahalanobis gate + Kalman "
        "fusion or multi-height inflation / end-cell see-through; motion update (400 x 400); visibility clean-up (1 ray per " +
        std::to_string(os1_config(true).cleanup.ray_stride) + " points: " + std::to_string(stats.rays_cast) +
        " rays, coarse 8 x 8 blocks then fine cells) every scan; median of 60 scans into the same map";
    bench::row("elevation mapper integrate, full (every step), 131072 points", full_ms, "ms",
               "<= 6.5 ms and <= 3x lower bound", what_full);
    bench::row("elevation mapper throughput, full", points / full_ms / 1e3, "M points/s", ">= 20");
    bench::row("elevation mapper / lower bound, full", full_ms / lower_ms, "x", "<= 3");

    const double no_cleanup_ms = time_integration(scan, false, true, stats).second;
    bench::row("elevation mapper integrate, without visibility clean-up", no_cleanup_ms, "ms", "",
               "as the full row, clean-up disabled");
    const double measurement_ms = time_integration(scan, false, false, stats).second;
    bench::row("elevation mapper integrate, measurement update only", measurement_ms, "ms", "",
               "no pose covariance (no motion update, zero rotation term), no clean-up; noise model and gating kept");

    ElevationMapper mapper(os1_config(true));
    const Eigen::Matrix4d pose = bench_pose();
    for (int k = 0; k < 5; ++k) {
        const Matrix6d c = covariance(k);
        mapper.integrate(scan.front().data(), scan.size(), pose, &c, 0.1 * k);
    }
    hybridtrav::GridMap copy = mapper.snapshot();
    int step = 10;
    const double motion_ms = bench::median_ms(30, [&] { mapper.predict(covariance(step++), 0.0); });
    const double bounds_ms = bench::median_ms(30, [&] { hybridtrav::compute_confidence_bounds(copy, mapper.config().bounds); });
    const double snapshot_ms = bench::median_ms(30, [&] { copy = mapper.snapshot(); });
    bench::row("motion update, 400 x 400 map", motion_ms, "ms", "", "x, y, z, yaw drift with yaw lever arm");
    bench::row("confidence bounds + fused elevation, 400 x 400 map", bounds_ms, "ms", "",
               "neighbourhood envelope of h -/+ 2 sigma, radius from horizontal variance");
    bench::row("motion update + confidence bounds, 400 x 400 map", motion_ms + bounds_ms, "ms", "<= 10");
    bench::row("snapshot (locked copy + bounds on the copy), 400 x 400 map", snapshot_ms, "ms", "",
               "what a reader thread pays per consistent copy");
    // What the integrating thread can wait for: the copy-assignment into the reused staging map.
    hybridtrav::GridMap raw({40.0, 40.0}, 0.1, {0.0, 0.0});
    for (const auto& name : ElevationMapper::layer_names()) raw.add_layer(name, 1.0f);
    hybridtrav::GridMap staging = raw;
    const double hold_ms = bench::median_ms(30, [&] { staging = raw; });
    bench::row("snapshot: map mutex held (copy-assign of 6 layers into the staging map)", hold_ms, "ms", "",
               "the longest an integration waits for a concurrent reader");
    return 0;
}
