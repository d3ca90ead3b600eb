#pragma once
// Algorithm 1 of the hybrid traversability paper, with occlusion and temporal class fusion.
//
// Each map cell with a known elevation is the point (x, y, elevation) in the map frame. `update`
// moves it into the camera frame with T_camera_map (the chain camera <- body <- map of eq. 2, composed
// by the caller), drops it when it is behind the camera or outside the image (before any other work),
// renders the visible cells into a z-buffer (see depth_buffer.hpp) and drops the cells that lie behind
// another part of the map, reads the class id at the cell's pixel of the class mask, and fuses it into
// the cell's class evidence (see class_fusion.hpp). Classes marked "no update" (sky, void) never
// change a cell. Layers written (created when missing): semantic_class (raw id, NaN unknown),
// semantic_confidence, semantic_cost (t_t in [0, 1] of the fused class) and the evidence layers
// semantic_evidence, semantic_runner_up_class, semantic_runner_up_evidence, semantic_evidence_total.

#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hybridtrav/camera.hpp"
#include "hybridtrav/depth_buffer.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

struct SemanticProjectorConfig {
    std::string elevation_layer = "elevation";  ///< layer holding the cell heights (map frame, metres)
    double min_depth = 0.3;        ///< m; cells nearer the image plane are skipped (their box would straddle it)
    bool occlusion = true;         ///< run the z-buffer test (off: the paper's behaviour)
    double depth_margin = 0.1;     ///< m; absolute slack of the occlusion test
    double min_grazing_sine = 0.05;  ///< floor of sin(angle between view ray and ground) in the slack
    double evidence_decay = 0.9;   ///< per-observation decay of the class evidence, in (0, 1]
    bool class_counts = false;     ///< also keep decayed per-class counts (class_counts.hpp), for risk fusion

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

/// What one update did, for logging and tests.
struct ProjectionStats {
    std::size_t known_cells = 0;  ///< cells with a finite elevation
    std::size_t in_view = 0;      ///< of those: in front of the camera and inside the image
    std::size_t occluded = 0;     ///< of those: hidden behind another part of the map
    std::size_t no_update = 0;    ///< visible, but their pixel shows a no-update class
    std::size_t updated = 0;      ///< visible cells whose class evidence was updated
};

class SemanticProjector {
public:
    /// `cost_by_class[id]`: the cost t_t in [0, 1] of raw class id `id`, NaN for ids that have none;
    /// `no_update[id]`: the class never changes a cell. A mask may hold only ids that have a cost or are
    /// no-update. Throws std::invalid_argument for a cost outside [0, 1], an id with both a cost and
    /// no-update, or a bad config.
    SemanticProjector(const PinholeCamera& camera, const std::array<float, 256>& cost_by_class,
                      const std::array<bool, 256>& no_update, const SemanticProjectorConfig& config = {});

    /// Project the map into the class mask (row-major uint8 raw ids, mask_width x mask_height, which must
    /// equal the camera's image size) and fuse the classes into the map's layers. Throws
    /// std::invalid_argument for a wrong mask size, ids that are not accepted (nothing is written then),
    /// a missing elevation layer or a non-finite transform.
    ProjectionStats update(GridMap& map, const std::uint8_t* class_mask, int mask_width, int mask_height,
                           const Eigen::Isometry3d& T_camera_map);

    /// As `update`, from per-pixel class probabilities: `probabilities` is row-major (height, width,
    /// channels) float32, channel j the probability of raw class `channel_ids[j]`; every pixel's
    /// channels must be finite, in [0, 1] and sum to 1 within 1e-3. A cell whose pixel's most probable
    /// channel is a no-update class is not updated; otherwise the counted classes' probabilities,
    /// renormalised to sum to 1, are added to its counts, and semantic_class / _confidence / _cost /
    /// the evidence layers are derived from the counts (class = largest count, confidence = its share).
    /// Requires `class_counts`. Throws std::invalid_argument naming the first bad pixel or channel.
    ProjectionStats update_probabilities(GridMap& map, const float* probabilities, int mask_width, int mask_height,
                                         const std::vector<int>& channel_ids, const Eigen::Isometry3d& T_camera_map);

    /// Raw ids of the counted classes (those with a cost), ascending; empty without `class_counts`.
    const std::vector<int>& counted_classes() const { return counted_ids_; }
    /// Names of their count layers (`semantic_count_<id>`), in the same order.
    std::vector<std::string> count_layers() const;

    const PinholeCamera& camera() const { return camera_; }
    const SemanticProjectorConfig& config() const { return config_; }
    /// The z-buffer of the last update (row-major, camera-z metres, +inf where no cell was rendered).
    const DepthBuffer& depth_buffer() const { return depth_; }
    /// Names of the layers `update` writes.
    static const std::vector<std::string>& output_layers();

private:
    struct Candidate {
        std::size_t offset;  ///< storage offset of the cell
        int pixel;           ///< flat index of its pixel in the mask
        float depth;         ///< camera z of the cell's point
        float slack;         ///< how far behind the z-buffer it may lie and still count as visible
    };

    void prepare_layers(GridMap& map, const Eigen::Isometry3d& T_camera_map) const;
    // Adds the output and class-count layers that are missing; the count layers' data, in count order.
    std::vector<float*> add_layers(GridMap& map) const;
    void check_mask(const std::uint8_t* class_mask, int mask_width, int mask_height) const;
    void collect_and_render(const GridMap& map, const Eigen::Isometry3d& T_camera_map, ProjectionStats& stats);

    PinholeCamera camera_;
    std::array<float, 256> cost_by_class_;
    std::array<bool, 256> no_update_;
    std::array<bool, 256> accepted_;
    SemanticProjectorConfig config_;
    DepthBuffer depth_;
    std::vector<Candidate> candidates_;  // reused between updates
    std::vector<int> counted_ids_;       // raw ids with a count layer (class_counts)
    std::array<int, 256> count_index_;   // raw id -> index into counted_ids_, -1 when not counted
};

}  // namespace hybridtrav
