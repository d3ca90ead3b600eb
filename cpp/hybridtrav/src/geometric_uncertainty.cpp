#include "hybridtrav/geometric_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridtrav/gaussian_tail.hpp"
#include "hybridtrav/plane_fit.hpp"
#include "hybridtrav/uncertainty_windows.hpp"
#include "exceedance_screen.hpp"
#include "filter_step_on_demand.hpp"
#include "lethal_definition_rows.hpp"
#include "vector_clones.hpp"

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

const LayerMatrix& input(GridMap& map, const char* name) {
    if (!map.has_layer(name)) {
        throw std::invalid_argument(std::string("geometric uncertainty needs the layer '") + name +
                                    "' (run the elevation mapper's snapshot and the geometric traversability first)");
    }
    return map.layer(name);
}

// Every output cell is written (each row of the sweep, every column), so a new layer needs no fill.
LayerMatrix& output(GridMap& map, const char* name) {
    if (!map.has_layer(name)) map.add_layer_for_overwrite(name);
    return map.layer(name);
}

// The robot's limits and the spreads' scale factors, passed by value so that the row loops keep
// them in registers (through references every store could alias them, as far as the compiler knows).
struct Limits {
    float inv_sxx, inv_dof2, step_scale2, tan_crit, s_crit, r_crit, h_crit, w1, w2, w3;
    // LethalEvent::kDefinition replaces the filter's step and slope exceedances: their tails are
    // evaluated only where they may decide (P >= 0.5: step z <= kDecidingZ, slope within
    // kDeferredSlopeMargin of its limit); elsewhere p_step keeps kNeedsTail and its z, p_slope
    // kNeedsTan, for the few cells where the definition falls back on the filter's values
    // (lethal_definition_rows.hpp).
    int defer_step_tails;
};

using detail::kNeedsTail;
using detail::screened_exceedance;
using detail::exceed_from_variance;
using detail::kNeedsTan;
using detail::filter_step_variance;

// The three exceedances of one row: screened in vectorised loops, then the tail (or a tan, for a
// slope near its limit) cell by cell where needed. `scratch` holds 3 cols floats, `work` 3 cols ints.
// (kDefinition: the step only where it is read, filter_step_on_demand.hpp; `elevation` is read then)
HYBRIDTRAV_VECTOR_CLONES void exceedance_row(const Limits l, int cols, const float* __restrict slope, const float* __restrict roughness,
                    const float* __restrict step, const float* __restrict elevation, const UncertaintyWindowRow& windows,
                    float* __restrict p_slope, float* __restrict p_rough, float* __restrict p_step, float* __restrict scratch,
                    int* __restrict work) {
    float* __restrict var_g = scratch;
    float* __restrict z_rough = scratch + cols;
    float* __restrict z_step = scratch + 2 * cols;
    int* __restrict deferred_slope = work + 2 * cols;
    const float* __restrict var_max = windows.var_max;
    for (int c = 0; c < cols; ++c) {
        // Slope: tan(s_crit) - tan(s) >= s_crit - s, so a slope more than 8 sd (of the gradient) below
        // its limit in angle is also below it in gradient: no tan needed for most cells.
        var_g[c] = std::max(var_max[c], 0.0f) * l.inv_sxx;
        const float ds = l.s_crit - slope[c];
        const int below = (ds > 0.0f) & (ds * ds > 64.0f * var_g[c]);
        p_slope[c] = below ? 0.0f : kNeedsTan;
    }
    for (int c = 0; c < cols; ++c) {
        // (kDefinition: the filter's slope term is replaced where the definition's gradient is known,
        // nearly everywhere; a slope clearly below its limit (P < 0.5) cannot decide the filter's
        // P_lethal either, so its tan and tail wait for the few cells that read it)
        const float ds = l.s_crit - slope[c];
        deferred_slope[c] = ds > detail::kDeferredSlopeMargin ? l.defer_step_tails : 0;
    }
    for (int c = 0; c < cols; ++c) {
        const float r = roughness[c], v = std::max(var_max[c], 0.0f);
        p_rough[c] = screened_exceedance(r, (r * r + v) * l.inv_dof2, l.r_crit, z_rough[c]);
    }
    if (windows.step_upper == nullptr) {
        detail::filter_step_on_demand(l.h_crit, l.step_scale2, cols, elevation, slope, roughness, step, windows, p_step,
                                      z_step, work);
    } else {
        for (int c = 0; c < cols; ++c) {  // the step's variance first (a loop with fewer selects vectorises)
            z_step[c] = filter_step_variance(windows.step_upper[c], windows.step_raw[c], var_max[c], l.step_scale2);
        }
        for (int c = 0; c < cols; ++c) p_step[c] = screened_exceedance(step[c], z_step[c], l.h_crit, z_step[c]);
    }
    // The cells that need a tan or a tail, listed branch-free first: tested cell by cell, the three
    // unpredictable branches per cell cost more than the row's vectorised loops together.
    int* __restrict need = work;
    int* __restrict listed_cells = work + cols;
    for (int c = 0; c < cols; ++c) {  // (int selects, one per loop: they vectorise)
        const int tail = p_step[c] == kNeedsTail ? 1 : 0;
        const int deferred = z_step[c] > detail::kDecidingZ ? l.defer_step_tails : 0;
        need[c] = tail & (deferred ^ 1);
    }
    for (int c = 0; c < cols; ++c) need[c] |= p_rough[c] == kNeedsTail ? 1 : 0;
    for (int c = 0; c < cols; ++c) need[c] |= (p_slope[c] == kNeedsTan ? 1 : 0) & (deferred_slope[c] ^ 1);
    int listed = 0;
    for (int c = 0; c < cols; ++c) listed += need[c];
    if (listed == 0) return;  // (kDefinition: the usual row)
    listed = 0;
    for (int c = 0; c < cols; ++c) {
        listed_cells[listed] = c;
        listed += need[c];
    }
    for (int i = 0; i < listed; ++i) {
        const int c = listed_cells[i];
        if (p_slope[c] == kNeedsTan && !deferred_slope[c]) {
            p_slope[c] = exceed_from_variance(std::tan(slope[c]), var_g[c], l.tan_crit);
        }
        if (p_rough[c] == kNeedsTail) p_rough[c] = gaussian_upper_tail(z_rough[c]);
        if (p_step[c] == kNeedsTail && !(l.defer_step_tails && z_step[c] > detail::kDecidingZ)) {
            p_step[c] = gaussian_upper_tail(z_step[c]);
        }
    }
}

// P_lethal and the safe cost of one row. Branch-free, every operation unconditional and at most two
// selects per loop (GCC leaves loops with more scalar), so that the loops vectorise; the float
// operations are those of one cell at a time, in the same order. `scratch` holds 2 cols floats.
HYBRIDTRAV_VECTOR_CLONES void combine_row(const Limits l, int cols, const float* __restrict slope, const float* __restrict roughness,
                 const float* __restrict step, const float* __restrict p_slope, const float* __restrict p_rough,
                 const float* __restrict p_step, float* __restrict p_lethal, float* __restrict safe,
                 float* __restrict scratch) {
    float* __restrict partial = scratch;  // (1 - P_s)(1 - P_r), then P_lethal
    float* __restrict cost = scratch + cols;
    if (l.defer_step_tails) {
        // kDefinition reads only which cells are known here (any value but NaN): the definition's
        // P_lethal, or the filter's formed again where it falls back (lethal_definition_rows.cpp).
        std::fill(partial, partial + cols, 0.0f);
    } else {
        for (int c = 0; c < cols; ++c) {  // an unknown term adds nothing to P_lethal...
            const float ks = p_slope[c] == p_slope[c] ? p_slope[c] : 0.0f, kr = p_rough[c] == p_rough[c] ? p_rough[c] : 0.0f;
            partial[c] = (1.0f - ks) * (1.0f - kr);
        }
        for (int c = 0; c < cols; ++c) {
            const float kh = p_step[c] == p_step[c] ? p_step[c] : 0.0f;
            partial[c] = 1.0f - partial[c] * (1.0f - kh);
        }
    }
    for (int c = 0; c < cols; ++c) {  // ... and its full weight to the safe cost
        const float s = slope[c], r = roughness[c];
        const float qs = std::min(s / l.s_crit, 1.0f), qr = std::min(r / l.r_crit, 1.0f);
        cost[c] = l.w1 * (s == s ? qs : 1.0f) + l.w2 * (r == r ? qr : 1.0f);
    }
    for (int c = 0; c < cols; ++c) {
        const float h = step[c];
        const float qh = std::min(h / l.h_crit, 1.0f);
        cost[c] = cost[c] + l.w3 * (h == h ? qh : 1.0f);
    }
    for (int c = 0; c < cols; ++c) {
        // As t_g: a known property at or past its limit decides although others are unknown.
        const float ps = p_slope[c], pr = p_rough[c], ph = p_step[c];
        // (int, not bool: GCC vectorises the select of an int mask, not that of a bool)
        const int all_known = (ps == ps) & (pr == pr) & (ph == ph);
        const int decided = (ps >= 0.5f) | (pr >= 0.5f) | (ph >= 0.5f);  // false for NaN
        p_lethal[c] = (all_known | decided) ? partial[c] : kNaN;
    }
    for (int c = 0; c < cols; ++c) {
        const int known = p_lethal[c] == p_lethal[c];  // P_lethal is never NaN where it is known
        safe[c] = known ? cost[c] : kNaN;
    }
}

}  // namespace

void GeometricUncertaintyConfig::validate() const {
    geometry.validate();
    if (!(std::isfinite(bounds_sigma_factor) && bounds_sigma_factor > 0.0)) {
        throw std::invalid_argument("GeometricUncertaintyConfig.bounds_sigma_factor must be > 0, got " +
                                    std::to_string(bounds_sigma_factor));
    }
    if (lethal_event != LethalEvent::kFilterWindows && lethal_event != LethalEvent::kDefinition) {
        throw std::invalid_argument("GeometricUncertaintyConfig.lethal_event is not a LethalEvent");
    }
    if (!(step_ground_share > 0.0 && step_ground_share <= 1.0)) {
        throw std::invalid_argument("GeometricUncertaintyConfig.step_ground_share must lie in (0, 1], got " +
                                    std::to_string(step_ground_share));
    }
}

float exceed_probability(float mean, float sd, float limit) {
    if (std::isnan(mean)) return kNaN;
    if (!(sd > 0.0f) || !std::isfinite(sd)) return mean > limit ? 1.0f : 0.0f;
    const float z = (limit - mean) / sd;
    if (z > 8.0f) return 0.0f;  // far below the limit: most cells, no erfc needed
    if (z < -8.0f) return 1.0f;
    return 0.5f * std::erfc(z * 0.70710678f);
}

void compute_geometric_uncertainty(GridMap& map, const GeometricUncertaintyConfig& config) {
    config.validate();
    const GeometricConfig& g = config.geometry;
    const double res = map.resolution();
    const int fit_half = window_half_width(g.plane_fit_radius, res);
    const int first_half = window_half_width(g.step_first_radius, res);
    const int second_half = window_half_width(g.step_second_radius, res);
    // (the inputs first: a missing one throws before any output layer exists)
    const LayerMatrix& slope = input(map, "slope");
    const LayerMatrix& roughness = input(map, "roughness");
    const LayerMatrix& step = input(map, "step_height");
    const LayerMatrix& variance = input(map, "variance");
    const LayerMatrix& lower = input(map, "lower_bound");
    const LayerMatrix& upper = input(map, "upper_bound");
    const LayerMatrix& elevation = input(map, "elevation");

    const double side = 2.0 * fit_half + 1.0;
    const double sxx = res * res * side * fit_half * (fit_half + 1.0) * side / 3.0;
    const float inv_sxx = static_cast<float>(1.0 / sxx);
    const float inv_dof2 = static_cast<float>(1.0 / (2.0 * (side * side - 3.0)));
    const float step_scale2 = static_cast<float>(1.0 / (2.0 * config.bounds_sigma_factor * config.bounds_sigma_factor));
    const float tan_crit = static_cast<float>(std::tan(g.critical_slope));
    const auto s_crit = static_cast<float>(g.critical_slope), r_crit = static_cast<float>(g.critical_roughness),
               h_crit = static_cast<float>(g.critical_step);
    const auto w1 = static_cast<float>(g.weight_slope), w2 = static_cast<float>(g.weight_roughness),
               w3 = static_cast<float>(g.weight_step);

    LayerMatrix& p_slope = output(map, kSlopeExceedProbability);
    LayerMatrix& p_rough = output(map, kRoughnessExceedProbability);
    LayerMatrix& p_step = output(map, kStepExceedProbability);
    LayerMatrix& p_lethal = output(map, kGeometricLethalProbability);
    LayerMatrix& safe = output(map, kGeometricSafeCost);
    // One streaming sweep gives the three window maxima row by row (uncertainty_windows.hpp: the
    // step's windows over the bounds and, for the spread, over the elevation itself, i.e. the step
    // before its n_crit correction, so that the correction, which lowers the step, is not read as
    // uncertainty).
    const bool definition = config.lethal_event == LethalEvent::kDefinition;
    const Limits limits{inv_sxx, inv_dof2, step_scale2, tan_crit, s_crit, r_crit, h_crit, w1, w2, w3, definition ? 1 : 0};
    const int cols = static_cast<int>(slope.cols());
    detail::DefinitionLimits definition_limits;
    definition_limits.h_crit = h_crit;
    definition_limits.tan_crit = tan_crit;
    definition_limits.inv_sxx = inv_sxx;
    definition_limits.step_scale2 = step_scale2;
    definition_limits.ground_share = static_cast<float>(config.step_ground_share);
    definition_limits.run = static_cast<float>(fit_half * res);
    definition_limits.run2 = static_cast<float>((fit_half * res) * (fit_half * res));
    definition_limits.half = fit_half;
    const std::size_t per_column = 3 + (definition ? detail::kDefinitionScratchPerColumn : 0);
    std::vector<float> scratch(per_column * static_cast<std::size_t>(cols));
    std::vector<int> work(3 * static_cast<std::size_t>(cols));
    std::vector<float> gradient_rows(definition ? 2 * static_cast<std::size_t>(fit_half + 1) * cols : 0);
    const auto cell_row = [&](const UncertaintyWindowRow& windows) {
        const Eigen::Index offset = static_cast<Eigen::Index>(windows.row) * cols;
        const float *s = slope.data() + offset, *r = roughness.data() + offset, *h = step.data() + offset;
        float *ps = p_slope.data() + offset, *pr = p_rough.data() + offset, *ph = p_step.data() + offset;
        exceedance_row(limits, cols, s, r, h, elevation.data() + offset, windows, ps, pr, ph, scratch.data(), work.data());
        combine_row(limits, cols, s, r, h, ps, pr, ph, p_lethal.data() + offset, safe.data() + offset, scratch.data());
        if (definition) {  // after combine_row: the safe cost and which cells are known stay the filter's
            // (exceedance_row left the filter step's z in scratch[2 cols, 3 cols); combine_row used less)
            const detail::DefinitionRow io{windows.row, &windows, s, pr, scratch.data() + 2 * cols, ps, ph,
                                           p_lethal.data() + offset, gradient_rows.data()};
            detail::definition_row(definition_limits, elevation, variance, io, scratch.data() + 3 * cols);
        }
    };
    // (kDefinition reads the filter's second window at a few cells only: formed there, on demand)
    // (kDefinition's step is the cost layer's: with the mapper's centre heights where the map has them)
    const std::string centre_name = GeometricLayers{}.centre_height;
    const LayerMatrix* centre = definition && map.has_layer(centre_name) ? &map.layer(centre_name) : nullptr;
    sweep_uncertainty_windows(variance, lower, upper, elevation, {fit_half, first_half, second_half, definition}, cell_row,
                              centre);
}

}  // namespace hybridtrav
