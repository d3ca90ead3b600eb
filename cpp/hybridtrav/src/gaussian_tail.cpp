// The Hermite table of the normal upper tail (see gaussian_tail.hpp), built once at load time.
#include "hybridtrav/gaussian_tail.hpp"

#include <cmath>
#include <cstddef>

namespace hybridtrav::detail {
namespace {

std::array<TailCubic, kTailIntervals> build_table() {
    std::array<TailCubic, kTailIntervals> table{};
    const double h = 1.0 / kTailNodesPerUnit;
    const auto q = [](double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); };
    const auto density = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI); };
    for (int i = 0; i < kTailIntervals; ++i) {
        const double z0 = i * h, z1 = (i + 1) * h;
        // Hermite cubic through Q and Q' = -phi at both ends, in t = (z - z0) / h:
        // y0 + d0 t + (3 (y1 - y0) - 2 d0 - d1) t^2 + (2 (y0 - y1) + d0 + d1) t^3, slopes scaled by h.
        const double y0 = q(z0), y1 = q(z1), d0 = -h * density(z0), d1 = -h * density(z1);
        table[static_cast<std::size_t>(i)] = {y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1};
    }
    return table;
}

}  // namespace

const std::array<TailCubic, kTailIntervals> kGaussianTailTable = build_table();

}  // namespace hybridtrav::detail
