// Plane fits from moment tables (see plane_fit.hpp for the definitions and the valid-cell rule).
#include "hybridtrav/plane_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <vector>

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

namespace {

inline PlaneFit fit_plane_inline(const PlaneMoments& m, double cell_size) {
    PlaneFit fit;
    if (m.n < 3) return fit;
    // Central moments (sums of products of deviations from the centroid).
    const double inverse_n = 1.0 / m.n;
    const double cxx = m.xx - m.x * m.x * inverse_n;
    const double cyy = m.yy - m.y * m.y * inverse_n;
    const double cxy = m.xy - m.x * m.y * inverse_n;
    const double cxz = m.xz - m.x * m.z * inverse_n;
    const double cyz = m.yz - m.y * m.z * inverse_n;
    const double czz = m.zz - m.z * m.z * inverse_n;
    const double det = cxx * cyy - cxy * cxy;
    // Collinear cell centres give det = 0 up to rounding; the relative bound keeps rounding out.
    if (!(det > 1e-9 * cxx * cyy) || cxx <= 0 || cyy <= 0) return fit;
    const double inverse_det = 1.0 / det;
    const double a = (cxz * cyy - cyz * cxy) * inverse_det;  // metres per cell
    const double b = (cyz * cxx - cxz * cxy) * inverse_det;
    const double residual_ss = std::max(0.0, czz - a * cxz - b * cyz);
    const double inverse_cell = 1.0 / cell_size;
    fit.valid = true;
    fit.gradient_x = a * inverse_cell;
    fit.gradient_y = b * inverse_cell;
    const double g2 = fit.gradient_x * fit.gradient_x + fit.gradient_y * fit.gradient_y;
    // Float transcendental functions: the layers are float, and they halve the cost per cell.
    fit.slope = std::atan(std::sqrt(static_cast<float>(g2)));
    // A vertical residual e lies e / sqrt(1 + |g|^2) from the plane, perpendicularly.
    const double dof = m.n > 3 ? m.n - 3 : 1.0;
    fit.roughness = std::sqrt(static_cast<float>(residual_ss / ((1.0 + g2) * dof)));
    return fit;
}

}  // namespace

PlaneFit fit_plane(const PlaneMoments& m, double cell_size) { return fit_plane_inline(m, cell_size); }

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

namespace {

constexpr int kChannels = 10;  // n, x, y, z, xx, xy, yy, xz, yz, zz

// Per-column running sums carry only what varies down a column: n, y, yy, z, yz, zz. The other
// four window sums follow from them because x is the same for every cell of a column
// (sum x = x n, sum xx = x^2 n, sum xy = x sum y, sum xz = x sum z); they are formed in the
// row pass. Layout: kColumnChannels doubles per column, `pad` zero columns on each side so that box
// sums need no clipping.
constexpr int kColumnChannels = 6;

// Add (sign = +1) or remove (-1) row `r`. Branch-free: an unknown cell adds zeros.
void accumulate_row(const LayerMatrix& elevation, int r, double sign, int row_mid, double z_ref, int pad,
                    std::vector<double>& column_sums) {
    const int cols = static_cast<int>(elevation.cols());
    double* s = column_sums.data() + static_cast<std::size_t>(pad) * kColumnChannels;
    const float* row = elevation.data() + static_cast<std::size_t>(r) * cols;
    const double y = r - row_mid;
    for (int c = 0; c < cols; ++c, s += kColumnChannels) {
        const bool known = std::isfinite(row[c]);
        const double w = known ? sign : 0.0;
        const double z = known ? row[c] - z_ref : 0.0;
        const double wy = w * y, wz = w * z;
        s[0] += w;
        s[1] += wy;
        s[2] += wy * y;
        s[3] += wz;
        s[4] += wy * z;
        s[5] += wz * z;
    }
}

}  // namespace

void fit_local_planes(const LayerMatrix& elevation, double cell_size, int half, double min_valid_fraction,
                      LayerMatrix& slope, LayerMatrix& roughness) {
    // The window sums are box filters of the ten moment layers, computed separably: running sums
    // down each column (add the row entering the window, remove the one leaving), then a prefix
    // sum along the row -- the summed-area table of one row band at a time. Same sums as a full
    // 2-D table, but the working set is a few rows of doubles instead of ten map-sized tables.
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
    const double min_count = min_valid_cells(half, min_valid_fraction);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    slope.setConstant(rows, cols, nan);
    roughness.setConstant(rows, cols, nan);
    const int pad = half + 1;
    const std::size_t padded = static_cast<std::size_t>(cols) + 2 * pad;
    std::vector<double> column_sums(kColumnChannels * padded, 0.0);
    std::vector<double> prefix(kChannels * (padded + 1));
    auto add = [&](int row, double sign) { accumulate_row(elevation, row, sign, row_mid, z_ref, pad, column_sums); };
    for (int r = 0; r < std::min(half, rows); ++r) add(r, 1.0);
    for (int r = 0; r < rows; ++r) {
        if (r + half < rows) add(r + half, 1.0);
        if (r - half - 1 >= 0) add(r - half - 1, -1.0);
        // Prefix sums along the row of the ten window channels (independent add chains).
        for (int k = 0; k < kChannels; ++k) prefix[k] = 0.0;
        for (std::size_t i = 0; i < padded; ++i) {
            const double* in = column_sums.data() + i * kColumnChannels;
            const double x = static_cast<double>(i) - pad - col_mid;
            const double column[kChannels] = {in[0], x * in[0], in[1], in[3], x * x * in[0],
                                              x * in[1], in[2], x * in[3], in[4], in[5]};
            double* out = prefix.data() + (i + 1) * kChannels;
            for (int k = 0; k < kChannels; ++k) out[k] = out[k - kChannels] + column[k];
        }
        for (int c = 0; c < cols; ++c) {
            if (!std::isfinite(elevation(r, c))) continue;
            // Column c sits at padded index c + pad; its window [c - half, c + half] is
            // prefix[c + pad + half + 1] - prefix[c + pad - half].
            const double* high = prefix.data() + static_cast<std::size_t>(c + pad + half + 1) * kChannels;
            const double* low = prefix.data() + static_cast<std::size_t>(c + pad - half) * kChannels;
            PlaneMoments m;
            m.n = high[0] - low[0];
            if (m.n < min_count) continue;
            m.x = high[1] - low[1]; m.y = high[2] - low[2]; m.z = high[3] - low[3];
            m.xx = high[4] - low[4]; m.xy = high[5] - low[5]; m.yy = high[6] - low[6];
            m.xz = high[7] - low[7]; m.yz = high[8] - low[8]; m.zz = high[9] - low[9];
            // Central moments do not depend on the origin of x and y, and the x, y sums are exact
            // integers in double, so the fit needs no shift to the window centre.
            const PlaneFit fit = fit_plane_inline(m, cell_size);
            if (!fit.valid) continue;
            slope(r, c) = static_cast<float>(fit.slope);
            roughness(r, c) = static_cast<float>(fit.roughness);
        }
    }
}

}  // namespace hybridtrav
