#pragma once
// Unevenness point descriptor (UPD; Bellone's chapter, eqs. 15-17) on a raw point cloud.
//
// For every query point p: its neighbours P within the descriptor radius d_m, their unit surface
// normals n_i (PCL's normal estimation: pcl::computePointNormal, the per-point PCA routine of
// pcl::NormalEstimation, over the neighbours within the normal radius; oriented consistently:
// towards +z, or towards a viewpoint such as the sensor), r = sum n_i, zeta = |r| / k (k = neighbours with
// a valid normal; 1 = all normals parallel = perfectly even, smaller = uneven) and the mean
// inclination theta = acos(r_z / |r|). `rasterize_upd` writes per-cell means into the map layers
// `upd_zeta`, `upd_theta` and the cost `upd_cost` (see bellone_traversability.hpp for T = zeta).
//
// One radius search per point, at the larger radius, serves both neighbourhoods: FLANN's k-d tree
// (the one pcl::KdTreeFLANN wraps, same leaf size), queried directly to skip the wrapper's
// per-query allocations and OpenMP region.
// A voxel-grid downsampling (PCL VoxelGrid, centroid per voxel) may run first: it bounds the cost
// of the radius searches on dense near-range LIDAR returns; descriptors are then computed for the
// downsampled points. Single-threaded. PCL stays inside the library: this header uses Eigen only.

#include <Eigen/Core>

#include "hybridtrav/bellone_traversability.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

using PointMatrix = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct UpdConfig {
    double voxel_size = 0.1;          ///< metres; 0 = no downsampling
    double normal_radius = 0.3;       ///< metres, neighbourhood of the PCA normal
    double descriptor_radius = 0.5;   ///< d_m, metres
    bool orient_to_viewpoint = false; ///< false: normals point to +z; true: towards `viewpoint`
    Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

struct UpdResult {
    PointMatrix points;      ///< the query points (after downsampling), same frame as the input
    PointMatrix normals;     ///< unit normals, NaN where too few neighbours for a plane
    Eigen::VectorXf zeta;    ///< |r| / k, NaN where k = 0
    Eigen::VectorXf theta;   ///< acos(r_z / |r|), radians, NaN where k = 0 or |r| = 0
    Eigen::VectorXi neighbours;  ///< k
};

/// UPD of every point of `points` (N x 3, metres). Throws std::invalid_argument for an empty
/// cloud, a non-finite point (naming its index) or a voxel size too small for the cloud's extent.
UpdResult compute_upd(const Eigen::Ref<const PointMatrix>& points, const UpdConfig& config);

/// Mean zeta and theta of the UPD points falling in each cell (points in the map frame) into the
/// layers `upd_zeta`, `upd_theta` (NaN for cells without points), then `upd_cost` via
/// `compute_bellone_cost(map, BelloneMethod::upd, bellone)`.
void rasterize_upd(GridMap& map, const UpdResult& upd, const BelloneConfig& bellone);

}  // namespace hybridtrav
