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

// Maximum over [i - half, i + half] of a line whose n values sit in padded[half .. half + n) with
// sentinels (-inf) around them, padded to whole blocks of w = 2 half + 1.
void max_line(const float* padded, int n, int half, float* out, float* prefix, float* suffix) {
    const int w = 2 * half + 1;
    if (half == 1) {  // a 3-wide window: two comparisons beat the block scheme's three
        for (int i = 0; i < n; ++i) out[i] = std::max(std::max(padded[i], padded[i + 1]), padded[i + 2]);
        return;
    }
    const int m = ((n + 2 * half + w - 1) / w) * w;
    for (int start = 0; start < m; start += w) {
        prefix[start] = padded[start];
        for (int k = start + 1; k < start + w; ++k) prefix[k] = std::max(prefix[k - 1], padded[k]);
        suffix[start + w - 1] = padded[start + w - 1];
        for (int k = start + w - 2; k >= start; --k) suffix[k] = std::max(suffix[k + 1], padded[k]);
    }
    // Window of output i covers padded [i, i + w - 1]: the suffix of its first block, the prefix of the next.
    for (int i = 0; i < n; ++i) out[i] = std::max(suffix[i], prefix[i + w - 1]);
}

// The same along columns, on whole rows at a time so that every access is contiguous.
void max_columns(const LayerMatrix& in, int half, LayerMatrix& out) {
    const int rows = static_cast<int>(in.rows());
    const int cols = static_cast<int>(in.cols());
    out.resize(rows, cols);
    auto row_of = [&](const LayerMatrix& m, int r) { return m.data() + static_cast<std::size_t>(r) * cols; };
    if (half == 0) {
        out = in;
        return;
    }
    if (half == 1) {
        for (int r = 0; r < rows; ++r) {
            const float* here = row_of(in, r);
            const float* above = r > 0 ? row_of(in, r - 1) : here;  // a repeated row changes no maximum
            const float* below = r + 1 < rows ? row_of(in, r + 1) : here;
            float* dst = out.data() + static_cast<std::size_t>(r) * cols;
            for (int c = 0; c < cols; ++c) dst[c] = std::max(std::max(above[c], here[c]), below[c]);
        }
        return;
    }
    const int w = 2 * half + 1;
    const int m = ((rows + 2 * half + w - 1) / w) * w;
    LayerMatrix prefix(m, cols);
    LayerMatrix suffix(m, cols);
    auto fill_row = [&](LayerMatrix& dst, int k) {  // padded row k: a copy of row k - half, or -inf
        float* d = dst.data() + static_cast<std::size_t>(k) * cols;
        const int r = k - half;
        if (r >= 0 && r < rows) std::copy(row_of(in, r), row_of(in, r) + cols, d);
        else std::fill(d, d + cols, kLowest);
        return d;
    };
    for (int start = 0; start < m; start += w) {
        for (int k = start; k < start + w; ++k) {
            float* d = fill_row(prefix, k);
            if (k == start) continue;
            const float* before = d - cols;
            for (int c = 0; c < cols; ++c) d[c] = std::max(before[c], d[c]);
        }
        for (int k = start + w - 1; k >= start; --k) {
            float* d = fill_row(suffix, k);
            if (k == start + w - 1) continue;
            const float* after = d + cols;
            for (int c = 0; c < cols; ++c) d[c] = std::max(after[c], d[c]);
        }
    }
    for (int r = 0; r < rows; ++r) {
        const float* s = row_of(suffix, r);
        const float* p = row_of(prefix, r + w - 1);
        float* dst = out.data() + static_cast<std::size_t>(r) * cols;
        for (int c = 0; c < cols; ++c) dst[c] = std::max(s[c], p[c]);
    }
}

// Row pass of the sliding maximum of sign * in (non-finite values become -inf).
void max_rows(const LayerMatrix& in, int half, float sign, LayerMatrix& out) {
    const int rows = static_cast<int>(in.rows());
    const int cols = static_cast<int>(in.cols());
    const int w = 2 * half + 1;
    const int m = ((cols + 2 * half + w - 1) / w) * w;
    out.resize(rows, cols);
    std::vector<float> padded(static_cast<std::size_t>(m), kLowest), prefix(padded.size()), suffix(padded.size());
    for (int r = 0; r < rows; ++r) {
        const float* src = in.data() + static_cast<std::size_t>(r) * cols;
        float* line = padded.data() + half;  // the sentinels around it stay -inf
        for (int c = 0; c < cols; ++c) line[c] = std::isfinite(src[c]) ? sign * src[c] : kLowest;
        max_line(padded.data(), cols, half, out.data() + static_cast<std::size_t>(r) * cols, prefix.data(),
                 suffix.data());
    }
}

void check_half(int half) {
    if (half < 0) throw std::invalid_argument("sliding window half-width must be >= 0, got " + std::to_string(half));
}

void sliding_extremum(const LayerMatrix& in, int half, LayerMatrix& out, float sign) {
    check_half(half);
    LayerMatrix along_rows;
    max_rows(in, half, sign, along_rows);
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

void sliding_range(const LayerMatrix& in, int half, LayerMatrix& out) {
    check_half(half);
    LayerMatrix high_rows, low_rows, high, low;
    max_rows(in, half, 1.0f, high_rows);
    max_rows(in, half, -1.0f, low_rows);  // max of -z = -(min of z)
    max_columns(high_rows, half, high);
    max_columns(low_rows, half, low);
    out.resize(in.rows(), in.cols());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (Eigen::Index i = 0; i < out.size(); ++i) {
        const float h = high.data()[i];
        out.data()[i] = h == kLowest ? nan : h + low.data()[i];
    }
}

}  // namespace hybridtrav
