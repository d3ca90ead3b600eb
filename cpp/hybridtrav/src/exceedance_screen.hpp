#pragma once
// The vectorisable first pass of an exceedance probability P(x > limit), x ~ N(mean, var)
// (private to the geometric uncertainty's row loops).
//
// Most cells of a map are many standard deviations from a limit, or have no spread at all, and need
// no tail evaluation; the row loops screen them branch-free (selects of int masks, so that GCC
// vectorises them) and leave only the cells near a limit to a scalar pass of gaussian_upper_tail.

#include <algorithm>
#include <cmath>
#include <limits>

#include "hybridtrav/gaussian_tail.hpp"

namespace hybridtrav::detail {

/// Marks a cell whose probability is gaussian_upper_tail(z) of the z the screen wrote.
inline constexpr float kNeedsTail = -1.0f;
/// Marks a slope near its limit: its tan and then the tail (exceed_from_variance).
inline constexpr float kNeedsTan = -2.0f;

/// P(x > limit) for x ~ N(mean, var) without a square root or a tail evaluation for values more than
/// 8 sd from the limit: the hot-loop form of exceed_probability, with the tabulated tail
/// (gaussian_tail.hpp, within 4e-8 of erfc) instead of std::erfc.
inline float exceed_from_variance(float mean, float var, float limit) {
    if (std::isnan(mean)) return std::numeric_limits<float>::quiet_NaN();
    const float d = limit - mean;
    if (!(var > 0.0f) || !std::isfinite(var)) return d < 0.0f ? 1.0f : 0.0f;
    if (d * d > 64.0f * var) return d > 0.0f ? 0.0f : 1.0f;
    return gaussian_upper_tail(d / std::sqrt(var));
}

/// The probability, or kNeedsTail where the tail must be evaluated at `z` (= (limit - mean) /
/// sqrt(var)); var <= 0 or not finite: the hard threshold (mean > limit); more than 8 sd from the
/// limit: 0 or 1 (Q(8) = 6e-16); NaN mean: NaN.
inline float screened_exceedance(float mean, float var, float limit, float& z) {
    const float d = limit - mean;
    const int hard = !(var > 0.0f) | !(var - var == 0.0f);  // sd 0 or not finite: the hard threshold
    const int far = d * d > 64.0f * var;
    const float hard_value = d < 0.0f ? 1.0f : 0.0f;
    const float far_value = d > 0.0f ? 0.0f : 1.0f;
    z = d / std::sqrt(var);
    const float value = hard ? hard_value : (far ? far_value : kNeedsTail);
    return mean == mean ? value : std::numeric_limits<float>::quiet_NaN();
}

/// The variance of the filter's step from its second window's bounds: the spread upper - raw squared
/// times step_scale2; 2 var_max (the larger window variance) where the spread is not finite; 0 where it
/// is negative. Shared by the vectorised row loop and the per-cell on-demand path (the same bits).
inline float filter_step_variance(float upper, float raw, float var_max, float step_scale2) {
    const float v = std::max(var_max, 0.0f);
    const float spread = upper - raw;
    const float var_h = spread - spread == 0.0f ? spread * spread * step_scale2 : 2.0f * v;
    return spread < 0.0f ? 0.0f : var_h;
}

}  // namespace hybridtrav::detail
