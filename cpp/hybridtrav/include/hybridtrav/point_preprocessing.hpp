#pragma once
// Point preprocessing: which points of a scan reach the measurement update.
//
// The per-point tests (finite, range limits, height band) are inline so that the integration loop
// applies them in the same pass as the transform; voxel downsampling (PCL VoxelGrid, linked
// privately) is a separate pass over the scan in the sensor frame, run only when enabled.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <vector>

#include "hybridtrav/mapper_config.hpp"

namespace hybridtrav {

/// Per-scan thresholds in float, squared where that saves a square root.
struct PointFilter {
    float min_range2 = 0.0f;
    float max_range2 = 0.0f;
    float min_z = 0.0f;  ///< absolute map-frame height limits for this scan
    float max_z = 0.0f;

    /// Thresholds for a scan whose sensor origin lies at height `sensor_z` in the map frame.
    static PointFilter for_scan(const PreprocessingConfig& config, double sensor_z);

    /// Range test on the squared sensor-frame range; false for NaN.
    bool range_ok(float range2) const { return range2 >= min_range2 && range2 <= max_range2; }
    /// Height-band test on the map-frame height; false for NaN.
    bool height_ok(float z) const { return z >= min_z && z <= max_z; }
};

/// Number of rows of an (n, 3) row-major array with a NaN or infinite coordinate.
std::size_t count_nonfinite_rows(const float* xyz, std::size_t n);

/// The centroids of the occupied `voxel_size` voxels of an (n, 3) row-major cloud (PCL VoxelGrid);
/// non-finite rows are dropped. Throws std::invalid_argument when voxel_size is not positive, or
/// when the voxel count would overflow PCL's 32-bit voxel index (PCL itself only warns then).
std::vector<float> voxel_downsample(const float* xyz, std::size_t n, double voxel_size);

}  // namespace hybridtrav
