#include "hybridtrav/camera.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace hybridtrav {
namespace {

std::string number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

/// d(r_distorted)/dr of the radial model, as a function of s = r^2.
double radial_slope(const Distortion& d, double s) {
    return 1.0 + s * (3.0 * d.k1 + s * (5.0 * d.k2 + s * 7.0 * d.k3));
}

/// Smallest s = r^2 > 0 where the radial model stops growing, or infinity. Scanned on a geometric
/// grid up to r = 100 (beyond 89 degrees off-axis), then refined by bisection.
double fold_radius_squared(const Distortion& d) {
    double previous = 0.0;
    for (double s = 1e-6; s < 1e4; s *= 1.01) {
        if (radial_slope(d, s) <= 0.0) {
            double lo = previous, hi = s;
            for (int i = 0; i < 60; ++i) {
                const double mid = 0.5 * (lo + hi);
                (radial_slope(d, mid) <= 0.0 ? hi : lo) = mid;
            }
            return lo;
        }
        previous = s;
    }
    return std::numeric_limits<double>::infinity();
}

}  // namespace

PinholeCamera::PinholeCamera(const Eigen::Matrix3d& K, int width, int height, const Distortion& distortion)
    : fx_(K(0, 0)), fy_(K(1, 1)), cx_(K(0, 2)), cy_(K(1, 2)), width_(width), height_(height),
      distortion_(distortion), distorted_(!distortion.is_zero()) {
    if (!K.allFinite()) throw std::invalid_argument("camera matrix K must be finite");
    if (!(fx_ > 0.0) || !(fy_ > 0.0)) {
        throw std::invalid_argument("camera matrix K must have positive focal lengths (K is not invertible "
                                    "otherwise); got fx=" + number(fx_) + ", fy=" + number(fy_));
    }
    if (K(0, 1) != 0.0 || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0) {
        throw std::invalid_argument("camera matrix K must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] (no skew); got "
                                    "K[0,1]=" + number(K(0, 1)) + ", K[1,0]=" + number(K(1, 0)) + ", last row (" +
                                    number(K(2, 0)) + ", " + number(K(2, 1)) + ", " + number(K(2, 2)) + ")");
    }
    if (width <= 0 || height <= 0) {
        throw std::invalid_argument("camera image size must be positive; got " + std::to_string(width) + " x " +
                                    std::to_string(height));
    }
    const Distortion& d = distortion;
    if (!std::isfinite(d.k1) || !std::isfinite(d.k2) || !std::isfinite(d.p1) || !std::isfinite(d.p2) ||
        !std::isfinite(d.k3)) {
        throw std::invalid_argument("distortion coefficients (k1, k2, p1, p2, k3) must be finite");
    }
    if (distorted_) max_r2_ = fold_radius_squared(d);
}

Eigen::Matrix3d PinholeCamera::K() const {
    Eigen::Matrix3d K;
    K << fx_, 0.0, cx_, 0.0, fy_, cy_, 0.0, 0.0, 1.0;
    return K;
}

PinholeCamera PinholeCamera::scaled(int width, int height) const {
    if (width <= 0 || height <= 0) {
        throw std::invalid_argument("scaled image size must be positive; got " + std::to_string(width) + " x " +
                                    std::to_string(height));
    }
    const double sx = static_cast<double>(width) / width_;
    const double sy = static_cast<double>(height) / height_;
    Eigen::Matrix3d K;
    K << fx_ * sx, 0.0, (cx_ + 0.5) * sx - 0.5, 0.0, fy_ * sy, (cy_ + 0.5) * sy - 0.5, 0.0, 0.0, 1.0;
    return PinholeCamera(K, width, height, distortion_);
}

}  // namespace hybridtrav
