// Semantic projection: cells -> pixels, z-buffer occlusion, class lookup and temporal class fusion for
// a 400 x 400 map (0.1 m) into a 640 x 400 mask (the RELLIS-3D camera scaled by 1/3), one thread.
// The trivial lower bound in the same run projects every cell centre and reads one pixel.
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench_common.hpp"
#include "hybridtrav/semantic_projector.hpp"

using namespace hybridtrav;

namespace {

Eigen::Isometry3d camera_pose(double height, double pitch_deg) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d look_x;
    look_x << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // optical z = map x
    T.linear() = Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix() * look_x;
    T.translation() = -T.linear() * Eigen::Vector3d(0, 0, height);
    return T;
}

GridMap rolling_terrain() {
    GridMap map({40, 40}, 0.1, {0, 0});
    map.add_layer("elevation");
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const Eigen::Vector2d p = position_of(map.geometry(), {r, c});
            // Gently rolling ground with 0.5 m x 0.5 m, 1 m high boulders on a 6 m x 5 m grid.
            float h = static_cast<float>(0.2 * std::sin(0.25 * p.x()) * std::cos(0.2 * p.y()));
            if (std::fmod(std::abs(p.x()) + 3.0, 6.0) < 0.5 && std::fmod(std::abs(p.y()) + 2.5, 5.0) < 0.5) h += 1.0f;
            map.set("elevation", {r, c}, h);
        }
    }
    return map;
}

}  // namespace

int main() {
    Eigen::Matrix3d K;
    K << 2813.643275, 0, 969.285772, 0, 2808.326079, 624.049972, 0, 0, 1;
    const PinholeCamera camera = PinholeCamera(K, 1920, 1200).scaled(640, 400);
    std::array<float, 256> costs;
    costs.fill(NAN);
    std::array<bool, 256> no_update{};
    for (int id : {3, 4, 19, 31, 33}) costs[static_cast<std::size_t>(id)] = 0.1f * static_cast<float>(id % 10);
    no_update[0] = no_update[7] = true;
    std::vector<std::uint8_t> mask(640 * 400);
    for (int v = 0; v < 400; ++v) {
        for (int u = 0; u < 640; ++u) mask[v * 640 + u] = v < 150 ? 7 : ((u / 40 + v / 25) % 3 == 0 ? 19 : 3);
    }
    const Eigen::Isometry3d T = camera_pose(1.8, 8.0);

    GridMap map = rolling_terrain();
    SemanticProjector projector(camera, costs, no_update);
    ProjectionStats stats;
    const double full = bench::median_ms(100, [&] { stats = projector.update(map, mask.data(), 640, 400, T); });

    Distortion plumb_bob;  // the RELLIS-3D notebook's coefficients
    plumb_bob.k1 = -0.134313;
    plumb_bob.k2 = -0.025905;
    plumb_bob.p1 = 0.002181;
    plumb_bob.p2 = 0.00084;
    GridMap map3 = rolling_terrain();
    SemanticProjector distorted(PinholeCamera(K, 1920, 1200, plumb_bob).scaled(640, 400), costs, no_update);
    const double with_distortion = bench::median_ms(100, [&] { distorted.update(map3, mask.data(), 640, 400, T); });

    SemanticProjectorConfig no_occlusion;
    no_occlusion.occlusion = false;
    GridMap map2 = rolling_terrain();
    SemanticProjector bare(camera, costs, no_update, no_occlusion);
    const double without = bench::median_ms(100, [&] { bare.update(map2, mask.data(), 640, 400, T); });

    // Lower bound: every cell centre through the transform and the pinhole model, one pixel read.
    const float* elevation = map.raw_data("elevation");
    volatile std::uint32_t sink = 0;
    const double lower = bench::median_ms(100, [&] {
        std::uint32_t sum = 0;
        const Eigen::Matrix3d R = T.linear();
        for (int r = 0; r < map.rows(); ++r) {
            for (int c = 0; c < map.cols(); ++c) {
                const Eigen::Vector2d xy = position_of(map.geometry(), {r, c});
                const Eigen::Vector3d p = R * Eigen::Vector3d(xy.x(), xy.y(), elevation[r * map.cols() + c]) + T.translation();
                if (p.z() < 0.3) continue;
                const double u = camera.fx() * p.x() / p.z() + camera.cx(), v = camera.fy() * p.y() / p.z() + camera.cy();
                if (u < -0.5 || u >= 639.5 || v < -0.5 || v >= 399.5) continue;
                sum += mask[static_cast<int>(v + 0.5) * 640 + static_cast<int>(u + 0.5)];
            }
        }
        sink = sink + sum;
    });

    const std::string setup = "400 x 400 cells at 0.1 m, 640 x 400 mask, camera 1.8 m up pitched 8 deg; " +
                              std::to_string(stats.in_view) + " cells in view, " + std::to_string(stats.occluded) +
                              " occluded; single thread, median of 100";
    bench::row("projection + occlusion + lookup + class fusion", full, "ms", "<= 3 ms", setup);
    bench::row("same with plumb-bob distortion (RELLIS-3D notebook coefficients)", with_distortion, "ms", "<= 3 ms", setup);
    bench::row("same without the occlusion test (the paper's method + fusion)", without, "ms", "", setup);
    bench::row("lower bound: project every cell centre, read one pixel", lower, "ms", "", setup);
    return 0;
}
