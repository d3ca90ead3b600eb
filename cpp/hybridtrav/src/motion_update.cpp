#include "hybridtrav/motion_update.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hybridtrav {

Eigen::Matrix4d reduce_to_xyz_yaw(const Matrix6d& pose_covariance) {
    const int index[4] = {0, 1, 2, 5};
    Eigen::Matrix4d out;
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) out(i, j) = pose_covariance(index[i], index[j]);
    }
    return out;
}

Eigen::Matrix4d drift_covariance(const Eigen::Matrix4d& previous, const Eigen::Matrix4d& current) {
    const Eigen::Matrix4d difference = 0.5 * ((current - previous) + (current - previous).transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(difference);
    const Eigen::Vector4d clamped = solver.eigenvalues().cwiseMax(0.0);
    return solver.eigenvectors() * clamped.asDiagonal() * solver.eigenvectors().transpose();
}

void require_covariance(const Matrix6d& covariance, const char* argument) {
    if (!covariance.allFinite()) {
        throw std::invalid_argument(std::string(argument) + " must be finite (got NaN or inf entries)");
    }
    const double scale = std::max(covariance.cwiseAbs().maxCoeff(), 1e-300);
    const double asymmetry = (covariance - covariance.transpose()).cwiseAbs().maxCoeff();
    if (asymmetry > 1e-9 * scale) {
        throw std::invalid_argument(std::string(argument) + " must be symmetric; max |C - C^T| = " +
                                    std::to_string(asymmetry));
    }
    Eigen::SelfAdjointEigenSolver<Matrix6d> solver(covariance, Eigen::EigenvaluesOnly);
    const double smallest = solver.eigenvalues().minCoeff();
    if (smallest < -1e-9 * scale) {
        throw std::invalid_argument(std::string(argument) + " must be positive semi-definite; smallest eigenvalue " +
                                    std::to_string(smallest));
    }
}

void apply_motion_update(GridMap& map, const Eigen::Matrix4d& drift, const Eigen::Vector2d& robot_xy,
                         const FusionConfig& fusion) {
    float* variance = map.raw_data("variance");
    float* hvx = map.raw_data("horizontal_variance_x");
    float* hvy = map.raw_data("horizontal_variance_y");
    float* hvxy = map.raw_data("horizontal_variance_xy");
    const auto dzz = static_cast<float>(drift(2, 2));
    const auto sxx = static_cast<float>(drift(0, 0)), syy = static_cast<float>(drift(1, 1));
    const auto sxy = static_cast<float>(drift(0, 1)), sxa = static_cast<float>(drift(0, 3));
    const auto sya = static_cast<float>(drift(1, 3)), saa = static_cast<float>(drift(3, 3));
    const auto max_var = static_cast<float>(fusion.max_variance);
    const auto max_h = static_cast<float>(fusion.max_horizontal_variance);
    const auto r = static_cast<float>(map.resolution());
    const auto cols = static_cast<std::size_t>(map.cols());
    const std::size_t start = map.storage_offset({0, 0});
    const auto start_col = static_cast<int>(start % cols);
    // Unknown cells hold NaN in every layer, and NaN stays NaN through + and std::min: no branch, so
    // each run of contiguous buffer columns vectorises. Logical columns [0, cols - start_col) lie at
    // buffer columns [start_col, cols), the rest wrap to [0, start_col).
    const int runs[2][2] = {{0, map.cols() - start_col}, {map.cols() - start_col, map.cols()}};
    for (int row = 0; row < map.rows(); ++row) {
        // Cell positions relative to the robot: exact small numbers even far from the origin.
        const Eigen::Vector2d first = position_of(map.geometry(), {row, 0});
        const auto ry = static_cast<float>(first.y() - robot_xy.y());
        const auto rx0 = static_cast<float>(first.x() - robot_xy.x());
        const std::size_t row_base = map.storage_offset({row, 0}) - static_cast<std::size_t>(start_col);
        const float hx = sxx - 2.0f * ry * sxa + ry * ry * saa;
        for (const auto& run : runs) {
            // Buffer offset of logical column c is base + c (indices, not pointers: base may be < 0).
            const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(row_base) + (run[0] == 0 ? start_col : start_col - map.cols());
            float* v = variance + base + run[0];
            float* x = hvx + base + run[0];
            float* y = hvy + base + run[0];
            float* xy = hvxy + base + run[0];
            for (int col = 0; col < run[1] - run[0]; ++col) {
                const float rx = rx0 + static_cast<float>(col + run[0]) * r;
                v[col] = std::min(v[col] + dzz, max_var);
                x[col] = std::min(x[col] + hx, max_h);
                y[col] = std::min(y[col] + syy + 2.0f * rx * sya + rx * rx * saa, max_h);
                xy[col] += sxy + rx * sxa - ry * sya - rx * ry * saa;
            }
        }
    }
}

}  // namespace hybridtrav
