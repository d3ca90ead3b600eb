#pragma once
// Sensor noise models: the variance of a measured point's height in the map frame.
//
// Every model is reduced to two standard deviations per point: sigma_along, along the viewing ray
// (range or depth error), and sigma_lateral, across it (beam divergence or pixel quantisation).
// The point covariance is then sigma_along^2 u u^T + sigma_lateral^2 (I - u u^T), u the unit ray
// direction, and its height (z) variance in the map frame is
//     var_z = sigma_lateral^2 + (sigma_along^2 - sigma_lateral^2) * u_z^2,
// with u_z the z component of the ray direction in the map frame. Unlike elevation_mapping, which
// puts the range term on the sensor's z axis, the range error of a laser lies along its beam, so a
// grazing beam on flat ground (u_z ~ 0) gets a small height variance from its range noise.
//
// The per-point functions are inline and branch-free so that the integration loop, which is
// instantiated once per model type, has no virtual call per point.

#include <cmath>
#include <string>

namespace hybridtrav {

enum class SensorNoiseType { perfect, laser, stereo, structured_light };

/// Parameters of all models; each model reads only its own (see docs/elevation_mapping.md).
struct SensorNoiseConfig {
    SensorNoiseType type = SensorNoiseType::laser;
    // laser: sigma_along = range_sigma + range_sigma_per_metre * range,
    //        sigma_lateral = beam_constant + beam_angle * range (beam divergence, radians)
    double range_sigma = 0.02;
    double range_sigma_per_metre = 0.0;
    double beam_constant = 0.0;
    double beam_angle = 0.0;
    // structured light (Nguyen et al. 2012): sigma_depth = a + b (d - c)^2, sigma_lateral = lateral_factor * d
    double normal_a = 0.0012;
    double normal_b = 0.0019;
    double normal_c = 0.4;
    double lateral_factor = 0.0;  ///< shared by stereo and structured light: sigma_lateral per metre of depth
    // stereo: sigma_depth = depth^2 * disparity_sigma / (focal_length * baseline)
    double focal_length_px = 0.0;
    double baseline = 0.0;
    double disparity_sigma_px = 0.0;
};

/// The model name used in configs: "perfect", "laser", "stereo", "structured_light".
std::string to_string(SensorNoiseType type);
/// Parse a model name; throws std::invalid_argument listing the known names.
SensorNoiseType parse_sensor_noise_type(const std::string& name);
/// Throws std::invalid_argument naming the first negative, non-finite or missing parameter that the
/// chosen model needs.
void validate_sensor_noise(const SensorNoiseConfig& config);

/// Per-model coefficients precomputed once per scan, in float for the hot loop.
struct NoiseCoefficients {
    float along0 = 0.0f, along1 = 0.0f;      ///< laser: sigma_along = along0 + along1 * range
    float lateral0 = 0.0f, lateral1 = 0.0f;  ///< laser: sigma_lateral = lateral0 + lateral1 * range
    float a = 0.0f, b = 0.0f, c = 0.0f;      ///< structured light
    float lateral_per_depth = 0.0f;          ///< stereo, structured light
    float depth_sq_factor = 0.0f;            ///< stereo: disparity_sigma / (focal_length * baseline)
};

NoiseCoefficients make_noise_coefficients(const SensorNoiseConfig& config);

/// Vertical variance of a point and the trace of its horizontal (x, y) covariance, in the map frame.
struct PointVariance {
    float vertical = 0.0f;
    float horizontal = 0.0f;
};

/// Variances of one point. `range` = |p_sensor|, `depth` = p_sensor.z (optical axis; used by the
/// camera models), `uz` = z component of the unit ray direction in the map frame.
template <SensorNoiseType Type>
inline PointVariance point_variance(const NoiseCoefficients& k, float range, float depth, float uz) {
    float along = 0.0f;
    float lateral = 0.0f;
    if constexpr (Type == SensorNoiseType::laser) {
        along = k.along0 + k.along1 * range;
        lateral = k.lateral0 + k.lateral1 * range;
    } else if constexpr (Type == SensorNoiseType::structured_light) {
        const float e = depth - k.c;
        // The depth error moves the point along its ray: scale by range / depth.
        along = (k.a + k.b * e * e) * (range / (depth > 1e-3f ? depth : 1e-3f));
        lateral = k.lateral_per_depth * depth;
    } else if constexpr (Type == SensorNoiseType::stereo) {
        along = k.depth_sq_factor * depth * range;  // depth^2 * factor * (range / depth)
        lateral = k.lateral_per_depth * depth;
    } else {
        (void)k, (void)range, (void)depth, (void)uz;
        return {};
    }
    const float along2 = along * along;
    const float lateral2 = lateral * lateral;
    const float uz2 = uz * uz;
    return {lateral2 + (along2 - lateral2) * uz2, along2 * (1.0f - uz2) + lateral2 * (1.0f + uz2)};
}

}  // namespace hybridtrav
