// Plane fits from moment tables (see plane_fit.hpp for the definitions and the valid-cell rule).
#include "hybridtrav/plane_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hybridtrav/summed_area.hpp"

namespace hybridtrav {

PlaneMoments& PlaneMoments::operator+=(const PlaneMoments& o) {
    n += o.n; x += o.x; y += o.y; z += o.z;
    xx += o.xx; xy += o.xy; yy += o.yy; xz += o.xz; yz += o.yz; zz += o.zz;
    return *this;
}

PlaneMoments PlaneMoments::operator-(const PlaneMoments& o) const {
    PlaneMoments d;
    d.n = n - o.n; d.x = x - o.x; d.y = y - o.y; d.z = z - o.z;
    d.xx = xx - o.xx; d.xy = xy - o.xy; d.yy = yy - o.yy; d.xz = xz - o.xz; d.yz = yz - o.yz; d.zz = zz - o.zz;
    return d;
}

PlaneMoments PlaneMoments::of_point(double px, double py, double pz) {
    PlaneMoments m;
    m.n = 1; m.x = px; m.y = py; m.z = pz;
    m.xx = px * px; m.xy = px * py; m.yy = py * py; m.xz = px * pz; m.yz = py * pz; m.zz = pz * pz;
    return m;
}

PlaneMoments PlaneMoments::shifted(double x0, double y0) const {
    PlaneMoments s = *this;
    s.x = x - n * x0;
    s.y = y - n * y0;
    s.xx = xx - 2.0 * x0 * x + n * x0 * x0;
    s.yy = yy - 2.0 * y0 * y + n * y0 * y0;
    s.xy = xy - x0 * y - y0 * x + n * x0 * y0;
    s.xz = xz - x0 * z;
    s.yz = yz - y0 * z;
    return s;
}

PlaneFit fit_plane(const PlaneMoments& m, double cell_size) {
    PlaneFit fit;
    if (m.n < 3) return fit;
    // Central moments (sums of products of deviations from the centroid).
    const double cxx = m.xx - m.x * m.x / m.n;
    const double cyy = m.yy - m.y * m.y / m.n;
    const double cxy = m.xy - m.x * m.y / m.n;
    const double cxz = m.xz - m.x * m.z / m.n;
    const double cyz = m.yz - m.y * m.z / m.n;
    const double czz = m.zz - m.z * m.z / m.n;
    const double det = cxx * cyy - cxy * cxy;
    // Collinear cell centres give det = 0 up to rounding; the relative bound keeps rounding out.
    if (!(det > 1e-9 * cxx * cyy) || cxx <= 0 || cyy <= 0) return fit;
    const double a = (cxz * cyy - cyz * cxy) / det;  // metres per cell
    const double b = (cyz * cxx - cxz * cxy) / det;
    const double residual_ss = std::max(0.0, czz - a * cxz - b * cyz);
    fit.valid = true;
    fit.gradient_x = a / cell_size;
    fit.gradient_y = b / cell_size;
    const double g2 = fit.gradient_x * fit.gradient_x + fit.gradient_y * fit.gradient_y;
    fit.slope = std::atan(std::sqrt(g2));
    // Vertical residual e is e / sqrt(1 + |g|^2) away from the plane, perpendicularly.
    const double dof = m.n > 3 ? m.n - 3 : 1.0;
    fit.roughness = std::sqrt(residual_ss / (1.0 + g2) / dof);
    return fit;
}

int window_half_width(double radius, double cell_size) {
    if (!(radius > 0) || !std::isfinite(radius)) {
        throw std::invalid_argument("window radius must be a positive number of metres, got " + std::to_string(radius));
    }
    if (!(cell_size > 0) || !std::isfinite(cell_size)) {
        throw std::invalid_argument("cell size must be positive, got " + std::to_string(cell_size));
    }
    const double side_cells = std::sqrt(M_PI) * radius / cell_size;  // same area as the disc
    return std::max(1, static_cast<int>(std::lround((side_cells - 1.0) / 2.0)));
}

int min_valid_cells(int half, double min_valid_fraction) {
    const double window = (2.0 * half + 1.0) * (2.0 * half + 1.0);
    return std::max(3, static_cast<int>(std::ceil(min_valid_fraction * window - 1e-9)));
}

void fit_local_planes(const LayerMatrix& elevation, double cell_size, int half, double min_valid_fraction,
                      LayerMatrix& slope, LayerMatrix& roughness) {
    const int rows = static_cast<int>(elevation.rows());
    const int cols = static_cast<int>(elevation.cols());
    double z_sum = 0;
    long valid = 0;
    for (Eigen::Index i = 0; i < elevation.size(); ++i) {
        if (std::isfinite(elevation.data()[i])) {
            z_sum += elevation.data()[i];
            ++valid;
        }
    }
    const double z_ref = valid ? z_sum / static_cast<double>(valid) : 0.0;
    const int row_mid = rows / 2;
    const int col_mid = cols / 2;
    SummedAreaTable<PlaneMoments> table;
    table.build(rows, cols, [&](int r, int c) {
        const float z = elevation(r, c);
        return std::isfinite(z) ? PlaneMoments::of_point(c - col_mid, r - row_mid, z - z_ref) : PlaneMoments{};
    });
    const double min_count = min_valid_cells(half, min_valid_fraction);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    slope.setConstant(rows, cols, nan);
    roughness.setConstant(rows, cols, nan);
    for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            if (!std::isfinite(elevation(r, c))) continue;
            const PlaneMoments m = table.centered_sum(r, c, half);
            if (m.n < min_count) continue;
            const PlaneFit fit = fit_plane(m.shifted(c - col_mid, r - row_mid), cell_size);
            if (!fit.valid) continue;
            slope(r, c) = static_cast<float>(fit.slope);
            roughness(r, c) = static_cast<float>(fit.roughness);
        }
    }
}

}  // namespace hybridtrav
