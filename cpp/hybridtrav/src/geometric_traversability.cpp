// Geometric cost t_g (seed paper eq. 4) over a GridMap; see geometric_traversability.hpp.
#include "hybridtrav/geometric_traversability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hybridtrav/plane_fit.hpp"
#include "hybridtrav/step_height.hpp"
#include "hybridtrav/summed_area.hpp"

namespace hybridtrav {
namespace {

void require_positive(double value, const char* field) {
    if (!(value > 0) || !std::isfinite(value)) {
        throw std::invalid_argument(std::string("GeometricConfig.") + field + " must be a positive finite number, got " +
                                    std::to_string(value));
    }
}

void require_weight(double value, const char* field) {
    if (!(value >= 0) || !std::isfinite(value)) {
        throw std::invalid_argument(std::string("GeometricConfig.") + field + " must be >= 0, got " +
                                    std::to_string(value));
    }
}

LayerMatrix& output_layer(GridMap& map, const std::string& name) {
    if (!map.has_layer(name)) map.add_layer(name);
    return map.layer(name);
}

}  // namespace

void GeometricConfig::validate() const {
    require_positive(critical_slope, "critical_slope");
    if (critical_slope >= M_PI / 2) {
        throw std::invalid_argument("GeometricConfig.critical_slope must be below pi/2 rad (90 deg), got " +
                                    std::to_string(critical_slope));
    }
    require_positive(critical_roughness, "critical_roughness");
    require_positive(critical_step, "critical_step");
    require_weight(weight_slope, "weight_slope");
    require_weight(weight_roughness, "weight_roughness");
    require_weight(weight_step, "weight_step");
    const double sum = weight_slope + weight_roughness + weight_step;
    if (std::abs(sum - 1.0) > 1e-6) {
        throw std::invalid_argument("GeometricConfig weights (slope, roughness, step) must sum to 1, got " +
                                    std::to_string(sum));
    }
    require_positive(plane_fit_radius, "plane_fit_radius");
    require_positive(step_first_radius, "step_first_radius");
    require_positive(step_second_radius, "step_second_radius");
    if (step_critical_cells < 1) {
        throw std::invalid_argument("GeometricConfig.step_critical_cells must be >= 1, got " +
                                    std::to_string(step_critical_cells));
    }
    if (!(step_count_ratio > 0 && step_count_ratio <= 1)) {
        throw std::invalid_argument("GeometricConfig.step_count_ratio must be in (0, 1], got " +
                                    std::to_string(step_count_ratio));
    }
    if (!(min_valid_fraction > 0 && min_valid_fraction <= 1)) {
        throw std::invalid_argument("GeometricConfig.min_valid_fraction must be in (0, 1], got " +
                                    std::to_string(min_valid_fraction));
    }
}

float geometric_cost(float slope, float roughness, float step, const GeometricConfig& config) {
    // A known property over its limit is lethal whatever the others are (NaN > x is false). The
    // layers are float: compare with the limits rounded to float, so that a value stored as exactly
    // the limit (the step filter's floor tau = h_crit for a poorly supported step) is at the limit,
    // not over it. Compared in double, 0.2f > 0.2 held and every such cell was lethal
    // (docs/lethal.md: a fifth to a third of the false lethal cells on the evaluation worlds).
    if (slope > static_cast<float>(config.critical_slope) || roughness > static_cast<float>(config.critical_roughness) ||
        step > static_cast<float>(config.critical_step)) {
        return 1.0f;
    }
    if (!std::isfinite(slope) || !std::isfinite(roughness) || !std::isfinite(step)) {
        return std::numeric_limits<float>::quiet_NaN();
    }
    const double cost = config.weight_slope * slope / config.critical_slope +
                        config.weight_roughness * roughness / config.critical_roughness +
                        config.weight_step * step / config.critical_step;
    return static_cast<float>(std::min(1.0, std::max(0.0, cost)));
}

void compute_geometric_traversability(GridMap& map, const GeometricConfig& config, const GeometricLayers& layers) {
    config.validate();
    if (!map.has_layer(layers.elevation)) {
        throw std::invalid_argument("GridMap has no layer '" + layers.elevation +
                                    "' (the elevation the geometric traversability is computed from)");
    }
    const double resolution = map.resolution();
    const int fit_half = window_half_width(config.plane_fit_radius, resolution);
    StepWindows windows;
    windows.first_half = window_half_width(config.step_first_radius, resolution);
    windows.second_half = window_half_width(config.step_second_radius, resolution);
    windows.critical_cells = config.step_critical_cells;
    windows.count_height = config.step_count_ratio * config.critical_step;

    // Output layers first: adding a layer must not invalidate the elevation reference afterwards.
    LayerMatrix& slope = output_layer(map, layers.slope);
    LayerMatrix& roughness = output_layer(map, layers.roughness);
    LayerMatrix& step = output_layer(map, layers.step_height);
    LayerMatrix& cost = output_layer(map, layers.cost);
    const LayerMatrix& elevation = map.layer(layers.elevation);

    fit_local_planes(elevation, resolution, fit_half, config.min_valid_fraction, slope, roughness);
    if (map.has_layer(layers.centre_height)) {
        compute_step_height(elevation, map.layer(layers.centre_height), windows, step);
    } else {
        compute_step_height(elevation, windows, step);
    }
    // A step is not a slope (docs/lethal.md, rule 3): a plane fitted across a step reads a steep
    // "slope" and a large roughness on the flat ground up to fit_half cells beside it, which is the
    // step's business (rule 2, its own two cell rows). So where the plane-fit window holds a lethal
    // step cell *and* the ground under the cell itself is not steep -- its 3 x 3 range (the step
    // layer below h_crit) is under 2 res tan(critical_slope), what any incline steeper than the
    // limit spans in 3 x 3 cells -- slope and roughness count at most their limits: costly, not
    // lethal. A real ramp beside a ledge keeps its slope verdict. The layers keep the measured values.
    const float step_limit = static_cast<float>(config.critical_step);
    SummedAreaTable<int> steps;
    steps.build(static_cast<int>(step.rows()), static_cast<int>(step.cols()),
                [&](int r, int c) { return step(r, c) > step_limit ? 1 : 0; });
    const float slope_limit = static_cast<float>(config.critical_slope);
    const float roughness_limit = static_cast<float>(config.critical_roughness);
    const float steep_range = static_cast<float>(2.0 * resolution * std::tan(config.critical_slope));
    for (int r = 0; r < static_cast<int>(cost.rows()); ++r) {
        for (int c = 0; c < static_cast<int>(cost.cols()); ++c) {
            float s = slope(r, c), q = roughness(r, c);
            if (step(r, c) < steep_range && steps.centered_sum(r, c, fit_half) > 0) {
                s = std::min(s, slope_limit);  // NaN stays NaN
                q = std::min(q, roughness_limit);
            }
            cost(r, c) = geometric_cost(s, q, step(r, c), config);
        }
    }
}

}  // namespace hybridtrav
