// Geometric traversability speed: slope + roughness + step + cost on 400 x 400 maps at several
// radii (radius independence), against a one-pass lower bound; UPD on a 131,072-point scan.
// Single thread. Rows are JSON for benchmarks/run.py.
#include <sys/resource.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <utility>
#include <vector>
#include <limits>
#include <random>
#include <string>

#include "bench_common.hpp"
#include "hybridtrav/geometric_traversability.hpp"
#include "hybridtrav/upd.hpp"

using namespace hybridtrav;

namespace {

// Median and minimum wall time (ms) of `repeats` calls after three warm-up calls. The minimum is the run least
// disturbed by other processes on a shared machine; the median is the figure compared to targets.
template <typename F>
std::pair<double, double> median_and_min_ms(int repeats, F&& f) {
    for (int i = 0; i < 3; ++i) f();  // warm-up: first-touch page faults, caches, clock ramp-up
    std::vector<double> times;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        times.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(times.begin(), times.end());
    return {times[times.size() / 2], times.front()};
}

// Rolling terrain with 2 cm noise, a few boulders and 5 % unknown cells.
GridMap terrain(double resolution) {
    GridMap map({400 * resolution, 400 * resolution}, resolution, {0.0, 0.0});
    map.add_layer("elevation");
    std::mt19937 rng(11);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const Eigen::Vector2d p = position_of(map.geometry(), {r, c});
            float z = static_cast<float>(0.8 * std::sin(0.3 * p.x()) + 0.5 * std::cos(0.2 * p.y())) + noise(rng);
            if (u(rng) < 0.002f) z += 0.4f;
            if (u(rng) < 0.05f) z = std::numeric_limits<float>::quiet_NaN();
            map.set("elevation", {r, c}, z);
        }
    }
    return map;
}

// The trivial lower bound: read every cell of the input layer, write the four output layers.
double lower_bound_ms(GridMap& map) {
    for (const char* name : {"lb_a", "lb_b", "lb_c", "lb_d"}) map.add_layer(name);
    const LayerMatrix& z = map.layer("elevation");
    LayerMatrix& a = map.layer("lb_a");
    LayerMatrix& b = map.layer("lb_b");
    LayerMatrix& c = map.layer("lb_c");
    LayerMatrix& d = map.layer("lb_d");
    return bench::median_ms(50, [&] {
        for (Eigen::Index i = 0; i < z.size(); ++i) {
            const float v = z.data()[i];
            a.data()[i] = v;
            b.data()[i] = v * 0.5f;
            c.data()[i] = v + 1.0f;
            d.data()[i] = v * v;
        }
    });
}

double best_geometry_ms = 1e30;  // smallest single run over all geometry timings

double geometry_ms(GridMap& map, double radius) {
    GeometricConfig config;
    config.plane_fit_radius = radius;
    config.step_second_radius = radius;  // both windows grow with the radius
    const auto [median, best] = median_and_min_ms(30, [&] { compute_geometric_traversability(map, config); });
    best_geometry_ms = std::min(best_geometry_ms, best);
    return median;
}

}  // namespace

// The 1-minute load average (other processes competing for the cores) and this process's nice
// value, so that a reader can judge how much of a figure is contention on a shared machine.
void context_row() {
    double load = -1.0;
    if (FILE* f = std::fopen("/proc/loadavg", "r")) {
        if (std::fscanf(f, "%lf", &load) != 1) load = -1.0;
        std::fclose(f);
    }
    errno = 0;
    const int nice = getpriority(PRIO_PROCESS, 0);
    bench::row("1-minute load average at start", load, "", "", "nice " + std::to_string(errno ? 0 : nice));
}

int main() {
    context_row();
    GridMap coarse = terrain(0.1);
    const double lb = lower_bound_ms(coarse);
    bench::row("lower bound: read elevation, write 4 layers, 400 x 400", lb, "ms", "",
               "one pass over every cell; same run");
    const double r03 = geometry_ms(coarse, 0.3);
    const double r03_best = best_geometry_ms;
    const double r10 = geometry_ms(coarse, 1.0);
    bench::row("slope+roughness+step+cost 400 x 400 at 0.1 m, radius 0.3 m", r03, "ms", "<= 10 ms",
               "plane fit 5 x 5, step windows 3 x 3 then 5 x 5; single thread, median of 30");
    bench::row("slope+roughness+step+cost 400 x 400 at 0.1 m, radius 1.0 m", r10, "ms", "<= 1.5 x radius 0.3",
               "plane fit 17 x 17, step second window 17 x 17");
    bench::row("radius 1.0 / radius 0.3 time ratio (0.1 m map)", r10 / r03, "x", "<= 1.5", "");
    bench::row("slope+roughness+step+cost 400 x 400 at 0.1 m, radius 0.3 m, fastest run", r03_best, "ms", "",
               "minimum of 30 runs: least disturbed by other processes on the shared machine");
    GridMap fine = terrain(0.05);
    const double f02 = geometry_ms(fine, 0.2);
    const double f10 = geometry_ms(fine, 1.0);
    bench::row("slope+roughness+step+cost 400 x 400 at 0.05 m, radius 0.2 m", f02, "ms", "", "plane fit 7 x 7");
    bench::row("slope+roughness+step+cost 400 x 400 at 0.05 m, radius 1.0 m", f10, "ms", "about radius 0.2",
               "plane fit 35 x 35");
    bench::row("radius 1.0 / radius 0.2 time ratio (0.05 m map)", f10 / f02, "x", "about 1", "");
    bench::row("geometry / lower bound (0.1 m map, radius 0.3 m)", r03 / lb, "x", "", "");

    const auto scan = bench::synthetic_os1_scan();
    PointMatrix points(static_cast<Eigen::Index>(scan.size()), 3);
    for (std::size_t i = 0; i < scan.size(); ++i) points.row(static_cast<Eigen::Index>(i)) = scan[i].transpose();
    UpdConfig upd;
    upd.voxel_size = 0.2;  // bounds the dense near-range returns; 0.1 m keeps 105k of the 131k points
    upd.normal_radius = 0.4;
    upd.descriptor_radius = 0.5;
    upd.orient_to_viewpoint = true;  // the scan is in the sensor frame: orient towards the sensor
    UpdResult result;
    const auto [upd_ms, upd_best] = median_and_min_ms(7, [&] { result = compute_upd(points, upd); });
    bench::row("UPD on a 131072-point OS1-64-like scan", upd_ms, "ms", "<= 150 ms",
               "PCL VoxelGrid 0.2 m first (" + std::to_string(result.points.rows()) +
                   " points kept), normals r 0.4 m, descriptor r 0.5 m (one KdTreeFLANN search per point), "
                   "single thread, median of 7");
    bench::row("UPD on a 131072-point scan, fastest run", upd_best, "ms", "", "minimum of 7 runs");
    UpdConfig fine_voxels = upd;  // the warthog preset's voxel size, for comparison
    fine_voxels.voxel_size = 0.1;
    fine_voxels.normal_radius = 0.3;
    UpdResult fine_result;
    const double fine_ms = median_and_min_ms(3, [&] { fine_result = compute_upd(points, fine_voxels); }).first;
    bench::row("UPD on the same scan, VoxelGrid 0.1 m", fine_ms, "ms", "",
               std::to_string(fine_result.points.rows()) + " points kept, normals r 0.3 m, descriptor r 0.5 m");
    UpdConfig floor = upd;
    floor.normal_radius = 1e-3;  // the searches find only the point itself: copy, voxel grid, tree, searches
    floor.descriptor_radius = 1e-3;
    const double floor_ms = median_and_min_ms(7, [&] { compute_upd(points, floor); }).first;
    bench::row("UPD lower bound: copy + VoxelGrid + k-d tree + one (empty) search per point", floor_ms, "ms", "",
               "same scan and voxel size, radii 1 mm");
    return 0;
}
