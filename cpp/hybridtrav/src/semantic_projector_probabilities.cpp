// SemanticProjector::update_probabilities: the class-probability path of the projector (the same
// projection and occlusion test as `update`, then a soft update of the per-class counts).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridtrav/class_counts.hpp"
#include "hybridtrav/semantic_projector.hpp"

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kSumTolerance = 1e-3f;

void require(bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
}

// Every pixel: finite, in [0, 1], summing to 1 (checked before anything is written).
void check_probabilities(const float* p, std::size_t pixels, int channels, int width) {
    for (std::size_t i = 0; i < pixels; ++i) {
        const float* q = p + i * static_cast<std::size_t>(channels);
        float sum = 0.0f;
        for (int j = 0; j < channels; ++j) {
            const float v = q[j];
            if (!(v >= -1e-6f && v <= 1.0f + 1e-6f)) {  // also false for NaN
                throw std::invalid_argument("class probabilities must be finite and in [0, 1]: pixel (row " +
                                            std::to_string(i / static_cast<std::size_t>(width)) + ", col " +
                                            std::to_string(i % static_cast<std::size_t>(width)) + "), channel " +
                                            std::to_string(j) + " holds " + std::to_string(v));
            }
            sum += v;
        }
        if (std::abs(sum - 1.0f) > kSumTolerance) {
            throw std::invalid_argument("class probabilities must sum to 1 at every pixel: pixel (row " +
                                        std::to_string(i / static_cast<std::size_t>(width)) + ", col " +
                                        std::to_string(i % static_cast<std::size_t>(width)) + ") sums to " +
                                        std::to_string(sum));
        }
    }
}

}  // namespace

ProjectionStats SemanticProjector::update_probabilities(GridMap& map, const float* probabilities, int mask_width,
                                                        int mask_height, const std::vector<int>& channel_ids,
                                                        const Eigen::Isometry3d& T_camera_map) {
    require(config_.class_counts, "update_probabilities needs a projector built with class_counts = true");
    require(probabilities != nullptr, "class probabilities are null");
    require(mask_width == camera_.width() && mask_height == camera_.height(),
            "class probabilities are " + std::to_string(mask_width) + " x " + std::to_string(mask_height) +
                " (width x height) but the camera images are " + std::to_string(camera_.width()) + " x " +
                std::to_string(camera_.height()) + "; resize them or use camera.scaled()");
    const int channels = static_cast<int>(channel_ids.size());
    require(channels > 0, "class probabilities need at least one channel");
    std::vector<int> channel_count(channel_ids.size(), -1);  // channel -> count index, -1 for no-update
    std::vector<bool> channel_skip(channel_ids.size(), false);
    for (int j = 0; j < channels; ++j) {
        const int id = channel_ids[static_cast<std::size_t>(j)];
        require(id >= 0 && id < 256 && accepted_[static_cast<std::size_t>(id)],
                "channel " + std::to_string(j) + " is class id " + std::to_string(id) +
                    ", which has no cost and no no-update entry");
        channel_skip[static_cast<std::size_t>(j)] = no_update_[static_cast<std::size_t>(id)];
        channel_count[static_cast<std::size_t>(j)] = count_index_[static_cast<std::size_t>(id)];
    }
    prepare_layers(map, T_camera_map);
    const std::size_t pixels = static_cast<std::size_t>(mask_width) * static_cast<std::size_t>(mask_height);
    check_probabilities(probabilities, pixels, channels, mask_width);
    std::vector<float*> counts = add_layers(map);

    ProjectionStats stats;
    collect_and_render(map, T_camera_map, stats);

    float* cls = map.raw_data("semantic_class");
    float* confidence = map.raw_data("semantic_confidence");
    float* cost = map.raw_data("semantic_cost");
    float* best = map.raw_data("semantic_evidence");
    float* second_class = map.raw_data("semantic_runner_up_class");
    float* second = map.raw_data("semantic_runner_up_evidence");
    float* total = map.raw_data("semantic_evidence_total");
    const float decay = static_cast<float>(config_.evidence_decay);
    std::vector<float> q(counts.size());
    for (const Candidate& candidate : candidates_) {
        if (config_.occlusion && candidate.depth - depth_.at(candidate.pixel) > candidate.slack) {
            ++stats.occluded;
            continue;
        }
        const float* p = probabilities + static_cast<std::size_t>(candidate.pixel) * static_cast<std::size_t>(channels);
        int top = 0;
        for (int j = 1; j < channels; ++j) {
            if (p[j] > p[top]) top = j;
        }
        std::fill(q.begin(), q.end(), 0.0f);
        float mass = 0.0f;
        for (int j = 0; j < channels; ++j) {
            const int k = channel_count[static_cast<std::size_t>(j)];
            if (k < 0) continue;
            q[static_cast<std::size_t>(k)] += p[j];
            mass += p[j];
        }
        if (channel_skip[static_cast<std::size_t>(top)] || !(mass > 0.0f)) {
            ++stats.no_update;
            continue;
        }
        const std::size_t i = candidate.offset;
        float sum = 0.0f;
        int lead = -1, runner = -1;
        for (std::size_t k = 0; k < counts.size(); ++k) {
            const float c = decayed_count(counts[k][i], decay, q[k] / mass);
            counts[k][i] = c;
            sum += c;
            if (lead < 0 || c > counts[static_cast<std::size_t>(lead)][i]) {
                runner = lead;
                lead = static_cast<int>(k);
            } else if (runner < 0 || c > counts[static_cast<std::size_t>(runner)][i]) {
                runner = static_cast<int>(k);
            }
        }
        const float lead_count = counts[static_cast<std::size_t>(lead)][i];
        const int lead_id = counted_ids_[static_cast<std::size_t>(lead)];
        cls[i] = static_cast<float>(lead_id);
        best[i] = lead_count;
        const bool has_runner = runner >= 0 && counts[static_cast<std::size_t>(runner)][i] > 0.0f;
        second_class[i] = has_runner ? static_cast<float>(counted_ids_[static_cast<std::size_t>(runner)]) : kNaN;
        second[i] = has_runner ? counts[static_cast<std::size_t>(runner)][i] : kNaN;
        total[i] = sum;
        confidence[i] = lead_count / sum;
        cost[i] = cost_by_class_[static_cast<std::size_t>(lead_id)];
        ++stats.updated;
    }
    return stats;
}

}  // namespace hybridtrav
