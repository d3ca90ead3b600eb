// The filter's step where the lethal definition reads it (see filter_step_on_demand.hpp).
#include "filter_step_on_demand.hpp"

#include <limits>

#include "exceedance_screen.hpp"
#include "vector_clones.hpp"

namespace hybridtrav::detail {

HYBRIDTRAV_VECTOR_CLONES void filter_step_on_demand(float h_crit, float step_scale2, int cols, const float* __restrict elevation,
                                                    const float* __restrict slope, const float* __restrict roughness,
                                                    const float* __restrict step, const UncertaintyWindowRow& windows,
                                                    float* __restrict p_step, float* __restrict z_step, int* __restrict work) {
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    constexpr float kInf = std::numeric_limits<float>::infinity();
    int* __restrict read = work;
    for (int c = 0; c < cols; ++c) {
        const float h = step[c];
        p_step[c] = h == h ? kNeedsTail : kNaN;
        z_step[c] = kInf;
    }
    for (int c = 0; c < cols; ++c) {  // (x - x == 0: finite; int selects, so that the loop vectorises)
        const float z = elevation[c], s = slope[c], r = roughness[c], h = step[c];
        const int all_finite = (z - z == 0.0f) & (s - s == 0.0f) & (r - r == 0.0f);
        read[c] = (h == h) & (all_finite ^ 1);
    }
    int count = 0;
    for (int c = 0; c < cols; ++c) count += read[c];
    for (int c = 0; count > 0 && c < cols; ++c) {
        if (!read[c]) continue;
        float upper, raw;
        second_window_at(windows, c, upper, raw);
        // (exceedance_row's step loops, for one cell)
        const float variance = filter_step_variance(upper, raw, windows.var_max[c], step_scale2);
        p_step[c] = screened_exceedance(step[c], variance, h_crit, z_step[c]);
        --count;
    }
}

}  // namespace hybridtrav::detail
