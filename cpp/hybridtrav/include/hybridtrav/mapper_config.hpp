#pragma once
// Configuration of the elevation mapper, with the defaults documented in docs/elevation_mapping.md
// (the Python side, python/hybridtrav/config/mapper.yaml, ships the same numbers).

#include "hybridtrav/sensor_noise.hpp"

namespace hybridtrav {

/// Which points of a scan are used (applied in the sensor frame and, for heights, the map frame).
struct PreprocessingConfig {
    double min_range = 0.5;   ///< m; closer returns hit the robot itself
    double max_range = 60.0;  ///< m
    /// Height band relative to the sensor origin's height in the map frame (m): points outside
    /// [sensor_z + min_height, sensor_z + max_height] are ignored (e.g. tree canopy above the robot).
    double min_height = -1e9;
    double max_height = 1e9;
    double voxel_size = 0.0;  ///< m; > 0 downsamples the scan with PCL's VoxelGrid first (off by default)
    /// true: rows with NaN/inf are dropped and counted; false: such a scan is refused.
    bool drop_nonfinite = true;
};

/// Measurement fusion: 1-D Kalman filter per cell with a Mahalanobis gate.
struct FusionConfig {
    /// Typical terrain slope (rise over run); turns a point's horizontal uncertainty into height variance.
    double slope_prior = 0.1;
    double min_variance = 1e-6;    ///< m^2; floor of every point and cell variance (no 0/0 with a perfect sensor)
    double max_variance = 1e4;     ///< m^2; ceiling; cells are capped there, never deleted
    double mahalanobis_threshold = 2.5;
    /// Each scan that disagrees with a cell inflates its variance by at least this (m^2) ...
    double multi_height_noise = 1e-4;
    /// ... and by enough that a cell that keeps disagreeing adopts the new height after this many scans.
    int multi_height_scans = 3;
    double min_horizontal_variance = -1.0;  ///< m^2; < 0 means (resolution / 2)^2
    double max_horizontal_variance = 0.5;   ///< m^2
};

/// Motion update: pose drift between updates grows the cells' variances.
struct MotionConfig {
    double covariance_scale = 1.0;  ///< multiplies every pose covariance handed in
};

/// Visibility clean-up: rays that pass below a stored surface remove it.
struct CleanupConfig {
    bool enabled = true;
    int ray_stride = 16;            ///< one ray per this many accepted points
    double sigma_factor = 3.0;      ///< the surface's lower edge is elevation - sigma_factor * sigma
    double height_margin = 0.05;    ///< m; the ray must pass this far below that edge
    double end_margin_cells = 1.0;  ///< cells before the ray's end are not checked (noise along the beam)
    int block_cells = 8;            ///< coarse block size of the first, cheap pass along each ray
};

/// Confidence bounds and fused elevation (computed on snapshots; see confidence_bounds.hpp).
struct BoundsConfig {
    double sigma_factor = 2.0;  ///< bounds are elevation -/+ sigma_factor * sigma of the neighbours
    int max_radius_cells = 2;   ///< neighbourhood radius cap, in cells
};

struct MapperConfig {
    double length_x = 40.0;   ///< m
    double length_y = 40.0;   ///< m
    double resolution = 0.1;  ///< m
    SensorNoiseConfig sensor;
    PreprocessingConfig preprocessing;
    FusionConfig fusion;
    MotionConfig motion;
    CleanupConfig cleanup;
    BoundsConfig bounds;

    /// Throws std::invalid_argument naming the first invalid field (e.g. "fusion.min_variance").
    void validate() const;
    /// The floor of the horizontal variances after resolving the "< 0 means auto" default.
    double min_horizontal_variance() const;
};

}  // namespace hybridtrav
