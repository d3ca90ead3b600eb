// van Herk / Gil-Werman sliding maximum (see the header); the minimum is the maximum of -x.
#include "hybridtrav/sliding_extrema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace hybridtrav {
namespace {

constexpr float kLowest = -std::numeric_limits<float>::infinity();

// Maximum over [i - half, i + half] of a line of n values (already free of NaN: unknown = -inf).
// `padded` holds the line with `half` sentinels on each side, rounded up to whole blocks.
void max_line(const float* in, int n, int half, float* out, std::vector<float>& padded, std::vector<float>& prefix,
              std::vector<float>& suffix) {
    const int w = 2 * half + 1;
    const int blocks = (n + 2 * half + w - 1) / w;
    const int m = blocks * w;
    padded.assign(static_cast<std::size_t>(m), kLowest);
    std::copy(in, in + n, padded.begin() + half);
    prefix.resize(static_cast<std::size_t>(m));
    suffix.resize(static_cast<std::size_t>(m));
    for (int start = 0; start < m; start += w) {
        prefix[start] = padded[start];
        for (int k = start + 1; k < start + w; ++k) prefix[k] = std::max(prefix[k - 1], padded[k]);
        suffix[start + w - 1] = padded[start + w - 1];
        for (int k = start + w - 2; k >= start; --k) suffix[k] = std::max(suffix[k + 1], padded[k]);
    }
    // Window of output i covers padded [i, i + w - 1]: the suffix of its first block, the prefix of the next.
    for (int i = 0; i < n; ++i) out[i] = std::max(suffix[i], prefix[i + w - 1]);
}

// Same along columns, processing whole rows so that every access is contiguous.
void max_columns(const LayerMatrix& in, int half, LayerMatrix& out) {
    const int rows = static_cast<int>(in.rows());
    const int cols = static_cast<int>(in.cols());
    const int w = 2 * half + 1;
    const int blocks = (rows + 2 * half + w - 1) / w;
    const int m = blocks * w;
    auto source_row = [&](int k) -> const float* {  // padded row k, nullptr for a sentinel row
        const int r = k - half;
        return (r >= 0 && r < rows) ? in.data() + static_cast<std::size_t>(r) * cols : nullptr;
    };
    LayerMatrix prefix(m, cols);
    LayerMatrix suffix(m, cols);
    for (int start = 0; start < m; start += w) {
        for (int k = start; k < start + w; ++k) {
            const float* src = source_row(k);
            float* dst = prefix.data() + static_cast<std::size_t>(k) * cols;
            for (int c = 0; c < cols; ++c) dst[c] = src ? src[c] : kLowest;
            if (k == start) continue;
            const float* before = dst - cols;
            for (int c = 0; c < cols; ++c) dst[c] = std::max(before[c], dst[c]);
        }
        for (int k = start + w - 1; k >= start; --k) {
            const float* src = source_row(k);
            float* dst = suffix.data() + static_cast<std::size_t>(k) * cols;
            for (int c = 0; c < cols; ++c) dst[c] = src ? src[c] : kLowest;
            if (k == start + w - 1) continue;
            const float* after = dst + cols;
            for (int c = 0; c < cols; ++c) dst[c] = std::max(after[c], dst[c]);
        }
    }
    out.resize(rows, cols);
    for (int r = 0; r < rows; ++r) {
        const float* s = suffix.data() + static_cast<std::size_t>(r) * cols;
        const float* p = prefix.data() + static_cast<std::size_t>(r + w - 1) * cols;
        float* dst = out.data() + static_cast<std::size_t>(r) * cols;
        for (int c = 0; c < cols; ++c) dst[c] = std::max(s[c], p[c]);
    }
}

void sliding_extremum(const LayerMatrix& in, int half, LayerMatrix& out, float sign) {
    if (half < 0) throw std::invalid_argument("sliding window half-width must be >= 0, got " + std::to_string(half));
    const int rows = static_cast<int>(in.rows());
    const int cols = static_cast<int>(in.cols());
    LayerMatrix along_rows(rows, cols);
    std::vector<float> line(static_cast<std::size_t>(cols));
    std::vector<float> padded, prefix, suffix;
    for (int r = 0; r < rows; ++r) {
        const float* src = in.data() + static_cast<std::size_t>(r) * cols;
        for (int c = 0; c < cols; ++c) line[c] = std::isfinite(src[c]) ? sign * src[c] : kLowest;
        max_line(line.data(), cols, half, along_rows.data() + static_cast<std::size_t>(r) * cols, padded, prefix,
                 suffix);
    }
    max_columns(along_rows, half, out);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (Eigen::Index i = 0; i < out.size(); ++i) {
        float& v = out.data()[i];
        v = v == kLowest ? nan : sign * v;
    }
}

}  // namespace

void sliding_max(const LayerMatrix& in, int half, LayerMatrix& out) { sliding_extremum(in, half, out, 1.0f); }

void sliding_min(const LayerMatrix& in, int half, LayerMatrix& out) { sliding_extremum(in, half, out, -1.0f); }

}  // namespace hybridtrav
