// The definition's step, slope and lethal probability of one map row (see lethal_definition_rows.hpp).
//
// The loops are written as in geometric_uncertainty.cpp: one simple pass per quantity over the row,
// selects instead of branches, so that GCC vectorises them; only the cells near a limit take the
// tabulated tail, in a scalar pass at the end.
#include "lethal_definition_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "exceedance_screen.hpp"
#include "hybridtrav/gaussian_tail.hpp"

namespace hybridtrav::detail {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kFloatMax = std::numeric_limits<float>::max();

// The height variance as the model reads it: unknown or negative counts as 0 (no spread), +inf as
// the largest float.
inline float clean_variance(float v) { return v > 0.0f ? std::min(v, kFloatMax) : 0.0f; }

// The gentler of a forward difference f and a backward difference b (slopes, m/m) and the variance
// of the chosen one: where they agree in sign the smaller in size (the backward one on a tie), 0
// where they disagree (a ridge or a trough: the ground under the cell is level), the known one
// where only one is (NaN where neither).
inline void gentler(float f, float b, float vf, float vb, float& g, float& v) {
    const int f_unknown = f != f, b_unknown = b != b;
    const int use_forward = std::fabs(f) < std::fabs(b);
    const float agreed = use_forward ? f : b;
    const float both = f * b > 0.0f ? agreed : 0.0f;
    const float both_var = use_forward ? vf : vb;
    g = f_unknown ? b : (b_unknown ? f : both);
    v = f_unknown ? vb : (b_unknown ? vf : both_var);
}

}  // namespace

void definition_row(const DefinitionLimits& l, int row, const LayerMatrix& elevation, const LayerMatrix& variance,
                    const UncertaintyWindowRow& windows, float* __restrict p_slope, float* __restrict p_step,
                    float* __restrict p_lethal, float* __restrict scratch) {
    const int rows = static_cast<int>(elevation.rows()), cols = static_cast<int>(elevation.cols());
    const int h = l.half;
    const auto row_of = [cols](const LayerMatrix& m, int r) { return m.data() + static_cast<std::size_t>(r) * cols; };
    const float* __restrict z = row_of(elevation, row);
    const float* __restrict v = row_of(variance, row);
    float* __restrict forward = scratch;
    float* __restrict backward = scratch + cols;
    float* __restrict gx = scratch + 2 * static_cast<std::ptrdiff_t>(cols);
    float* __restrict vx = scratch + 3 * static_cast<std::ptrdiff_t>(cols);
    float* __restrict gy = scratch + 4 * static_cast<std::ptrdiff_t>(cols);
    float* __restrict vy = scratch + 5 * static_cast<std::ptrdiff_t>(cols);
    float* __restrict z_slope = scratch + 6 * static_cast<std::ptrdiff_t>(cols);
    float* __restrict z_step = scratch + 7 * static_cast<std::ptrdiff_t>(cols);

    // x (along the row): differences over h columns; beyond the row's ends unknown.
    const int inner = std::max(cols - h, 0);
    for (int c = 0; c < inner; ++c) forward[c] = (z[c + h] - z[c]) / l.run;
    for (int c = inner; c < cols; ++c) forward[c] = kNaN;
    for (int c = 0; c < std::min(h, cols); ++c) backward[c] = kNaN;
    for (int c = h; c < cols; ++c) backward[c] = (z[c] - z[c - h]) / l.run;
    for (int c = 0; c < cols; ++c) {
        const float own = clean_variance(v[c]);
        const float vf = c + h < cols ? (own + clean_variance(v[std::min(c + h, cols - 1)])) / l.run2 : kNaN;
        const float vb = c - h >= 0 ? (own + clean_variance(v[std::max(c - h, 0)])) / l.run2 : kNaN;
        gentler(forward[c], backward[c], vf, vb, gx[c], vx[c]);
    }
    // y (across the rows): the rows h above and below, when they exist.
    const float* up = row - h >= 0 ? row_of(elevation, row - h) : nullptr;
    const float* down = row + h < rows ? row_of(elevation, row + h) : nullptr;
    const float* v_up = up ? row_of(variance, row - h) : nullptr;
    const float* v_down = down ? row_of(variance, row + h) : nullptr;
    for (int c = 0; c < cols; ++c) {
        const float own = clean_variance(v[c]);
        const float f = down ? (down[c] - z[c]) / l.run : kNaN;
        const float b = up ? (z[c] - up[c]) / l.run : kNaN;
        const float vf = down ? (own + clean_variance(v_down[c])) / l.run2 : kNaN;
        const float vb = up ? (own + clean_variance(v_up[c])) / l.run2 : kNaN;
        gentler(f, b, vf, vb, gy[c], vy[c]);
    }
    // |g| against tan(s_crit), with the larger axis variance (fmax: an axis beyond the map's edge
    // has none); an axis without a known side leaves the filter's plane-fit value (already in p_slope).
    for (int c = 0; c < cols; ++c) {
        const float mean = std::sqrt(gx[c] * gx[c] + gy[c] * gy[c]);
        const float p = screened_exceedance(mean, std::fmax(vx[c], vy[c]), l.tan_crit, z_slope[c]);
        const float filter = z[c] - z[c] == 0.0f ? p_slope[c] : kNaN;
        p_slope[c] = p == p ? p : filter;
    }
    // The wheel window's step (NaN where the cell's own elevation is unknown).
    for (int c = 0; c < cols; ++c) {
        const float range = z[c] - z[c] == 0.0f ? windows.wheel_range[c] : kNaN;
        const float spread = windows.wheel_upper[c] - range;
        const float from_bounds = spread < 0.0f ? 0.0f : spread * spread * l.step_scale2;
        const float var = spread - spread == 0.0f ? from_bounds : 2.0f * clean_variance(v[c]);
        p_step[c] = screened_exceedance(range, var, l.h_crit, z_step[c]);
    }
    for (int c = 0; c < cols; ++c) {  // the cells near a limit
        if (p_slope[c] == kNeedsTail) p_slope[c] = gaussian_upper_tail(z_slope[c]);
        if (p_step[c] == kNeedsTail) p_step[c] = gaussian_upper_tail(z_step[c]);
    }
    for (int c = 0; c < cols; ++c) p_step[c] = l.ground_share * p_step[c];
    const float step_decides = 0.5f * l.ground_share;
    for (int c = 0; c < cols; ++c) {
        const float ps = p_slope[c], ph = p_step[c], filter = p_lethal[c];
        const float ks = ps == ps ? ps : 0.0f, kh = ph == ph ? ph : 0.0f;
        const float combined = 1.0f - (1.0f - ks) * (1.0f - kh);
        const int known = ((ps == ps) & (ph == ph)) | (ps >= 0.5f) | (ph >= step_decides);
        const float definition = known ? combined : filter;  // unknown here: the filter's value
        p_lethal[c] = filter == filter ? definition : kNaN;
    }
}

}  // namespace hybridtrav::detail
