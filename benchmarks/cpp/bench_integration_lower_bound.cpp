// Lower bound for point-cloud integration: rigid transform + cell lookup + running mean, one thread,
// one 131,072-point OS1-64-like scan into a 40 m x 40 m map at 0.1 m. The elevation mapper's
// benchmark runs the same loop in its own process so that both are compared on one machine.
#include "bench_common.hpp"

int main() {
    const auto scan = bench::synthetic_os1_scan();
    bench::LowerBoundMap map(400, 0.1f);
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    pose.rotate(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()));
    pose.translation() = Eigen::Vector3f(0.4f, -0.2f, 1.8f);
    const double ms = bench::median_ms(50, [&] { map.integrate(scan, pose); });
    bench::row("lower bound: transform + cell + running mean, 131072 points", ms, "ms", "",
               "40 m x 40 m map at 0.1 m, single thread, median of 50");
    bench::row("lower bound throughput", scan.size() / ms / 1e3, "M points/s");
    return 0;
}
