#pragma once
// A pinhole camera with OpenCV's plumb-bob distortion (k1, k2, p1, p2, k3).
//
// Frames and pixels: points are in the camera's optical frame (x right, y down, z forward). Pixel
// coordinates follow OpenCV: (0, 0) is the CENTRE of the top-left pixel, so pixel (i, j) covers
// u in [i - 0.5, i + 0.5) and v in [j - 0.5, j + 0.5), and a point lies inside the image when
// -0.5 <= u < width - 0.5 and -0.5 <= v < height - 0.5. The pixel holding (u, v) is
// (floor(u + 0.5), floor(v + 0.5)).
//
// The radial polynomial of a real lens folds back beyond some radius (with k1 < 0 points far outside
// the field of view land inside the image again). The camera finds that radius once and treats points
// beyond it as not projectable, which OpenCV's projectPoints does not do.

#include <Eigen/Core>
#include <limits>

namespace hybridtrav {

/// Plumb-bob (Brown-Conrady) coefficients in OpenCV's order; all zero means no distortion.
struct Distortion {
    double k1 = 0.0;
    double k2 = 0.0;
    double p1 = 0.0;
    double p2 = 0.0;
    double k3 = 0.0;
    bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

class PinholeCamera {
public:
    /// Points closer than this to the image plane (z, metres) are "behind" the camera.
    static constexpr double kMinDepth = 1e-6;

    /// K = [[fx, 0, cx], [0, fy, cy], [0, 0, 1]] for a width x height image. Throws
    /// std::invalid_argument for non-finite entries, non-positive focal lengths (K not invertible),
    /// a skew or a last row other than (0, 0, 1), non-positive sizes or non-finite distortion.
    PinholeCamera(const Eigen::Matrix3d& K, int width, int height, const Distortion& distortion = {});

    double fx() const { return fx_; }
    double fy() const { return fy_; }
    double cx() const { return cx_; }
    double cy() const { return cy_; }
    int width() const { return width_; }
    int height() const { return height_; }
    const Distortion& distortion() const { return distortion_; }
    Eigen::Matrix3d K() const;
    /// Largest squared normalised radius (x/z)^2 + (y/z)^2 at which the radial model is still
    /// one-to-one (infinity when it never folds back).
    double max_radius_squared() const { return max_r2_; }

    /// Pixel coordinates of a camera-frame point, whether or not they fall inside the image.
    /// Returns false (uv untouched) when the point is behind the camera or beyond the fold radius.
    bool project_to_plane(const Eigen::Vector3d& point, Eigen::Vector2d& uv) const {
        if (!(point.z() > kMinDepth)) return false;
        const double x = point.x() / point.z();
        const double y = point.y() / point.z();
        const double r2 = x * x + y * y;
        if (!(r2 <= max_r2_)) return false;
        if (!distorted_) {
            uv = {fx_ * x + cx_, fy_ * y + cy_};
            return true;
        }
        const Distortion& d = distortion_;
        const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        const double xy = x * y;
        const double xd = x * radial + 2.0 * d.p1 * xy + d.p2 * (r2 + 2.0 * x * x);
        const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * xy;
        uv = {fx_ * xd + cx_, fy_ * yd + cy_};
        return true;
    }

    /// True when pixel coordinates (u, v) lie inside the image (see the header comment).
    bool in_image(const Eigen::Vector2d& uv) const {
        return uv.x() >= -0.5 && uv.x() < width_ - 0.5 && uv.y() >= -0.5 && uv.y() < height_ - 0.5;
    }

    /// Project a point; true when it is in front of the camera and lands inside the image.
    bool project(const Eigen::Vector3d& point, Eigen::Vector2d& uv) const {
        return project_to_plane(point, uv) && in_image(uv);
    }

    /// The same camera for an image resized to width x height (pixel centres kept aligned:
    /// fx' = fx * sx, cx' = (cx + 0.5) * sx - 0.5 with sx = width / old width; same for y).
    PinholeCamera scaled(int width, int height) const;

private:
    double fx_, fy_, cx_, cy_;
    int width_, height_;
    Distortion distortion_;
    bool distorted_;
    double max_r2_ = std::numeric_limits<double>::infinity();
};

}  // namespace hybridtrav
