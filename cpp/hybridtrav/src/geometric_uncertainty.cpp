#include "hybridtrav/geometric_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hybridtrav/plane_fit.hpp"
#include "hybridtrav/sliding_extrema.hpp"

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

LayerMatrix& output(GridMap& map, const char* name) {
    if (!map.has_layer(name)) map.add_layer(name);
    return map.layer(name);
}

// P(x > limit) for x ~ N(mean, var) without a square root or erfc for values more than 8 sd from the
// limit (most cells of a map): the hot-loop form of exceed_probability.
inline float exceed_from_variance(float mean, float var, float limit) {
    if (std::isnan(mean)) return kNaN;
    const float d = limit - mean;
    if (!(var > 0.0f) || !std::isfinite(var)) return d < 0.0f ? 1.0f : 0.0f;
    if (d * d > 64.0f * var) return d > 0.0f ? 0.0f : 1.0f;
    return 0.5f * std::erfc(d / std::sqrt(var) * 0.70710678f);
}

}  // namespace

void GeometricUncertaintyConfig::validate() const {
    geometry.validate();
    if (!(std::isfinite(bounds_sigma_factor) && bounds_sigma_factor > 0.0)) {
        throw std::invalid_argument("GeometricUncertaintyConfig.bounds_sigma_factor must be > 0, got " +
                                    std::to_string(bounds_sigma_factor));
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
    for (const char* name : {kSlopeExceedProbability, kRoughnessExceedProbability, kStepExceedProbability,
                             kGeometricLethalProbability, kGeometricSafeCost}) {
        if (!map.has_layer(name)) map.add_layer(name);
    }
    const LayerMatrix& slope = input(map, "slope");
    const LayerMatrix& roughness = input(map, "roughness");
    const LayerMatrix& step = input(map, "step_height");
    const LayerMatrix& variance = input(map, "variance");
    const LayerMatrix& lower = input(map, "lower_bound");
    const LayerMatrix& upper = input(map, "upper_bound");

    LayerMatrix var_max(map.rows(), map.cols()), up(map.rows(), map.cols()), low(map.rows(), map.cols());
    sliding_max(variance, fit_half, var_max);
    sliding_max(upper, first_half, up);
    sliding_min(lower, first_half, low);
    up -= low;  // the step's first window over the bounds: max(upper) - min(lower)
    LayerMatrix step_upper(map.rows(), map.cols());
    sliding_max(up, second_half, step_upper);
    // The same windows over the elevation itself (the step before its n_crit correction): the spread
    // is upper - this, so that the correction, which lowers the step, does not read as uncertainty.
    sliding_range(input(map, "elevation"), first_half, low);
    LayerMatrix step_raw(map.rows(), map.cols());
    sliding_max(low, second_half, step_raw);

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
    const Eigen::Index cells = slope.size();
    for (Eigen::Index i = 0; i < cells; ++i) {
        const float s = slope.data()[i], r = roughness.data()[i], h = step.data()[i];
        const float v = std::max(var_max.data()[i], 0.0f);
        // Slope: tan(s_crit) - tan(s) >= s_crit - s, so a slope more than 8 sd (of the gradient) below
        // its limit in angle is also below it in gradient: no tan needed for most cells.
        const float var_g = v * inv_sxx;
        const float ds = s_crit - s;
        const float ps = (ds > 0.0f && ds * ds > 64.0f * var_g) ? 0.0f : exceed_from_variance(std::tan(s), var_g, tan_crit);
        const float pr = exceed_from_variance(r, (r * r + v) * inv_dof2, r_crit);
        const float spread = step_upper.data()[i] - step_raw.data()[i];
        const float var_h = std::isfinite(spread) ? spread * spread * step_scale2 : 2.0f * v;
        const float ph = exceed_from_variance(h, spread < 0.0f ? 0.0f : var_h, h_crit);
        p_slope.data()[i] = ps;
        p_rough.data()[i] = pr;
        p_step.data()[i] = ph;
        const bool all_known = !std::isnan(ps) && !std::isnan(pr) && !std::isnan(ph);
        // As t_g: a known property at or past its limit decides although others are unknown; the
        // unknown terms then add nothing to P_lethal and their full weight to the safe cost.
        const bool decided = (ps >= 0.5f) || (pr >= 0.5f) || (ph >= 0.5f);  // false for NaN
        if (!all_known && !decided) {
            p_lethal.data()[i] = kNaN;
            safe.data()[i] = kNaN;
            continue;
        }
        const auto keep = [](float p) { return std::isnan(p) ? 0.0f : p; };
        p_lethal.data()[i] = 1.0f - (1.0f - keep(ps)) * (1.0f - keep(pr)) * (1.0f - keep(ph));
        const auto term = [](float value, float limit) { return std::isnan(value) ? 1.0f : std::min(value / limit, 1.0f); };
        safe.data()[i] = w1 * term(s, s_crit) + w2 * term(r, r_crit) + w3 * term(h, h_crit);
    }
}

}  // namespace hybridtrav
