// Bellone's traversability functions and their cost layers (see bellone_traversability.hpp).
#include "hybridtrav/bellone_traversability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hybridtrav/summed_area.hpp"

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

float clip01(double v) { return static_cast<float>(std::min(1.0, std::max(0.0, v))); }

void require_positive(double value, const char* field) {
    if (!(value > 0) || !std::isfinite(value)) {
        throw std::invalid_argument(std::string("BelloneConfig.") + field + " must be a positive finite number, got " +
                                    std::to_string(value));
    }
}

void require_layer(const GridMap& map, const std::string& name, const char* why) {
    if (!map.has_layer(name)) throw std::invalid_argument("GridMap has no layer '" + name + "' (" + why + ")");
}

LayerMatrix& output_layer(GridMap& map, const std::string& name) {
    if (!map.has_layer(name)) map.add_layer(name);
    return map.layer(name);
}

struct HeightMoments {
    double n = 0, z = 0, zz = 0;
    HeightMoments& operator+=(const HeightMoments& o) { n += o.n; z += o.z; zz += o.zz; return *this; }
    HeightMoments operator+(const HeightMoments& o) const { return HeightMoments(*this) += o; }
    HeightMoments operator-(const HeightMoments& o) const { return {n - o.n, z - o.z, zz - o.zz}; }
};

int half_cells(double extent, double resolution) {
    return std::max(0, static_cast<int>(std::lround((extent / resolution - 1.0) / 2.0)));
}

}  // namespace

BelloneMethod bellone_method_from_name(const std::string& name) {
    if (name == "binary") return BelloneMethod::binary;
    if (name == "elevation") return BelloneMethod::elevation;
    if (name == "roughness_index") return BelloneMethod::roughness_index;
    if (name == "upd") return BelloneMethod::upd;
    throw std::invalid_argument("unknown Bellone method '" + name +
                                "'; expected 'binary', 'elevation', 'roughness_index' or 'upd'");
}

std::string bellone_method_name(BelloneMethod method) {
    switch (method) {
        case BelloneMethod::binary: return "binary";
        case BelloneMethod::elevation: return "elevation";
        case BelloneMethod::roughness_index: return "roughness_index";
        case BelloneMethod::upd: return "upd";
    }
    return "?";
}

void BelloneConfig::validate() const {
    require_positive(z_max, "z_max");
    if (!std::isfinite(reference_height)) throw std::invalid_argument("BelloneConfig.reference_height must be finite");
    require_positive(b_max, "b_max");
    require_positive(footprint_length, "footprint_length");
    require_positive(footprint_width, "footprint_width");
    if (!(min_valid_fraction > 0 && min_valid_fraction <= 1)) {
        throw std::invalid_argument("BelloneConfig.min_valid_fraction must be in (0, 1], got " +
                                    std::to_string(min_valid_fraction));
    }
    if (!(zeta_min >= 0 && zeta_min < 1)) {
        throw std::invalid_argument("BelloneConfig.zeta_min must be in [0, 1), got " + std::to_string(zeta_min));
    }
    if (!(theta_max > 0 && theta_max <= M_PI)) {
        throw std::invalid_argument("BelloneConfig.theta_max must be in (0, pi], got " + std::to_string(theta_max));
    }
}

float cost_from_traversability(float traversability) {
    if (std::isnan(traversability)) return kNaN;
    return clip01(1.0 - static_cast<double>(traversability));
}

float binary_traversability(float z, double z_max) {
    if (std::isnan(z)) return kNaN;
    return std::abs(z) <= z_max ? 1.0f : 0.0f;
}

float elevation_traversability(float z, double z_max) {
    if (std::isnan(z)) return kNaN;
    return clip01(1.0 - std::abs(z / z_max));
}

float roughness_index_traversability(float roughness_index, double b_max) {
    if (std::isnan(roughness_index)) return kNaN;
    return clip01(1.0 - roughness_index / b_max);
}

float upd_traversability(float zeta, float theta, double zeta_min, double theta_max) {
    if (std::isnan(zeta) || std::isnan(theta)) return kNaN;
    if (theta > theta_max) return 0.0f;
    return clip01((zeta - zeta_min) / (1.0 - zeta_min));
}

double roughness_index(const GridMap& map, const std::string& elevation_layer, const std::vector<CellIndex>& cells) {
    require_layer(map, elevation_layer, "roughness index input");
    double n = 0, mean = 0, m2 = 0;  // Welford: stable for heights far from zero
    for (const CellIndex& cell : cells) {
        const double z = map.at(elevation_layer, cell);
        if (!std::isfinite(z)) continue;
        n += 1;
        const double delta = z - mean;
        mean += delta / n;
        m2 += delta * (z - mean);
    }
    return n > 0 ? std::sqrt(m2 / n) : std::numeric_limits<double>::quiet_NaN();
}

void roughness_index_layer(const LayerMatrix& elevation, double resolution, double length, double width,
                           double min_valid_fraction, LayerMatrix& out) {
    const int rows = static_cast<int>(elevation.rows());
    const int cols = static_cast<int>(elevation.cols());
    const int half_x = half_cells(length, resolution);  // along x = columns
    const int half_y = half_cells(width, resolution);
    double z_sum = 0, count = 0;
    for (Eigen::Index i = 0; i < elevation.size(); ++i) {
        if (std::isfinite(elevation.data()[i])) { z_sum += elevation.data()[i]; count += 1; }
    }
    const double z_ref = count > 0 ? z_sum / count : 0.0;
    SummedAreaTable<HeightMoments> table;
    table.build(rows, cols, [&](int r, int c) {
        const double z = elevation(r, c);
        return std::isfinite(z) ? HeightMoments{1.0, z - z_ref, (z - z_ref) * (z - z_ref)} : HeightMoments{};
    });
    const double footprint_cells = (2.0 * half_x + 1.0) * (2.0 * half_y + 1.0);
    const double min_count = std::max(1.0, std::ceil(min_valid_fraction * footprint_cells - 1e-9));
    out.setConstant(rows, cols, kNaN);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!std::isfinite(elevation(r, c))) continue;
            const HeightMoments m = table.box_sum(r - half_y, c - half_x, r + half_y, c + half_x);
            if (m.n < min_count) continue;
            const double mean = m.z / m.n;
            out(r, c) = static_cast<float>(std::sqrt(std::max(0.0, m.zz / m.n - mean * mean)));
        }
    }
}

void compute_bellone_cost(GridMap& map, BelloneMethod method, const BelloneConfig& config,
                          const std::string& elevation_layer) {
    config.validate();
    const std::string name = bellone_method_name(method);
    if (method == BelloneMethod::upd) {
        require_layer(map, "upd_zeta", "rasterise a UPD result first");
        require_layer(map, "upd_theta", "rasterise a UPD result first");
        LayerMatrix& cost = output_layer(map, "upd_cost");
        const LayerMatrix& zeta = map.layer("upd_zeta");
        const LayerMatrix& theta = map.layer("upd_theta");
        for (Eigen::Index i = 0; i < cost.size(); ++i) {
            cost.data()[i] = cost_from_traversability(
                upd_traversability(zeta.data()[i], theta.data()[i], config.zeta_min, config.theta_max));
        }
        return;
    }
    require_layer(map, elevation_layer, "the elevation the Bellone functions read");
    LayerMatrix& cost = output_layer(map, name + "_cost");
    if (method == BelloneMethod::roughness_index) {
        LayerMatrix& index = output_layer(map, "roughness_index");
        roughness_index_layer(map.layer(elevation_layer), map.resolution(), config.footprint_length,
                              config.footprint_width, config.min_valid_fraction, index);
        for (Eigen::Index i = 0; i < cost.size(); ++i) {
            cost.data()[i] = cost_from_traversability(roughness_index_traversability(index.data()[i], config.b_max));
        }
        return;
    }
    const LayerMatrix& elevation = map.layer(elevation_layer);
    for (Eigen::Index i = 0; i < cost.size(); ++i) {
        const float z = static_cast<float>(elevation.data()[i] - config.reference_height);
        const float t = method == BelloneMethod::binary ? binary_traversability(z, config.z_max)
                                                        : elevation_traversability(z, config.z_max);
        cost.data()[i] = cost_from_traversability(t);
    }
}

}  // namespace hybridtrav
