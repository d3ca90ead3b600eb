#include "hybridtrav/scan_accumulator.hpp"

#include <cmath>
#include <limits>

namespace hybridtrav {
namespace {

// One instantiation per noise model: the model is resolved at compile time, no per-point dispatch.
template <SensorNoiseType Type>
void accumulate(const float* xyz, std::size_t n, const ScanFrame& f, ScanCell* cells, ScanAccumulation& out) {
    const Eigen::Matrix3f& R = f.rotation;
    const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
    const float r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
    const float r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
    const float tx = f.offset.x(), ty = f.offset.y(), tz = f.offset.z();
    const float inv_res = f.inverse_resolution;
    const auto cols_f = static_cast<float>(f.cols), rows_f = static_cast<float>(f.rows);
    const std::uint32_t stamp = f.stamp;
    const float gate2 = f.gate2;
    const float flt_max = std::numeric_limits<float>::max();
    // Local copies: stores into `cells` could alias the frame's floats and force reloads per point.
    const NoiseCoefficients noise = f.noise;
    const PointFilter filter = f.filter;
    const float slope2 = f.slope2, cell_offset_variance = f.cell_offset_variance, min_variance = f.min_variance;
    const float rot_yy = f.rot_yy, rot_xy = f.rot_xy, rot_xx = f.rot_xx;
    const std::uint32_t* row_offset = f.row_offset;
    const std::uint32_t* col_index = f.col_index;
    const int ray_stride = f.ray_stride;
    std::size_t nonfinite = 0, range_rejected = 0, height_rejected = 0, outside = 0, accepted = 0;
    // Every ray_stride-th point, starting at a phase that changes from scan to scan: within a scan
    // the rays of a spinning lidar then share azimuths across rings (the same cells, cache-friendly),
    // and successive scans sweep the other azimuths.
    int ray_countdown = ray_stride > 0 ? 1 + static_cast<int>((stamp * 7u) % static_cast<std::uint32_t>(ray_stride)) : 0;

    for (std::size_t k = 0; k < n; ++k) {
        const float px = xyz[3 * k], py = xyz[3 * k + 1], pz = xyz[3 * k + 2];
        const float r2 = px * px + py * py + pz * pz;
        if (!(r2 <= flt_max)) {  // NaN or inf in any coordinate
            ++nonfinite;
            continue;
        }
        if (!filter.range_ok(r2)) {
            ++range_rejected;
            continue;
        }
        const float vx = r00 * px + r01 * py + r02 * pz;
        const float vy = r10 * px + r11 * py + r12 * pz;
        const float vz = r20 * px + r21 * py + r22 * pz;
        const float z = vz + tz;
        if (!filter.height_ok(z)) {
            ++height_rejected;
            continue;
        }
        const float cx = (vx + tx) * inv_res;
        const float cy = (vy + ty) * inv_res;
        if (ray_stride > 0 && --ray_countdown <= 0) {
            ray_countdown = ray_stride;
            out.ray_ends.emplace_back(cx, cy, z);
        }
        if (!(cx >= 0.0f && cx < cols_f && cy >= 0.0f && cy < rows_f)) {
            ++outside;
            continue;
        }
        ++accepted;
        const int col = static_cast<int>(cx);  // truncation = floor, cx >= 0
        const int row = static_cast<int>(cy);
        const float range = std::sqrt(r2);
        const float uz = vz * (1.0f / range);
        const PointVariance pv = point_variance<Type>(noise, range, pz, uz);
        // On a slope, a horizontal error becomes a height error: slope prior^2 x (point's horizontal
        // variance + its offset from the cell centre, r^2/6), as a first-order term.
        float var = pv.vertical + slope2 * (pv.horizontal + cell_offset_variance) + rot_yy * vy * vy +
                    rot_xy * vx * vy + rot_xx * vx * vx;
        var = var > min_variance ? var : min_variance;  // (std::fmax is a libm call here)

        const std::uint32_t i = row_offset[row] + col_index[col];
        ScanCell& c = cells[i];
        const float fx = cx - static_cast<float>(col) - 0.5f, fy = cy - static_cast<float>(row) - 0.5f;
        // Every point competes for the centre, also one the surface ignores (clearly below it).
        const float d2 = fx * fx + fy * fy;
        if (c.stamp != stamp) {
            c.stamp = stamp;
            c.z = z;
            c.var = var;
            c.centre_z = z;
            c.centre_d2 = d2;
            out.touched.push_back(i);
            continue;
        }
        if (d2 < c.centre_d2) {
            c.centre_z = z;
            c.centre_d2 = d2;
        }
        const float dz = z - c.z;
        const float s = c.var + var;
        if (dz * dz <= gate2 * s) {  // same surface: inverse-variance fusion
            const float gain = c.var * (1.0f / s);
            c.z += gain * dz;
            c.var = gain * var;
        } else if (dz > 0.0f) {  // a higher surface in the same scan wins
            c.z = z;
            c.var = var;
        }
    }
    out.nonfinite += nonfinite;
    out.range_rejected += range_rejected;
    out.height_rejected += height_rejected;
    out.outside_map += outside;
    out.accepted += accepted;
}

}  // namespace

void ScanAccumulation::clear() {
    nonfinite = range_rejected = height_rejected = outside_map = accepted = 0;
    touched.clear();
    ray_ends.clear();
}

void accumulate_scan(const float* xyz, std::size_t n, const ScanFrame& frame, ScanCell* cells, ScanAccumulation& out) {
    switch (frame.noise_type) {
        case SensorNoiseType::perfect: accumulate<SensorNoiseType::perfect>(xyz, n, frame, cells, out); break;
        case SensorNoiseType::laser: accumulate<SensorNoiseType::laser>(xyz, n, frame, cells, out); break;
        case SensorNoiseType::stereo: accumulate<SensorNoiseType::stereo>(xyz, n, frame, cells, out); break;
        case SensorNoiseType::structured_light:
            accumulate<SensorNoiseType::structured_light>(xyz, n, frame, cells, out);
            break;
    }
}

}  // namespace hybridtrav
