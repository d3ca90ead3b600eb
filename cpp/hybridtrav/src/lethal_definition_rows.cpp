// The definition's step, slope and lethal probability of one map row (see lethal_definition_rows.hpp).
//
// The loops are written as in geometric_uncertainty.cpp: one simple pass per quantity over the row,
// selects instead of branches, so that GCC vectorises them; the normal tail is evaluated for the
// whole row in one vectorised pass (gaussian_tail_rows.hpp).
#include "lethal_definition_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "exceedance_screen.hpp"
#include "hybridtrav/gaussian_tail.hpp"
#include "hybridtrav/gaussian_tail_rows.hpp"
#include "vector_clones.hpp"

namespace hybridtrav::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kFloatMax = std::numeric_limits<float>::max();

// The height variance as the model reads it: unknown or negative counts as 0 (no spread), +inf as
// the largest float.
inline float clean_variance(float v) { return v > 0.0f ? std::min(v, kFloatMax) : 0.0f; }

// The gentler of forward differences f and backward differences b (slopes, m/m) and the variance of
// the chosen one, per cell: where they agree in sign the smaller in size (the backward one on a tie),
// 0 where they disagree (a ridge or a trough: the ground under the cell is level), the known one
// where only one is (NaN where neither). At most two selects per loop, so that GCC vectorises them.
HYBRIDTRAV_VECTOR_CLONES void gentler(int cols, const float* __restrict f, const float* __restrict b, const float* __restrict vf,
             const float* __restrict vb, float* __restrict g, float* __restrict v) {
    // (one store per loop, each value loaded into a local first: GCC if-converts a chain of selects
    // feeding one store, not selects feeding two, nor a select between two array elements)
    for (int c = 0; c < cols; ++c) {
        const float fc = f[c], bc = b[c];
        const float agreed = std::fabs(fc) < std::fabs(bc) ? fc : bc;
        const float both = fc * bc > 0.0f ? agreed : 0.0f;
        const float one_known = fc != fc ? bc : fc;  // (both unknown: NaN)
        g[c] = (fc != fc) | (bc != bc) ? one_known : both;
    }
    for (int c = 0; c < cols; ++c) {
        const float fc = f[c], bc = b[c], vfc = vf[c], vbc = vb[c];
        const float chosen = std::fabs(fc) < std::fabs(bc) ? vfc : vbc;
        const float only_forward = (bc != bc) & (fc == fc) ? vfc : chosen;
        v[c] = fc != fc ? vbc : only_forward;
    }
}

// The filter's slope exceedance of cell c, evaluated if it was deferred (as exceedance_row would).
float filter_slope(const DefinitionLimits& l, const DefinitionRow& io, const float* old_slope, int c) {
    if (old_slope[c] != kNeedsTan) return old_slope[c];
    const float var_g = std::max(io.windows->var_max[c], 0.0f) * l.inv_sxx;
    return exceed_from_variance(std::tan(io.filter_slope[c]), var_g, l.tan_crit);
}

// The filter's P_lethal of one cell, as combine_row (geometric_uncertainty.cpp) forms it, with its
// step tail evaluated if it was deferred.
float filter_lethal(float p_slope, float p_rough, float p_step, float z_step) {
    if (p_step == kNeedsTail) p_step = gaussian_upper_tail(z_step);
    const float ks = p_slope == p_slope ? p_slope : 0.0f, kr = p_rough == p_rough ? p_rough : 0.0f;
    const float kh = p_step == p_step ? p_step : 0.0f;
    return 1.0f - (1.0f - ks) * (1.0f - kr) * (1.0f - kh);
}

}  // namespace

// (the limits by value: through a reference every store in the row loops could alias them, and GCC
// would reload them instead of vectorising)
HYBRIDTRAV_VECTOR_CLONES void definition_row(const DefinitionLimits l, const LayerMatrix& elevation, const LayerMatrix& variance,
                    const DefinitionRow& io, float* scratch) {
    const int rows = static_cast<int>(elevation.rows()), cols = static_cast<int>(elevation.cols());
    const int h = l.half, row = io.row;
    const float run = l.run, run2 = l.run2;
    const auto row_of = [cols](const LayerMatrix& m, int r) { return m.data() + static_cast<std::size_t>(r) * cols; };
    const float* __restrict z = row_of(elevation, row);
    const float* __restrict v = row_of(variance, row);
    const auto take = [&](int i) { return scratch + static_cast<std::ptrdiff_t>(i) * cols; };
    float *__restrict f = take(0), *__restrict b = take(1), *__restrict vf = take(2), *__restrict vb = take(3);
    float *__restrict gx = take(4), *__restrict vx = take(5), *__restrict gy = take(6), *__restrict vy = take(7);
    float *__restrict z_slope = take(8), *__restrict z_step = take(9), *__restrict own = take(10);
    float *__restrict old_slope = take(11), *__restrict old_step = take(12);
    float* __restrict p_slope = io.p_slope;
    float* __restrict p_step = io.p_step;
    float* __restrict p_lethal = io.p_lethal;
    std::copy(p_slope, p_slope + cols, old_slope);
    std::copy(p_step, p_step + cols, old_step);
    for (int c = 0; c < cols; ++c) own[c] = clean_variance(v[c]);

    // x (along the row): differences over h columns; beyond the row's ends unknown.
    const int inner = std::max(cols - h, 0), edge = std::min(h, cols);
    for (int c = 0; c < inner; ++c) {
        f[c] = (z[c + h] - z[c]) / run;
        vf[c] = (own[c] + own[c + h]) / run2;
    }
    std::fill(f + inner, f + cols, kNaN);
    std::fill(vf + inner, vf + cols, kNaN);
    std::fill(b, b + edge, kNaN);
    std::fill(vb, vb + edge, kNaN);
    // The backward difference of column c is the forward one of column c - h: the same operands (and
    // v_a + v_b = v_b + v_a exactly), so copied rather than divided again.
    if (cols > h) {
        std::copy(f, f + (cols - h), b + h);
        std::copy(vf, vf + (cols - h), vb + h);
    }
    gentler(cols, f, b, vf, vb, gx, vx);
    // y (across the rows): the rows h above and below, when they exist. The difference to the row
    // below is kept in a ring of h + 1 rows: h rows on, it is that row's difference to the row above.
    float* __restrict down_f = io.gradient_rows + static_cast<std::ptrdiff_t>(row % (h + 1)) * 2 * cols;
    float* __restrict down_v = down_f + cols;
    if (row + h < rows) {
        const float *__restrict down = row_of(elevation, row + h), *__restrict v_down = row_of(variance, row + h);
        for (int c = 0; c < cols; ++c) {
            down_f[c] = (down[c] - z[c]) / run;
            down_v[c] = (own[c] + clean_variance(v_down[c])) / run2;
        }
    } else {
        std::fill(down_f, down_f + cols, kNaN);
        std::fill(down_v, down_v + cols, kNaN);
    }
    const float* up_f = b;
    const float* up_v = vb;
    if (row - h >= 0) {
        up_f = io.gradient_rows + static_cast<std::ptrdiff_t>((row - h) % (h + 1)) * 2 * cols;
        up_v = up_f + cols;
    } else {
        std::fill(b, b + cols, kNaN);
        std::fill(vb, vb + cols, kNaN);
    }
    gentler(cols, down_f, up_f, down_v, up_v, gy, vy);

    // |g| against tan(s_crit), with the larger axis variance (an axis with none known counts as -1:
    // the other's); where the gradient is unknown the filter's plane-fit value stays.
    for (int c = 0; c < cols; ++c) {
        const float x = vx[c], y = vy[c];
        const float a = x == x ? x : -1.0f, d = y == y ? y : -1.0f;
        vx[c] = std::max(a, d);
    }
    for (int c = 0; c < cols; ++c) {
        const float x = gx[c], y = gy[c];
        gy[c] = screened_exceedance(std::sqrt(x * x + y * y), vx[c], l.tan_crit, z_slope[c]);
    }
    for (int c = 0; c < cols; ++c) {
        const float zc = z[c], old = old_slope[c], p = gy[c];
        const float filter = zc - zc == 0.0f ? old : kNaN;
        p_slope[c] = p == p ? p : filter;
    }
    // The filter's deferred value where it stays: a few edge cells, found by a vectorised count first
    // (a branch per cell cost more than the loops around it).
    int deferred = 0;
    for (int c = 0; c < cols; ++c) deferred += p_slope[c] == kNeedsTan ? 1 : 0;
    for (int c = 0; deferred > 0 && c < cols; ++c) {
        if (p_slope[c] == kNeedsTan) p_slope[c] = filter_slope(l, io, old_slope, c);
    }
    // The wheel window's step (NaN where the cell's own elevation is unknown): the cost layer's
    // (wheel_step: with centre heights the larger of their range and the elevations'), its spread that
    // of the elevations' range under the bounds (the centre heights have no bounds of their own).
    float* __restrict range = f;
    float* __restrict var = b;
    float* __restrict mean = vf;
    const float* __restrict wheel_range = io.windows->wheel_range;
    const float* __restrict wheel_step = io.windows->wheel_step;
    const float* __restrict wheel_upper = io.windows->wheel_upper;
    for (int c = 0; c < cols; ++c) {
        const float zc = z[c], r = wheel_range[c];
        range[c] = zc - zc == 0.0f ? r : kNaN;
    }
    for (int c = 0; c < cols; ++c) {
        const float zc = z[c], r = wheel_step[c];
        mean[c] = zc - zc == 0.0f ? r : kNaN;
    }
    for (int c = 0; c < cols; ++c) {
        const float spread = wheel_upper[c] - range[c], o = own[c];
        const float from_bounds = spread < 0.0f ? 0.0f : spread * spread * l.step_scale2;
        var[c] = spread - spread == 0.0f ? from_bounds : 2.0f * o;
    }
    for (int c = 0; c < cols; ++c) p_step[c] = screened_exceedance(mean[c], var[c], l.h_crit, z_step[c]);
    // The cells near a limit take the tail: on a realistic map nearly all of them, for both terms,
    // so the whole row is evaluated in a vectorised pass (gaussian_tail_rows.hpp) and selected.
    gaussian_upper_tail_row(z_slope, z_slope, cols);
    gaussian_upper_tail_row(z_step, z_step, cols);
    for (int c = 0; c < cols; ++c) {
        const float p = p_slope[c], tail = z_slope[c];
        p_slope[c] = p == kNeedsTail ? tail : p;
    }
    for (int c = 0; c < cols; ++c) {
        const float p = p_step[c], tail = z_step[c];
        p_step[c] = p == kNeedsTail ? tail : p;
    }
    for (int c = 0; c < cols; ++c) p_step[c] = l.ground_share * p_step[c];

    // P_lethal = 1 - (1 - P_s)(1 - P_h); unknown here: the filter's value; unknown there: NaN.
    const float step_decides = 0.5f * l.ground_share;
    float* __restrict combined = gx;
    float* __restrict known = gy;
    for (int c = 0; c < cols; ++c) {
        const float ps = p_slope[c], ph = p_step[c];
        const float ks = ps == ps ? ps : 0.0f, kh = ph == ph ? ph : 0.0f;
        combined[c] = 1.0f - (1.0f - ks) * (1.0f - kh);
    }
    for (int c = 0; c < cols; ++c) {
        const float ps = p_slope[c], ph = p_step[c];
        const int decided = ((ps == ps) & (ph == ph)) | (ps >= 0.5f) | (ph >= step_decides);
        known[c] = decided ? 1.0f : 0.0f;
    }
    for (int c = 0; c < cols; ++c) {
        const float filter = p_lethal[c], k = known[c], value_if_known = combined[c];
        const float value = k != 0.0f ? value_if_known : filter;
        p_lethal[c] = filter == filter ? value : kNaN;
    }
    // Where the definition does not decide but the filter does, the filter's value, with its step tail if
    // it was deferred. (In exact arithmetic no such cell exists: without a plane fit the filter decides
    // only by its step, over h_crit, and then the wheel window's range is over h_crit too; kept for the
    // rounding at the limit, as the Python reference has it.)
    int fall_back = 0;
    for (int c = 0; c < cols; ++c) fall_back += (known[c] == 0.0f) & (p_lethal[c] == p_lethal[c]) ? 1 : 0;
    for (int c = 0; fall_back > 0 && c < cols; ++c) {
        if (known[c] == 0.0f && p_lethal[c] == p_lethal[c]) {
            p_lethal[c] = filter_lethal(filter_slope(l, io, old_slope, c), io.p_rough[c], old_step[c], io.z_filter_step[c]);
        }
    }
}

}  // namespace hybridtrav::detail
