#include "hybridtrav/visibility_cleanup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hybridtrav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// Walk the unit cells of a 2-D grid crossed by p(t) = a + t (b - a) for t in [t0, t1] (Amanatides &
/// Woo). Calls visit(ix, iy, t_enter, t_exit); stops early when visit returns false.
template <typename Visit>
void walk(float ax, float ay, float bx, float by, float t0, float t1, Visit&& visit) {
    const float dx = bx - ax, dy = by - ay;
    const float sx = ax + t0 * dx, sy = ay + t0 * dy;
    int ix = static_cast<int>(std::floor(sx)), iy = static_cast<int>(std::floor(sy));
    const int step_x = dx > 0.0f ? 1 : -1, step_y = dy > 0.0f ? 1 : -1;
    const float delta_x = dx != 0.0f ? std::fabs(1.0f / dx) : kInf;
    const float delta_y = dy != 0.0f ? std::fabs(1.0f / dy) : kInf;
    float next_x = dx != 0.0f ? (static_cast<float>(ix + (dx > 0.0f)) - ax) / dx : kInf;
    float next_y = dy != 0.0f ? (static_cast<float>(iy + (dy > 0.0f)) - ay) / dy : kInf;
    float t = t0;
    while (t < t1) {
        const float t_exit = std::min({next_x, next_y, t1});
        if (!visit(ix, iy, t, t_exit)) return;
        if (next_x < next_y) {
            ix += step_x;
            next_x += delta_x;
        } else {
            iy += step_y;
            next_y += delta_y;
        }
        t = t_exit;
    }
}

/// Clip p(t) = a + t (b - a), t in [0, 1], to the box [0, w) x [0, h); false when it misses.
bool clip(float ax, float ay, float bx, float by, float w, float h, float& t0, float& t1) {
    t0 = 0.0f;
    t1 = 1.0f;
    const float d[2] = {bx - ax, by - ay}, a[2] = {ax, ay}, hi[2] = {w, h};
    for (int k = 0; k < 2; ++k) {
        if (d[k] == 0.0f) {
            if (a[k] < 0.0f || a[k] >= hi[k]) return false;
            continue;
        }
        float ta = (0.0f - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 < t1;
}

}  // namespace

void VisibilityCleanup::build_block_maxima(const CleanupTarget& target) {
    const int b = config_.block_cells;
    block_rows_ = (target.rows + b - 1) / b;
    block_cols_ = (target.cols + b - 1) / b;
    block_max_.assign(static_cast<std::size_t>(block_rows_) * block_cols_, -kInf);
    // Logical columns [0, cols - start) lie at buffer columns [start, cols), the rest wrap to [0, start):
    // two contiguous runs per row, reduced block by block (vectorisable; NaN never wins the max).
    const int start = static_cast<int>(target.col_index[0]);
    const int runs[2][2] = {{0, target.cols - start}, {target.cols - start, target.cols}};
    for (int row = 0; row < target.rows; ++row) {
        float* blocks = block_max_.data() + static_cast<std::size_t>(row / b) * block_cols_;
        for (const auto& run : runs) {
            const int shift = run[0] == 0 ? start : start - target.cols;  // buffer col = logical col + shift
            const float* h = target.elevation + target.row_offset[row] + (run[0] + shift);  // logical run[0]
            for (int col = run[0]; col < run[1];) {
                const int block = col / b;
                const int stop = std::min(run[1], (block + 1) * b);
                float m = blocks[block];
                for (; col < stop; ++col) m = h[col - run[0]] > m ? h[col - run[0]] : m;
                blocks[block] = m;
            }
        }
    }
    map_max_ = -kInf;
    for (const float m : block_max_) map_max_ = std::max(map_max_, m);
}

std::size_t VisibilityCleanup::run(const CleanupTarget& target, const Eigen::Vector3f& sensor,
                                   const std::vector<Eigen::Vector3f>& ends) {
    cells_visited_ = 0;
    if (ends.empty()) return 0;
    build_block_maxima(target);
    std::size_t cleared = 0;
    for (const auto& end : ends) cleared += cast(target, sensor, end);
    return cleared;
}

std::size_t VisibilityCleanup::cast(const CleanupTarget& target, const Eigen::Vector3f& s, const Eigen::Vector3f& e) {
    const float length = std::hypot(e.x() - s.x(), e.y() - s.y());
    if (length <= static_cast<float>(config_.end_margin_cells)) return 0;
    float t0, t1;
    if (!clip(s.x(), s.y(), e.x(), e.y(), static_cast<float>(target.cols), static_cast<float>(target.rows), t0, t1)) {
        return 0;
    }
    t1 = std::min(t1, 1.0f - static_cast<float>(config_.end_margin_cells) / length);
    // Only the part of the ray below the highest surface of the whole map can contradict anything.
    const float dz = e.z() - s.z();
    const float top = map_max_ - static_cast<float>(config_.height_margin);
    if (dz < 0.0f) {
        t0 = std::max(t0, (top - s.z()) / dz);
    } else if (dz > 0.0f) {
        t1 = std::min(t1, (top - s.z()) / dz);
    } else if (s.z() >= top) {
        return 0;
    }
    if (!(t0 < t1)) return 0;
    const auto sigma_k = static_cast<float>(config_.sigma_factor);
    const auto margin = static_cast<float>(config_.height_margin);
    const float inv_b = 1.0f / static_cast<float>(config_.block_cells);
    std::size_t cleared = 0;

    auto fine = [&](int ix, int iy, float ta, float tb) {
        if (ix < 0 || iy < 0 || ix >= target.cols || iy >= target.rows) return true;
        ++cells_visited_;
        const std::uint32_t i = target.row_offset[iy] + target.col_index[ix];
        const float h = target.elevation[i];
        const float ray_z = s.z() + 0.5f * (ta + tb) * dz;
        if (!(h - margin > ray_z)) return true;  // also skips unknown cells (NaN)
        const float var = target.variance[i];
        if (!(h - sigma_k * std::sqrt(var) - margin > ray_z)) return true;
        const ScanCell& c = target.scan[i];
        if (c.stamp == target.stamp) {
            const float d = c.z - h;
            if (d >= 0.0f || d * d <= target.gate2 * (var + c.var)) return true;  // seen again this scan
        }
        const float nan = std::numeric_limits<float>::quiet_NaN();
        target.elevation[i] = nan;
        target.variance[i] = nan;
        for (float* layer : target.other_layers) layer[i] = nan;
        ++cleared;
        return true;
    };
    auto coarse = [&](int bx, int by, float ta, float tb) {
        if (bx < 0 || by < 0 || bx >= block_cols_ || by >= block_rows_) return true;
        const float lowest_ray = s.z() + std::min(ta, tb) * dz;
        const float lowest = std::min(lowest_ray, s.z() + std::max(ta, tb) * dz);
        if (block_max_[static_cast<std::size_t>(by) * block_cols_ + bx] - margin > lowest) {
            walk(s.x(), s.y(), e.x(), e.y(), ta, tb, fine);
        }
        return true;
    };
    walk(s.x() * inv_b, s.y() * inv_b, e.x() * inv_b, e.y() * inv_b, t0, t1, coarse);
    return cleared;
}

}  // namespace hybridtrav
