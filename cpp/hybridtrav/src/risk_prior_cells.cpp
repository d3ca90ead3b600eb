// Batched risk of the cells priced by the prior alone (see risk_prior_cells.hpp).
#include "risk_prior_cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridtrav::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::ptrdiff_t kBlock = 256;  // cells per batch: the per-cell scratch stays in L1

// x - x is 0 exactly for finite x: a quiet isfinite that the vectoriser accepts.
inline bool finite(float x) { return x - x == 0.0f; }

}  // namespace

void prior_cells_risk(const PriorCellModel& m, std::ptrdiff_t n, const PriorCellLayers& io) {
    const float a = m.semantic_weight, b = 1.0f - a, tail = m.tail;
    const float class_part = a * m.safe_cost_sum;  // wa * sum q_k t_k, as the cell loop forms it
    float scale[kBlock], lethal[kBlock], geo[kBlock], taken[kBlock], tail_cost[kBlock], mean_cost[kBlock], known_flag[kBlock],
        risk_value[kBlock];
    for (std::ptrdiff_t start = 0; start < n; start += kBlock) {
        const std::ptrdiff_t count = std::min(kBlock, n - start);
        const float* pg = io.p_geo + start;
        const float* gs = io.safe + start;
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            const float g = finite(gs[c]) ? gs[c] : 0.0f;  // only non-finite when pg == 1
            scale[c] = 1.0f - pg[c];
            lethal[c] = pg[c] + scale[c] * m.lethal_mass;
            geo[c] = b * g;
            taken[c] = std::min(lethal[c], tail);
            tail_cost[c] = taken[c];
        }
        for (std::size_t k = 0; k < m.atom_mass.size(); ++k) {  // the tail, most expensive atoms first
            const float mass = m.atom_mass[k], cost = m.atom_cost[k];
            for (std::ptrdiff_t c = 0; c < count; ++c) {
                const float t = std::min(scale[c] * mass, tail - taken[c]);
                const float used = taken[c] < tail ? t : 0.0f;  // past the tail: adds exactly 0
                tail_cost[c] += used * (cost + geo[c]);
                taken[c] += used;
            }
        }
        // The outputs, at most two selects per loop: GCC does not vectorise loops with more.
        const float* z = io.elevation + start;
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            const float g0 = finite(gs[c]) ? gs[c] : 0.0f;
            mean_cost[c] = lethal[c] + scale[c] * (class_part + b * g0 * m.safe_mass);
        }
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            // Unseen cells are unknown unless the geometry is (eq. 5's unknown stays unknown).
            const bool known = finite(z[c]) & finite(pg[c]) & ((pg[c] == 1.0f) | finite(gs[c]));
            known_flag[c] = known ? 1.0f : 0.0f;
        }
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            risk_value[c] = std::min(tail_cost[c] / std::max(taken[c], 1e-12f), 1.0f);
        }
        const auto write = [&](float* out, const float* value) {
            for (std::ptrdiff_t c = 0; c < count; ++c) out[start + c] = known_flag[c] != 0.0f ? value[c] : kNaN;
        };
        for (std::ptrdiff_t c = 0; c < count; ++c) {
            lethal[c] = 1.0f - lethal[c];  // now P(traversable)
            mean_cost[c] = std::min(mean_cost[c], 1.0f);
        }
        write(io.traversable, lethal);
        write(io.expected, mean_cost);
        write(io.risk, risk_value);
        const auto constant = [&](float* out, float value) {
            for (std::ptrdiff_t c = 0; c < count; ++c) out[start + c] = known_flag[c] != 0.0f ? value : kNaN;
        };
        constant(io.sem_mean, m.mean);
        constant(io.sem_std, m.std_dev);
    }
}

}  // namespace hybridtrav::detail
