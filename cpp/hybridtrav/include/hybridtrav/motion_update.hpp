#pragma once
// Motion update: the drift of the robot pose between two updates makes the map less certain.
//
// The map is robot-centric: when the pose estimate drifts by (dx, dy, dz, dyaw) the map cells, seen
// from the robot, drift by the opposite amount. Roll and pitch are observable from gravity and are not
// drifted (as in elevation_mapping). First-order propagation per cell, with r = cell - robot (x, y):
//   variance              += S_zz
//   horizontal position   += J S_xyyaw J^T,  J = [[1, 0, -r_y], [0, 1, r_x]]
// so yaw uncertainty grows the horizontal variance with the squared distance from the robot (the
// lever arm). Out-of-view cells are never deleted by this growth: variances are capped, not cleared.

#include <Eigen/Core>

#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/mapper_config.hpp"

namespace hybridtrav {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// The (x, y, z, yaw) block of a 6x6 (x, y, z, roll, pitch, yaw) pose covariance.
Eigen::Matrix4d reduce_to_xyz_yaw(const Matrix6d& pose_covariance);

/// The drift covariance between two absolute pose covariances, `current - previous`, projected onto
/// the positive semi-definite cone (a covariance that shrank, e.g. after a loop closure, adds nothing).
Eigen::Matrix4d drift_covariance(const Eigen::Matrix4d& previous, const Eigen::Matrix4d& current);

/// Throws std::invalid_argument when `covariance` is not finite, not symmetric or not positive
/// semi-definite (within a relative tolerance of 1e-9 of its largest entry); `argument` names it.
void require_covariance(const Matrix6d& covariance, const char* argument);

/// Add the drift `drift` (x, y, z, yaw) to every known cell of `map`, whose layers `variance`,
/// `horizontal_variance_x/_y/_xy` must exist, with the robot at `robot_xy` in the map frame.
/// Variances are clamped to the config's maxima (never to +inf).
void apply_motion_update(GridMap& map, const Eigen::Matrix4d& drift, const Eigen::Vector2d& robot_xy,
                         const FusionConfig& fusion);

}  // namespace hybridtrav
