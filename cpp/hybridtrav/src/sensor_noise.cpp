#include "hybridtrav/sensor_noise.hpp"

#include <stdexcept>

namespace hybridtrav {
namespace {

void require_non_negative(double value, const char* field) {
    if (!(std::isfinite(value) && value >= 0.0)) {
        throw std::invalid_argument(std::string("sensor.") + field + " must be finite and >= 0, got " +
                                    std::to_string(value));
    }
}

void require_positive(double value, const char* field, const char* model) {
    if (!(std::isfinite(value) && value > 0.0)) {
        throw std::invalid_argument(std::string("sensor.") + field + " must be finite and > 0 for the " + model +
                                    " model, got " + std::to_string(value));
    }
}

}  // namespace

std::string to_string(SensorNoiseType type) {
    switch (type) {
        case SensorNoiseType::perfect: return "perfect";
        case SensorNoiseType::laser: return "laser";
        case SensorNoiseType::stereo: return "stereo";
        case SensorNoiseType::structured_light: return "structured_light";
    }
    return "unknown";
}

SensorNoiseType parse_sensor_noise_type(const std::string& name) {
    for (auto type : {SensorNoiseType::perfect, SensorNoiseType::laser, SensorNoiseType::stereo,
                      SensorNoiseType::structured_light}) {
        if (to_string(type) == name) return type;
    }
    throw std::invalid_argument("sensor.type must be one of 'perfect', 'laser', 'stereo', 'structured_light'; got '" +
                                name + "'");
}

void validate_sensor_noise(const SensorNoiseConfig& config) {
    require_non_negative(config.range_sigma, "range_sigma");
    require_non_negative(config.range_sigma_per_metre, "range_sigma_per_metre");
    require_non_negative(config.beam_constant, "beam_constant");
    require_non_negative(config.beam_angle, "beam_angle");
    require_non_negative(config.normal_a, "normal_a");
    require_non_negative(config.normal_b, "normal_b");
    require_non_negative(config.normal_c, "normal_c");
    require_non_negative(config.lateral_factor, "lateral_factor");
    require_non_negative(config.disparity_sigma_px, "disparity_sigma_px");
    if (config.type == SensorNoiseType::stereo) {
        require_positive(config.focal_length_px, "focal_length_px", "stereo");
        require_positive(config.baseline, "baseline", "stereo");
    } else {
        require_non_negative(config.focal_length_px, "focal_length_px");
        require_non_negative(config.baseline, "baseline");
    }
}

NoiseCoefficients make_noise_coefficients(const SensorNoiseConfig& config) {
    NoiseCoefficients k;
    k.along0 = static_cast<float>(config.range_sigma);
    k.along1 = static_cast<float>(config.range_sigma_per_metre);
    k.lateral0 = static_cast<float>(config.beam_constant);
    k.lateral1 = static_cast<float>(config.beam_angle);
    k.a = static_cast<float>(config.normal_a);
    k.b = static_cast<float>(config.normal_b);
    k.c = static_cast<float>(config.normal_c);
    k.lateral_per_depth = static_cast<float>(config.lateral_factor);
    if (config.type == SensorNoiseType::stereo) {
        k.depth_sq_factor = static_cast<float>(config.disparity_sigma_px / (config.focal_length_px * config.baseline));
    }
    return k;
}

}  // namespace hybridtrav
