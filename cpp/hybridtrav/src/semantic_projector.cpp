#include "hybridtrav/semantic_projector.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hybridtrav/class_counts.hpp"
#include "hybridtrav/class_fusion.hpp"

namespace hybridtrav {
namespace {

constexpr const char* kClass = "semantic_class";
constexpr const char* kConfidence = "semantic_confidence";
constexpr const char* kCost = "semantic_cost";
constexpr const char* kEvidence = "semantic_evidence";
constexpr const char* kRunnerUpClass = "semantic_runner_up_class";
constexpr const char* kRunnerUpEvidence = "semantic_runner_up_evidence";
constexpr const char* kEvidenceTotal = "semantic_evidence_total";
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void require(bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
}

}  // namespace

void SemanticProjectorConfig::validate() const {
    require(!elevation_layer.empty(), "SemanticProjectorConfig.elevation_layer must not be empty");
    require(std::isfinite(min_depth) && min_depth > 0.0,
            "SemanticProjectorConfig.min_depth must be a positive number of metres, got " + std::to_string(min_depth));
    require(std::isfinite(depth_margin) && depth_margin >= 0.0,
            "SemanticProjectorConfig.depth_margin must be >= 0 metres, got " + std::to_string(depth_margin));
    require(min_grazing_sine > 0.0 && min_grazing_sine <= 1.0,
            "SemanticProjectorConfig.min_grazing_sine must lie in (0, 1], got " + std::to_string(min_grazing_sine));
    require(evidence_decay > 0.0 && evidence_decay <= 1.0,
            "SemanticProjectorConfig.evidence_decay must lie in (0, 1], got " + std::to_string(evidence_decay));
}

const std::vector<std::string>& SemanticProjector::output_layers() {
    static const std::vector<std::string> names = {kClass,         kConfidence,      kCost,          kEvidence,
                                                   kRunnerUpClass, kRunnerUpEvidence, kEvidenceTotal};
    return names;
}

SemanticProjector::SemanticProjector(const PinholeCamera& camera, const std::array<float, 256>& cost_by_class,
                                     const std::array<bool, 256>& no_update, const SemanticProjectorConfig& config)
    : camera_(camera), cost_by_class_(cost_by_class), no_update_(no_update), accepted_(), config_(config),
      depth_(camera.width(), camera.height()) {
    config_.validate();
    for (int id = 0; id < 256; ++id) {
        const float cost = cost_by_class_[static_cast<std::size_t>(id)];
        const bool skip = no_update_[static_cast<std::size_t>(id)];
        require(std::isnan(cost) || (cost >= 0.0f && cost <= 1.0f),
                "cost of class id " + std::to_string(id) + " must lie in [0, 1], got " + std::to_string(cost));
        require(!(skip && !std::isnan(cost)),
                "class id " + std::to_string(id) + " has a cost and is also marked no-update; choose one");
        accepted_[static_cast<std::size_t>(id)] = skip || !std::isnan(cost);
    }
    count_index_.fill(-1);
    if (config_.class_counts) {
        for (int id = 0; id < 256; ++id) {
            if (std::isnan(cost_by_class_[static_cast<std::size_t>(id)])) continue;
            count_index_[static_cast<std::size_t>(id)] = static_cast<int>(counted_ids_.size());
            counted_ids_.push_back(id);
        }
    }
}

std::vector<std::string> SemanticProjector::count_layers() const {
    std::vector<std::string> names;
    for (int id : counted_ids_) names.push_back(class_count_layer(id));
    return names;
}

void SemanticProjector::prepare_layers(GridMap& map, const Eigen::Isometry3d& T_camera_map) const {
    if (!map.has_layer(config_.elevation_layer)) {
        std::string known;
        for (const auto& name : map.layer_names()) known += (known.empty() ? "'" : ", '") + name + "'";
        throw std::invalid_argument("the map has no elevation layer '" + config_.elevation_layer + "'; layers are [" +
                                    known + "]");
    }
    require(T_camera_map.matrix().allFinite(), "T_camera_map must be finite");
}

void SemanticProjector::check_mask(const std::uint8_t* class_mask, int mask_width, int mask_height) const {
    require(class_mask != nullptr, "class mask is null");
    require(mask_width == camera_.width() && mask_height == camera_.height(),
            "class mask is " + std::to_string(mask_width) + " x " + std::to_string(mask_height) +
                " (width x height) but the camera images are " + std::to_string(camera_.width()) + " x " +
                std::to_string(camera_.height()) + "; resize the mask or use camera.scaled()");
    std::array<bool, 256> seen{};
    const std::size_t count = static_cast<std::size_t>(mask_width) * static_cast<std::size_t>(mask_height);
    for (std::size_t i = 0; i < count; ++i) seen[class_mask[i]] = true;
    std::string unknown;
    for (int id = 0; id < 256; ++id) {
        if (seen[static_cast<std::size_t>(id)] && !accepted_[static_cast<std::size_t>(id)]) {
            unknown += (unknown.empty() ? "" : ", ") + std::to_string(id);
        }
    }
    require(unknown.empty(), "class mask holds class ids with no cost and no no-update entry: [" + unknown + "]");
}

void SemanticProjector::collect_and_render(const GridMap& map, const Eigen::Isometry3d& T_camera_map,
                                           ProjectionStats& stats) {
    const GridGeometry& g = map.geometry();
    const double res = g.resolution;
    const Eigen::Matrix3d R = T_camera_map.linear();
    // Cell (row, col) is at ((origin.x + col) * res, (origin.y + row) * res, elevation) in the map frame;
    // its camera-frame point is built incrementally from the corner cell, in double precision.
    const Eigen::Vector3d base = R * Eigen::Vector3d(static_cast<double>(g.origin.x) * res,
                                                     static_cast<double>(g.origin.y) * res, 0.0) +
                                 T_camera_map.translation();
    const Eigen::Vector3d step_x = R.col(0) * res, step_y = R.col(1) * res, up = R.col(2);
    const Eigen::Vector3d half_x = 0.5 * step_x, half_y = 0.5 * step_y;
    const double focal = std::min(camera_.fx(), camera_.fy());
    const int width = camera_.width();

    // Storage offset of (row, col) = row_base[row] + col_shift[col] in any circular-buffer state.
    std::vector<std::ptrdiff_t> row_base(static_cast<std::size_t>(g.rows));
    std::vector<std::ptrdiff_t> col_shift(static_cast<std::size_t>(g.cols));
    const auto origin_offset = static_cast<std::ptrdiff_t>(map.storage_offset({0, 0}));
    for (int r = 0; r < g.rows; ++r) row_base[r] = static_cast<std::ptrdiff_t>(map.storage_offset({r, 0}));
    for (int c = 0; c < g.cols; ++c) col_shift[c] = static_cast<std::ptrdiff_t>(map.storage_offset({0, c})) - origin_offset;

    const float* elevation = map.raw_data(config_.elevation_layer);
    candidates_.clear();
    depth_.clear();
    for (int r = 0; r < g.rows; ++r) {
        const Eigen::Vector3d row_point = base + static_cast<double>(r) * step_y;
        for (int c = 0; c < g.cols; ++c) {
            const std::ptrdiff_t offset = row_base[r] + col_shift[c];
            const float e = elevation[offset];
            if (!std::isfinite(e)) continue;
            ++stats.known_cells;
            const Eigen::Vector3d p = row_point + static_cast<double>(c) * step_x + static_cast<double>(e) * up;
            if (p.z() < config_.min_depth) continue;
            Eigen::Vector2d uv;
            if (!camera_.project(p, uv)) continue;
            ++stats.in_view;
            const int pixel = static_cast<int>(std::floor(uv.y() + 0.5)) * width + static_cast<int>(std::floor(uv.x() + 0.5));
            if (!config_.occlusion) {
                candidates_.push_back({static_cast<std::size_t>(offset), pixel, static_cast<float>(p.z()), 0.0f});
                continue;
            }
            // The cell as a box: top at its elevation, sides down to its lowest known neighbour, so that
            // a step (a wall, a bank) is rendered as the solid face it is.
            float low = e;
            const auto lower_to = [&](std::ptrdiff_t neighbour) {
                const float h = elevation[neighbour];
                if (h < low) low = h;  // false for NaN: unknown neighbours do not extend the box
            };
            if (r > 0) lower_to(row_base[r - 1] + col_shift[c]);
            if (r + 1 < g.rows) lower_to(row_base[r + 1] + col_shift[c]);
            if (c > 0) lower_to(offset - col_shift[c] + col_shift[c - 1]);
            if (c + 1 < g.cols) lower_to(offset - col_shift[c] + col_shift[c + 1]);
            const Eigen::Vector3d drop = static_cast<double>(low - e) * up;
            const int corners = low < e ? 8 : 4;
            double u_min = uv.x(), u_max = uv.x(), v_min = uv.y(), v_max = uv.y(), z_min = p.z();
            bool whole_box = true;
            for (int k = 0; k < corners && whole_box; ++k) {
                const Eigen::Vector3d corner = p + ((k & 1) ? half_x : -half_x) + ((k & 2) ? half_y : -half_y) +
                                               ((k & 4) ? drop : Eigen::Vector3d::Zero());
                Eigen::Vector2d cuv = uv;
                whole_box = corner.z() >= config_.min_depth && camera_.project_to_plane(corner, cuv);
                if (!whole_box) break;
                u_min = std::min(u_min, cuv.x());
                u_max = std::max(u_max, cuv.x());
                v_min = std::min(v_min, cuv.y());
                v_max = std::max(v_max, cuv.y());
                z_min = std::min(z_min, corner.z());
            }
            if (whole_box) {
                depth_.splat(u_min, u_max, v_min, v_max, static_cast<float>(z_min), pixel);
            } else {  // a box straddling the near plane: only its own pixel (rare, very close cells)
                z_min = p.z();
                depth_.splat(1.0, 0.0, 1.0, 0.0, static_cast<float>(z_min), pixel);
            }
            // Slack: the cell's own box, plus the depth that one pixel spans on the ground at this
            // viewing angle (at grazing angles one pixel covers several cells), plus a fixed margin.
            const double range = p.norm();
            const double grazing = std::max(std::abs(p.dot(up)) / range, config_.min_grazing_sine);
            const double slack = config_.depth_margin + (p.z() - z_min) + p.z() / (focal * grazing);
            candidates_.push_back({static_cast<std::size_t>(offset), pixel, static_cast<float>(p.z()),
                                   static_cast<float>(slack)});
        }
    }
}

std::vector<float*> SemanticProjector::add_layers(GridMap& map) const {
    for (const auto& name : output_layers()) {
        if (!map.has_layer(name)) map.add_layer(name);
    }
    std::vector<float*> counts;
    for (const auto& name : count_layers()) {
        if (!map.has_layer(name)) map.add_layer(name);
        counts.push_back(map.raw_data(name));
    }
    return counts;
}

ProjectionStats SemanticProjector::update(GridMap& map, const std::uint8_t* class_mask, int mask_width,
                                          int mask_height, const Eigen::Isometry3d& T_camera_map) {
    prepare_layers(map, T_camera_map);
    check_mask(class_mask, mask_width, mask_height);
    std::vector<float*> counts = add_layers(map);

    ProjectionStats stats;
    collect_and_render(map, T_camera_map, stats);

    float* cls = map.raw_data(kClass);
    float* confidence = map.raw_data(kConfidence);
    float* cost = map.raw_data(kCost);
    float* best = map.raw_data(kEvidence);
    float* second_class = map.raw_data(kRunnerUpClass);
    float* second = map.raw_data(kRunnerUpEvidence);
    float* total = map.raw_data(kEvidenceTotal);
    const float decay = static_cast<float>(config_.evidence_decay);
    for (const Candidate& candidate : candidates_) {
        if (config_.occlusion && candidate.depth - depth_.at(candidate.pixel) > candidate.slack) {
            ++stats.occluded;
            continue;
        }
        const std::uint8_t id = class_mask[candidate.pixel];
        if (no_update_[id]) {
            ++stats.no_update;
            continue;
        }
        const std::size_t i = candidate.offset;
        ClassEvidence e{cls[i], best[i], second_class[i], second[i], total[i]};
        fuse_observation(e, static_cast<float>(id), decay);
        cls[i] = e.best_class;
        best[i] = e.best;
        second_class[i] = e.second_class;
        second[i] = std::isnan(e.second_class) ? kNaN : e.second;
        total[i] = e.total;
        confidence[i] = e.confidence();
        cost[i] = cost_by_class_[static_cast<std::size_t>(e.best_class)];
        if (!counts.empty()) {  // one-hot observation: decay every count, the observed class gains 1
            const int observed = count_index_[id];
            for (std::size_t k = 0; k < counts.size(); ++k) {
                counts[k][i] = decayed_count(counts[k][i], decay, static_cast<int>(k) == observed ? 1.0f : 0.0f);
            }
        }
        ++stats.updated;
    }
    return stats;
}

}  // namespace hybridtrav
