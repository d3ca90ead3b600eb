#include "hybridtrav/mapper_config.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridtrav {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& expected, double value) {
    throw std::invalid_argument("mapper config: " + field + " must be " + expected + ", got " + std::to_string(value));
}

void positive(double value, const std::string& field) {
    if (!(std::isfinite(value) && value > 0.0)) fail(field, "finite and > 0", value);
}

void non_negative(double value, const std::string& field) {
    if (!(std::isfinite(value) && value >= 0.0)) fail(field, "finite and >= 0", value);
}

}  // namespace

void MapperConfig::validate() const {
    positive(resolution, "resolution");
    positive(length_x, "length_x");
    positive(length_y, "length_y");
    validate_sensor_noise(sensor);

    const PreprocessingConfig& p = preprocessing;
    non_negative(p.min_range, "preprocessing.min_range");
    positive(p.max_range, "preprocessing.max_range");
    if (p.max_range <= p.min_range) fail("preprocessing.max_range", "> min_range", p.max_range);
    if (std::isnan(p.min_height)) fail("preprocessing.min_height", "a number", p.min_height);
    if (std::isnan(p.max_height) || p.max_height <= p.min_height) {
        fail("preprocessing.max_height", "> min_height", p.max_height);
    }
    non_negative(p.voxel_size, "preprocessing.voxel_size");

    const FusionConfig& f = fusion;
    non_negative(f.slope_prior, "fusion.slope_prior");
    positive(f.min_variance, "fusion.min_variance");
    positive(f.max_variance, "fusion.max_variance");
    if (f.max_variance <= f.min_variance) fail("fusion.max_variance", "> min_variance", f.max_variance);
    positive(f.mahalanobis_threshold, "fusion.mahalanobis_threshold");
    non_negative(f.multi_height_noise, "fusion.multi_height_noise");
    if (f.multi_height_scans < 1) fail("fusion.multi_height_scans", ">= 1", f.multi_height_scans);
    if (std::isnan(f.min_horizontal_variance)) fail("fusion.min_horizontal_variance", "a number", f.min_horizontal_variance);
    positive(f.max_horizontal_variance, "fusion.max_horizontal_variance");
    if (min_horizontal_variance() >= f.max_horizontal_variance) {
        fail("fusion.max_horizontal_variance", "> min_horizontal_variance", f.max_horizontal_variance);
    }

    non_negative(motion.covariance_scale, "motion.covariance_scale");

    const CleanupConfig& c = cleanup;
    if (c.ray_stride < 1) fail("cleanup.ray_stride", ">= 1", c.ray_stride);
    non_negative(c.sigma_factor, "cleanup.sigma_factor");
    non_negative(c.height_margin, "cleanup.height_margin");
    non_negative(c.end_margin_cells, "cleanup.end_margin_cells");
    if (c.block_cells < 1 || c.block_cells > 64) fail("cleanup.block_cells", "in [1, 64]", c.block_cells);

    positive(bounds.sigma_factor, "bounds.sigma_factor");
    if (bounds.max_radius_cells < 0 || bounds.max_radius_cells > 2) {
        fail("bounds.max_radius_cells", "in [0, 2]", bounds.max_radius_cells);
    }
}

double MapperConfig::min_horizontal_variance() const {
    return fusion.min_horizontal_variance < 0.0 ? 0.25 * resolution * resolution : fusion.min_horizontal_variance;
}

}  // namespace hybridtrav
