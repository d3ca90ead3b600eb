#pragma once
// The risk layers as main computed them before the speed work of issue 15 (commit 1ec6360), kept
// verbatim as the specification the fast implementation is tested against
// (risk_speed_equivalence_test.cpp): six whole-map sliding passes, std::erfc, one cell at a time.
// Test code only; not compiled into the library.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridtrav/class_counts.hpp"
#include "hybridtrav/geometric_uncertainty.hpp"
#include "hybridtrav/plane_fit.hpp"
#include "hybridtrav/risk_fusion.hpp"
#include "hybridtrav/sliding_extrema.hpp"

namespace hybridtrav::reference {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

inline const LayerMatrix& input(GridMap& map, const char* name) {
    if (!map.has_layer(name)) {
        throw std::invalid_argument(std::string("geometric uncertainty needs the layer '") + name +
                                    "' (run the elevation mapper's snapshot and the geometric traversability first)");
    }
    return map.layer(name);
}

inline LayerMatrix& output(GridMap& map, const char* name) {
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


inline void require(bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
}

// Storage offset of (row, col) = rows[row] + cols[col], for any circular-buffer state of `map`.
struct Offsets {
    std::vector<std::ptrdiff_t> rows, cols;
    explicit Offsets(const GridMap& map) : rows(static_cast<std::size_t>(map.rows())), cols(static_cast<std::size_t>(map.cols())) {
        const auto origin = static_cast<std::ptrdiff_t>(map.storage_offset({0, 0}));
        for (int r = 0; r < map.rows(); ++r) rows[static_cast<std::size_t>(r)] = static_cast<std::ptrdiff_t>(map.storage_offset({r, 0}));
        for (int c = 0; c < map.cols(); ++c) {
            cols[static_cast<std::size_t>(c)] = static_cast<std::ptrdiff_t>(map.storage_offset({0, c})) - origin;
        }
    }
};

inline const float* read(const GridMap& map, const char* name, const char* which) {
    require(map.has_layer(name), std::string("risk fusion needs the layer '") + name + "' in the " + which +
                                     " (compute the geometric uncertainty first)");
    return map.raw_data(name);
}


inline void reference_geometric_uncertainty(GridMap& map, const GeometricUncertaintyConfig& config) {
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

inline void reference_risk(GridMap& map, const GridMap& evidence, const RiskFusionConfig& config) {
    config.validate();
    const GridGeometry& g = map.geometry();
    const GridGeometry& ge = evidence.geometry();
    require(g.rows == ge.rows && g.cols == ge.cols && g.resolution == ge.resolution && g.origin.x == ge.origin.x &&
                g.origin.y == ge.origin.y,
            "risk fusion: the evidence map must have the map's size, resolution and position (move it first)");
    const float* elevation = read(map, "elevation", "map");
    const float* p_geo = read(map, "geometric_lethal_probability", "map");
    const float* safe = read(map, "geometric_safe_cost", "map");
    const std::size_t k_count = config.class_ids.size();
    std::vector<const float*> counts(k_count, nullptr);  // nullptr: no count layer, never observed
    // The projector's total decayed count says which cells were ever observed: the counts of the
    // others (most of the map) need not be read. Without it every count layer is read.
    const float* seen_total = evidence.has_layer("semantic_evidence_total") ? evidence.raw_data("semantic_evidence_total") : nullptr;
    for (std::size_t k = 0; k < k_count; ++k) {
        const std::string name = class_count_layer(config.class_ids[k]);
        if (evidence.has_layer(name)) counts[k] = evidence.raw_data(name);
    }
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        if (!map.has_layer(name)) map.add_layer(name);
    }
    float* traversable = map.raw_data(kTraversableProbability);
    float* expected = map.raw_data(kExpectedCost);
    float* risk = map.raw_data(kRiskCost);
    float* sem_mean = map.raw_data(kSemanticExpectedCost);
    float* sem_std = map.raw_data(kSemanticCostStd);

    // Non-lethal classes, most expensive first: the CVaR's visiting order after the lethal mass.
    std::vector<float> cost(k_count), prior(k_count);
    std::vector<bool> lethal(k_count);
    std::vector<std::size_t> safe_order;
    for (std::size_t k = 0; k < k_count; ++k) {
        cost[k] = static_cast<float>(config.class_costs[k]);
        prior[k] = static_cast<float>(config.prior[k]);
        lethal[k] = config.class_costs[k] >= config.lethal;
        if (!lethal[k]) safe_order.push_back(k);
    }
    std::stable_sort(safe_order.begin(), safe_order.end(), [&](std::size_t i, std::size_t j) { return cost[i] > cost[j]; });
    const auto s0 = static_cast<float>(config.prior_strength);
    const auto tail = static_cast<float>(1.0 - config.cvar_alpha);
    const auto a = static_cast<float>(config.semantic_weight);
    std::vector<float> p(k_count);
    float prior_lethal = 0.0f, prior_mean = 0.0f, prior_second = 0.0f;  // of the prior alone (unseen cells)
    for (std::size_t k = 0; k < k_count; ++k) {
        if (lethal[k]) prior_lethal += prior[k];
        prior_mean += prior[k] * cost[k];
        prior_second += prior[k] * cost[k] * cost[k];
    }

    const Offsets om(map), oe(evidence);
    for (int r = 0; r < g.rows; ++r) {
        for (int c = 0; c < g.cols; ++c) {
            const std::ptrdiff_t i = om.rows[static_cast<std::size_t>(r)] + om.cols[static_cast<std::size_t>(c)];
            const std::ptrdiff_t j = oe.rows[static_cast<std::size_t>(r)] + oe.cols[static_cast<std::size_t>(c)];
            float total = 0.0f;
            if (seen_total == nullptr || seen_total[j] > 0.0f) {
                for (std::size_t k = 0; k < k_count; ++k) {
                    const float v = counts[k] ? counts[k][j] : 0.0f;
                    p[k] = v == v ? v : 0.0f;
                    total += p[k];
                }
            }
            float pg = p_geo[i], gsafe = safe[i];
            const bool seen = total > 0.0f;
            bool geo_known = std::isfinite(pg) && (pg == 1.0f || std::isfinite(gsafe));
            if (!std::isfinite(elevation[i]) || (!geo_known && !seen)) {
                traversable[i] = expected[i] = risk[i] = sem_mean[i] = sem_std[i] = kNaN;
                continue;
            }
            const float norm = 1.0f / (total + s0);
            float lethal_mass = prior_lethal, mean = prior_mean, second = prior_second;
            const std::vector<float>& q = seen ? p : prior;
            if (seen) {
                lethal_mass = mean = second = 0.0f;
                for (std::size_t k = 0; k < k_count; ++k) {
                    p[k] = (p[k] + s0 * prior[k]) * norm;
                    if (lethal[k]) lethal_mass += p[k];
                    mean += p[k] * cost[k];
                    second += p[k] * cost[k] * cost[k];
                }
            }
            sem_mean[i] = mean;
            sem_std[i] = std::sqrt(std::max(second - mean * mean, 0.0f));
            float wa = a, wb = 1.0f - a;
            if (!geo_known) {  // camera only: the class cost alone (eq. 5's use_known)
                pg = 0.0f;
                wa = 1.0f;
                wb = 0.0f;
            }
            if (!std::isfinite(gsafe)) gsafe = 0.0f;  // only when pg == 1: no safe mass left
            const float safe_scale = 1.0f - pg;
            const float lethal_total = pg + safe_scale * lethal_mass;
            float mean_cost = lethal_total;
            float taken = std::min(lethal_total, tail);
            float tail_cost = taken;
            // mean of the safe atoms: a * sum q_k t_k + b * g * sum q_k over the non-lethal classes
            float safe_mass = 1.0f - lethal_mass, safe_cost_sum = mean - lethal_mass;
            if (config.lethal < 1.0) {  // lethal classes may cost less than 1: sum the safe ones explicitly
                safe_mass = safe_cost_sum = 0.0f;
                for (std::size_t k : safe_order) {
                    safe_mass += q[k];
                    safe_cost_sum += q[k] * cost[k];
                }
            }
            mean_cost += safe_scale * (wa * safe_cost_sum + wb * gsafe * safe_mass);
            for (std::size_t k : safe_order) {  // the tail: most expensive safe atoms first
                if (taken >= tail) break;
                const float t = std::min(safe_scale * q[k], tail - taken);
                tail_cost += t * (wa * cost[k] + wb * gsafe);
                taken += t;
            }
            traversable[i] = 1.0f - lethal_total;
            expected[i] = std::min(mean_cost, 1.0f);
            risk[i] = std::min(tail_cost / std::max(taken, 1e-12f), 1.0f);
        }
    }
}

}  // namespace hybridtrav::reference
