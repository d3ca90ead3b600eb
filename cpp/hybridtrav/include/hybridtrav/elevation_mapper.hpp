#pragma once
// Probabilistic robot-centric elevation mapping (in the spirit of Fankhauser et al.'s elevation_mapping).
//
// One scan at a time: `integrate` checks its input (refusing a bad scan before any change), runs
// the motion update when a pose covariance comes with it, reduces the scan to one surface per cell
// (scan_accumulator.hpp), clears cells that its rays contradict (visibility_cleanup.hpp) and fuses
// the scan surfaces into the map with a 1-D Kalman filter behind a Mahalanobis gate. A cell whose
// scans keep disagreeing has its variance inflated until the gate opens and it adopts the new height.
//
// Threads: every public method is safe to call from any thread. Integration and motion updates
// hold the map's mutex while they change it; `snapshot` copies the map under the same mutex into a
// preallocated staging map (a memcpy of the layers), then makes the caller's copy and computes the
// confidence bounds on it after releasing the mutex, so a reader never sees a half-integrated scan
// and never blocks the integrating thread for longer than that memcpy.

#include <Eigen/Core>
#include <cstdint>
#include <mutex>
#include <optional>
#include <vector>

#include "hybridtrav/confidence_bounds.hpp"
#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/mapper_config.hpp"
#include "hybridtrav/motion_update.hpp"
#include "hybridtrav/scan_accumulator.hpp"
#include "hybridtrav/visibility_cleanup.hpp"

namespace hybridtrav {

/// What one call of `integrate` did with its points and cells.
struct IntegrationStats {
    std::size_t input_points = 0;
    std::size_t nonfinite_points = 0;  ///< dropped rows with NaN/inf (when drop_nonfinite)
    std::size_t range_rejected = 0;
    std::size_t height_rejected = 0;
    std::size_t outside_map = 0;
    std::size_t accepted_points = 0;
    std::size_t initialized_cells = 0;  ///< unknown cells that got their first height
    std::size_t fused_cells = 0;        ///< known cells fused inside the gate
    std::size_t disagreeing_cells = 0;  ///< known cells outside the gate (variance inflated)
    std::size_t cleared_cells = 0;      ///< removed by the visibility clean-up
    std::size_t rays_cast = 0;
};

class ElevationMapper {
public:
    /// Layers of the map: elevation (m, map frame), variance (m^2), horizontal_variance_x/_y/_xy
    /// (m^2), time (stamp of the last fusion, s), centre_height (m: the point nearest to the cell
    /// centre among those fused into its surface; the step filter reads it, docs/lethal.md) and
    /// centre_offset (m: that point's horizontal distance from the centre). Snapshots add lower_bound, upper_bound, fused_elevation.
    static const std::vector<std::string>& layer_names();

    /// A map of config.length_x by config.length_y metres centred near `center`. Throws
    /// std::invalid_argument naming the first invalid config field.
    explicit ElevationMapper(const MapperConfig& config, const Eigen::Vector2d& center = Eigen::Vector2d::Zero());

    const MapperConfig& config() const { return config_; }

    /// Integrate `n` points (row-major xyz float32, sensor frame) taken at pose `T_map_sensor`. With
    /// a 6x6 (x, y, z, roll, pitch, yaw) `pose_covariance` of the sensor pose (map-frame axes), the
    /// motion update runs first (see `predict`) and its roll/pitch block adds to every point's height
    /// variance. Throws std::invalid_argument, leaving the map unchanged, for a non-rigid or
    /// non-finite transform, a covariance that is not symmetric PSD, a non-finite stamp, or (when
    /// preprocessing.drop_nonfinite is false) a scan with NaN/inf rows.
    IntegrationStats integrate(const float* xyz, std::size_t n, const Eigen::Matrix4d& T_map_sensor,
                               const Matrix6d* pose_covariance = nullptr, double stamp = 0.0);

    /// Motion update to the absolute pose covariance `pose_covariance` (6x6, scaled by
    /// motion.covariance_scale): the drift since the previous covariance grows the variances. The
    /// first covariance handed in only sets the reference. The robot position is the last sensor
    /// position handed to `integrate` (the map centre before that).
    void predict(const Matrix6d& pose_covariance, double stamp);

    /// Move the map (circular buffer, no copy of the cells that stay) so its centre is near (x, y).
    void move_to(const Eigen::Vector2d& position);

    /// A consistent copy of the map, with lower_bound / upper_bound / fused_elevation computed for
    /// `region` (whole map when empty) on the copy.
    GridMap snapshot(const std::optional<CellRegion>& region = std::nullopt) const;

    std::uint64_t scan_count() const;

private:
    void predict_locked(const Matrix6d& pose_covariance);
    void prepare_index_tables();
    std::size_t fuse_scan(double stamp, const Eigen::Vector3f& sensor, IntegrationStats& stats);
    /// True when the ray from `sensor` (cells from the corner; z in m) to height `z` in buffer cell
    /// `i` enters that cell below `surface`.
    static bool ray_enters_below(std::uint32_t i, std::uint32_t rows, std::uint32_t cols, std::uint32_t start_row,
                                 std::uint32_t start_col, const Eigen::Vector3f& sensor, float z, float surface);

    MapperConfig config_;
    mutable std::mutex mutex_;
    GridMap map_;
    std::vector<ScanCell> scan_cells_;
    ScanAccumulation accumulation_;
    std::vector<std::uint32_t> row_offset_, col_index_;
    VisibilityCleanup cleanup_;
    std::uint32_t scan_stamp_ = 0;
    std::uint64_t scan_count_ = 0;
    std::optional<Eigen::Matrix4d> last_covariance_;
    Eigen::Vector2d robot_xy_;
    mutable std::mutex staging_mutex_;  ///< taken before mutex_, never the other way round
    mutable GridMap staging_;           ///< reused buffer of snapshot(), guarded by staging_mutex_
};

}  // namespace hybridtrav
