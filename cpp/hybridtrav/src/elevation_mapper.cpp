#include "hybridtrav/elevation_mapper.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace hybridtrav {
namespace {

void require_rigid(const Eigen::Matrix4d& T, const char* argument) {
    if (!T.allFinite()) {
        throw std::invalid_argument(std::string(argument) + " must be finite (got NaN or inf entries)");
    }
    const Eigen::RowVector4d bottom = T.row(3);
    if ((bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) {
        throw std::invalid_argument(std::string(argument) + " must have the last row [0, 0, 0, 1]");
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (orthogonality > 1e-5 || R.determinant() <= 0.0) {
        throw std::invalid_argument(std::string(argument) +
                                    " must be rigid: its 3x3 block must be a rotation (max |R^T R - I| = " +
                                    std::to_string(orthogonality) + ", det = " + std::to_string(R.determinant()) + ")");
    }
}

const char* kElevation = "elevation";
const char* kVariance = "variance";
const char* kHvx = "horizontal_variance_x";
const char* kHvy = "horizontal_variance_y";
const char* kHvxy = "horizontal_variance_xy";
const char* kTime = "time";
const char* kCentreHeight = "centre_height";
const char* kCentreOffset = "centre_offset";

}  // namespace

const std::vector<std::string>& ElevationMapper::layer_names() {
    static const std::vector<std::string> names{kElevation, kVariance, kHvx,          kHvy,
                                                kHvxy,      kTime,     kCentreHeight, kCentreOffset};
    return names;
}

ElevationMapper::ElevationMapper(const MapperConfig& config, const Eigen::Vector2d& center)
    : config_((config.validate(), config)),
      map_({config.length_x, config.length_y}, config.resolution, center),
      cleanup_(config.cleanup),
      robot_xy_(map_.center()),
      staging_(map_) {
    for (const auto& name : layer_names()) map_.add_layer(name);
    staging_ = map_;
    scan_cells_.assign(map_.geometry().cell_count(), ScanCell{});
    accumulation_.touched.reserve(map_.geometry().cell_count());
}

void ElevationMapper::prepare_index_tables() {
    const std::size_t start = map_.storage_offset({0, 0});
    const auto cols = static_cast<std::size_t>(map_.cols());
    const auto start_row = static_cast<int>(start / cols), start_col = static_cast<int>(start % cols);
    row_offset_.resize(static_cast<std::size_t>(map_.rows()));
    col_index_.resize(cols);
    for (int r = 0; r < map_.rows(); ++r) {
        const int b = (r + start_row) % map_.rows();
        row_offset_[static_cast<std::size_t>(r)] = static_cast<std::uint32_t>(static_cast<std::size_t>(b) * cols);
    }
    for (int c = 0; c < map_.cols(); ++c) {
        col_index_[static_cast<std::size_t>(c)] = static_cast<std::uint32_t>((c + start_col) % map_.cols());
    }
}

IntegrationStats ElevationMapper::integrate(const float* xyz, std::size_t n, const Eigen::Matrix4d& T_map_sensor,
                                            const Matrix6d* pose_covariance, double stamp) {
    // Every check runs before the first change, so a refused scan leaves the map as it was.
    require_rigid(T_map_sensor, "T_map_sensor");
    if (pose_covariance) require_covariance(*pose_covariance, "pose_covariance");
    if (!std::isfinite(stamp)) throw std::invalid_argument("stamp must be finite, got " + std::to_string(stamp));
    if (n > 0 && xyz == nullptr) throw std::invalid_argument("points must not be null");
    if (!config_.preprocessing.drop_nonfinite) {
        const std::size_t bad = count_nonfinite_rows(xyz, n);
        if (bad > 0) {
            throw std::invalid_argument("points has " + std::to_string(bad) +
                                        " rows with NaN/inf (preprocessing.drop_nonfinite is false)");
        }
    }
    IntegrationStats stats;
    stats.input_points = n;
    std::vector<float> downsampled;
    if (config_.preprocessing.voxel_size > 0.0 && n > 0) {
        stats.nonfinite_points = count_nonfinite_rows(xyz, n);
        downsampled = voxel_downsample(xyz, n, config_.preprocessing.voxel_size);
        xyz = downsampled.data();
        n = downsampled.size() / 3;
    }

    std::lock_guard<std::mutex> lock(mutex_);
    const Matrix6d covariance =
        pose_covariance ? Matrix6d(*pose_covariance * config_.motion.covariance_scale) : Matrix6d::Zero();
    if (pose_covariance) predict_locked(covariance);
    const Eigen::Vector3d t = T_map_sensor.topRightCorner<3, 1>();
    robot_xy_ = t.head<2>();
    prepare_index_tables();
    if (++scan_stamp_ == 0) {  // wrapped after 2^32 scans: forget all stamps
        std::fill(scan_cells_.begin(), scan_cells_.end(), ScanCell{});
        scan_stamp_ = 1;
    }

    // Positions relative to the corner of cell (0, 0), formed in double: exact far from the origin.
    const double r = map_.resolution();
    const Eigen::Vector2d corner = position_of(map_.geometry(), {0, 0}) - Eigen::Vector2d::Constant(0.5 * r);
    ScanFrame frame;
    frame.rotation = T_map_sensor.topLeftCorner<3, 3>().cast<float>();
    frame.offset = Eigen::Vector3d(t.x() - corner.x(), t.y() - corner.y(), t.z()).cast<float>();
    frame.inverse_resolution = static_cast<float>(1.0 / r);
    frame.rows = map_.rows();
    frame.cols = map_.cols();
    frame.row_offset = row_offset_.data();
    frame.col_index = col_index_.data();
    frame.rot_yy = static_cast<float>(covariance(3, 3));
    frame.rot_xy = static_cast<float>(-2.0 * covariance(3, 4));
    frame.rot_xx = static_cast<float>(covariance(4, 4));
    frame.min_variance = static_cast<float>(config_.fusion.min_variance);
    frame.slope2 = static_cast<float>(config_.fusion.slope_prior * config_.fusion.slope_prior);
    frame.cell_offset_variance = static_cast<float>(r * r / 6.0);
    frame.gate2 = static_cast<float>(config_.fusion.mahalanobis_threshold * config_.fusion.mahalanobis_threshold);
    frame.filter = PointFilter::for_scan(config_.preprocessing, t.z());
    frame.noise_type = config_.sensor.type;
    frame.noise = make_noise_coefficients(config_.sensor);
    frame.stamp = scan_stamp_;
    frame.ray_stride = config_.cleanup.enabled ? config_.cleanup.ray_stride : 0;

    accumulation_.clear();
    accumulate_scan(xyz, n, frame, scan_cells_.data(), accumulation_);
    stats.nonfinite_points += accumulation_.nonfinite;
    stats.range_rejected = accumulation_.range_rejected;
    stats.height_rejected = accumulation_.height_rejected;
    stats.outside_map = accumulation_.outside_map;
    stats.accepted_points = accumulation_.accepted;

    if (config_.cleanup.enabled) {
        CleanupTarget target;
        target.rows = map_.rows();
        target.cols = map_.cols();
        target.row_offset = row_offset_.data();
        target.col_index = col_index_.data();
        target.elevation = map_.raw_data(kElevation);
        target.variance = map_.raw_data(kVariance);
        target.other_layers = {map_.raw_data(kHvx),  map_.raw_data(kHvy),          map_.raw_data(kHvxy),
                               map_.raw_data(kTime), map_.raw_data(kCentreHeight), map_.raw_data(kCentreOffset)};
        target.scan = scan_cells_.data();
        target.stamp = scan_stamp_;
        target.gate2 = frame.gate2;
        const Eigen::Vector3f sensor(frame.offset.x() * frame.inverse_resolution,
                                     frame.offset.y() * frame.inverse_resolution, frame.offset.z());
        stats.rays_cast = accumulation_.ray_ends.size();
        stats.cleared_cells = cleanup_.run(target, sensor, accumulation_.ray_ends);
    }
    fuse_scan(stamp, Eigen::Vector3f(frame.offset.x() * frame.inverse_resolution,
                                     frame.offset.y() * frame.inverse_resolution, frame.offset.z()),
              stats);
    ++scan_count_;
    return stats;
}

std::size_t ElevationMapper::fuse_scan(double stamp, const Eigen::Vector3f& sensor, IntegrationStats& stats) {
    float* elevation = map_.raw_data(kElevation);
    float* variance = map_.raw_data(kVariance);
    float* hvx = map_.raw_data(kHvx);
    float* hvy = map_.raw_data(kHvy);
    float* hvxy = map_.raw_data(kHvxy);
    float* time = map_.raw_data(kTime);
    float* centre_height = map_.raw_data(kCentreHeight);
    float* centre_offset = map_.raw_data(kCentreOffset);
    const auto resolution = static_cast<float>(map_.resolution());
    const auto gate2 = static_cast<float>(config_.fusion.mahalanobis_threshold * config_.fusion.mahalanobis_threshold);
    const auto min_var = static_cast<float>(config_.fusion.min_variance);
    const auto max_var = static_cast<float>(config_.fusion.max_variance);
    const auto noise = static_cast<float>(config_.fusion.multi_height_noise);
    const float adopt = 1.0f / (gate2 * static_cast<float>(config_.fusion.multi_height_scans));
    const auto min_h = static_cast<float>(config_.min_horizontal_variance());
    const auto now = static_cast<float>(stamp);
    const bool see_through = config_.cleanup.enabled;
    const auto clear_k = static_cast<float>(config_.cleanup.sigma_factor);
    const auto clear_margin = static_cast<float>(config_.cleanup.height_margin);
    const auto rows = static_cast<std::uint32_t>(map_.rows()), cols = static_cast<std::uint32_t>(map_.cols());
    const std::uint32_t start_row = row_offset_[0] / cols, start_col = col_index_[0];
    for (const std::uint32_t i : accumulation_.touched) {
        const ScanCell& c = scan_cells_[i];
        const float h = elevation[i], v = variance[i];
        const float dz = c.z - h;
        const float s = v + c.var;
        const float scan_offset = std::sqrt(c.centre_d2) * resolution;
        if (!(std::isfinite(h) && std::isfinite(v))) {
            elevation[i] = c.z;
            variance[i] = std::clamp(c.var, min_var, max_var);
            centre_height[i] = c.centre_z;
            centre_offset[i] = scan_offset;
            ++stats.initialized_cells;
        } else if (dz * dz <= gate2 * s) {
            elevation[i] = h + (v / s) * dz;
            variance[i] = std::clamp(v * c.var / s, min_var, max_var);
            // The same surface seen again: keep the point nearest to the centre of all its scans
            // (`!(a >= b)` also replaces a NaN offset).
            if (!(scan_offset >= centre_offset[i])) {
                centre_height[i] = c.centre_z;
                centre_offset[i] = scan_offset;
            }
            ++stats.fused_cells;
        } else if (see_through && dz < 0.0f &&
                   ray_enters_below(i, rows, cols, start_row, start_col, sensor, c.z, h - clear_k * std::sqrt(v) - clear_margin)) {
            // The ray to this lower point entered the cell below the stored surface: that surface is
            // gone (the visibility clean-up's rule applied to the ray's own end cell).
            elevation[i] = c.z;
            variance[i] = std::clamp(c.var, min_var, max_var);
            centre_height[i] = c.centre_z;  // the old surface is gone, and its centre point with it
            centre_offset[i] = scan_offset;
            ++stats.cleared_cells;
            ++stats.initialized_cells;
        } else {
            // Keeps disagreeing: grow the variance so that after multi_height_scans such scans the
            // gate opens and the cell adopts the new height (at least multi_height_noise per scan).
            variance[i] = std::min(v + std::max(noise, dz * dz * adopt), max_var);
            ++stats.disagreeing_cells;
            continue;
        }
        hvx[i] = min_h;
        hvy[i] = min_h;
        hvxy[i] = 0.0f;
        time[i] = now;
    }
    return accumulation_.touched.size();
}

bool ElevationMapper::ray_enters_below(std::uint32_t i, std::uint32_t rows, std::uint32_t cols, std::uint32_t start_row,
                                       std::uint32_t start_col, const Eigen::Vector3f& sensor, float z, float surface) {
    // Logical cell of buffer offset i, its centre in cells from the map corner.
    const std::uint32_t buffer_row = i / cols, buffer_col = i % cols;
    const float cx = static_cast<float>((buffer_col + cols - start_col) % cols) + 0.5f;
    const float cy = static_cast<float>((buffer_row + rows - start_row) % rows) + 0.5f;
    const float distance = std::hypot(cx - sensor.x(), cy - sensor.y());
    // The ray crosses at most sqrt(2) cells of the cell's column before reaching z.
    const float fraction = std::min(1.0f, 1.41421356f / std::max(distance, 1e-3f));
    const float entry_height = z + (sensor.z() - z) * fraction;
    return entry_height < surface;
}

void ElevationMapper::predict(const Matrix6d& pose_covariance, double stamp) {
    require_covariance(pose_covariance, "pose_covariance");
    if (!std::isfinite(stamp)) throw std::invalid_argument("stamp must be finite, got " + std::to_string(stamp));
    std::lock_guard<std::mutex> lock(mutex_);
    predict_locked(pose_covariance * config_.motion.covariance_scale);
}

void ElevationMapper::predict_locked(const Matrix6d& pose_covariance) {
    const Eigen::Matrix4d current = reduce_to_xyz_yaw(pose_covariance);
    if (last_covariance_) {
        apply_motion_update(map_, drift_covariance(*last_covariance_, current), robot_xy_, config_.fusion);
    }
    last_covariance_ = current;
}

void ElevationMapper::move_to(const Eigen::Vector2d& position) {
    if (!position.allFinite()) throw std::invalid_argument("move_to needs a finite position");
    std::lock_guard<std::mutex> lock(mutex_);
    map_.move_to(position);
}

GridMap ElevationMapper::snapshot(const std::optional<CellRegion>& region) const {
    // Copy-assigning into the staging map reuses its memory (same layers and sizes): the map's lock
    // is held for a plain memcpy only. The reader's own copy (allocation) happens after the unlock.
    std::unique_lock<std::mutex> staging_lock(staging_mutex_);
    {
        std::lock_guard<std::mutex> lock(mutex_);
        staging_ = map_;
    }
    GridMap copy = staging_;
    staging_lock.unlock();
    if (region) {
        compute_confidence_bounds(copy, *region, config_.bounds);
    } else {
        compute_confidence_bounds(copy, config_.bounds);
    }
    return copy;
}

std::uint64_t ElevationMapper::scan_count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return scan_count_;
}

}  // namespace hybridtrav
