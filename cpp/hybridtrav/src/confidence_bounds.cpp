#include "hybridtrav/confidence_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void ensure_layer(GridMap& map, const char* name) {
    if (!map.has_layer(name)) map.add_layer(name);
}

}  // namespace

void compute_confidence_bounds(GridMap& map, const CellRegion& region, const BoundsConfig& config) {
    ensure_layer(map, kLowerBound);
    ensure_layer(map, kUpperBound);
    ensure_layer(map, kFusedElevation);
    map.normalize();
    const int rows = map.rows(), cols = map.cols();
    const int r0 = std::max(0, region.row), r1 = std::min(rows, region.row + std::max(0, region.rows));
    const int c0 = std::max(0, region.col), c1 = std::min(cols, region.col + std::max(0, region.cols));
    const float* h = map.layer("elevation").data();
    const float* var = map.layer("variance").data();
    const float* hvx = map.layer("horizontal_variance_x").data();
    const float* hvy = map.layer("horizontal_variance_y").data();
    const float* hvxy = map.layer("horizontal_variance_xy").data();
    float* lower = map.layer(kLowerBound).data();
    float* upper = map.layer(kUpperBound).data();
    float* fused = map.layer(kFusedElevation).data();
    const auto s = static_cast<float>(config.sigma_factor);
    const auto res = static_cast<float>(map.resolution());
    const int kmax = config.max_radius_cells;

    for (int row = r0; row < r1; ++row) {
        for (int col = c0; col < c1; ++col) {
            const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(col);
            if (std::isnan(h[i])) {
                lower[i] = upper[i] = fused[i] = kNaN;
                continue;
            }
            // Largest eigenvalue of [[a, b], [b, c]].
            const float a = hvx[i], b = hvxy[i], c = hvy[i];
            const float half = 0.5f * (a - c);
            const float lambda = std::max(0.0f, 0.5f * (a + c) + std::sqrt(half * half + b * b));
            const float sigma_h = std::sqrt(lambda);
            const int k = std::min(kmax, static_cast<int>(std::lround(2.0f * sigma_h / res)));
            const float own = s * std::sqrt(var[i]);
            if (k == 0) {
                lower[i] = h[i] - own;
                upper[i] = h[i] + own;
                fused[i] = h[i];
                continue;
            }
            // w(m) = exp(-m r^2 / (2 sigma_h^2)) = w1^m for m = dx^2 + dy^2 <= 8: one exp per cell.
            const float w1 = std::exp(-res * res / (2.0f * lambda));
            float w_pow[9];
            w_pow[0] = 1.0f;
            for (int m = 1; m < 9; ++m) w_pow[m] = w_pow[m - 1] * w1;
            float lo = h[i] - own, hi = h[i] + own, sum_w = 1.0f, sum_wh = h[i];
            const int k2 = k * k;
            for (int dy = -k; dy <= k; ++dy) {
                const int rr = row + dy;
                if (rr < 0 || rr >= rows) continue;
                for (int dx = -k; dx <= k; ++dx) {
                    const int cc = col + dx;
                    const int m = dx * dx + dy * dy;
                    if (m == 0 || m > k2 || cc < 0 || cc >= cols) continue;
                    const std::size_t j = static_cast<std::size_t>(rr) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(cc);
                    if (std::isnan(h[j])) continue;
                    const float sj = s * std::sqrt(var[j]);
                    lo = std::min(lo, h[j] - sj);
                    hi = std::max(hi, h[j] + sj);
                    sum_w += w_pow[m];
                    sum_wh += w_pow[m] * h[j];
                }
            }
            lower[i] = lo;
            upper[i] = hi;
            fused[i] = sum_wh / sum_w;
        }
    }
}

void compute_confidence_bounds(GridMap& map, const BoundsConfig& config) {
    compute_confidence_bounds(map, CellRegion{0, 0, map.rows(), map.cols()}, config);
}

}  // namespace hybridtrav
