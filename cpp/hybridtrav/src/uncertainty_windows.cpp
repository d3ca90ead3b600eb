// The geometric uncertainty's sliding windows in one streaming sweep (see uncertainty_windows.hpp).
//
// Stage A reads input row q once and takes the row-wise maxima of its five fields (upper, -lower,
// elevation, -elevation over the first window; variance over the fit window). Stage B combines the
// first window's rows into the two step fields (max upper - min lower, max z - min z) of row t and
// takes their row-wise maxima over the second window (it keeps the first window's rows as they are
// too: the wheel-window step of the lethal definition). The output of row s is the column maximum of
// stage B's rows t in [s - second, s + second] and of stage A's variance rows. Unknown values are
// -inf inside the sweep (ignored by max) and NaN at the output, as in sliding_extrema.cpp. With centre
// heights stage A takes two more fields (their max and -min), stage B their first-window range, and
// the output the step rule's larger range (step_height.hpp).
#include "hybridtrav/uncertainty_windows.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridtrav/step_height.hpp"
#include "vector_clones.hpp"

namespace hybridtrav {
namespace {

constexpr float kLowest = -std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// x - x is 0 exactly for finite x and NaN for inf or NaN: the branch-free isfinite of the sweep.
inline float finite_or_lowest(float x) { return x - x == 0.0f ? x : kLowest; }

// Rows of `cols` floats kept for the last `slots` row indices (row q lives in slot q mod slots).
class RowRing {
public:
    RowRing(int slots, int cols) : slots_(slots), cols_(cols), data_(static_cast<std::size_t>(slots) * cols) {}
    float* row(int q) { return data_.data() + static_cast<std::size_t>(q % slots_) * cols_; }

private:
    int slots_, cols_;
    std::vector<float> data_;
};

// A line with `pad` sentinel (-inf) values on both sides: the row pass reads past the grid edge
// without bounds checks, and the sentinels are never overwritten.
class PaddedLine {
public:
    PaddedLine(int cols, int pad) : pad_(pad), data_(static_cast<std::size_t>(cols + 2 * pad), kLowest) {}
    float* values() { return data_.data() + pad_; }
    // Start of a window of half-width h (<= pad) centred on value 0.
    const float* window_start(int h) const { return data_.data() + (pad_ - h); }

private:
    int pad_;
    std::vector<float> data_;
};

// out[c] = max of start[c .. c + 2H]: the row-wise window maximum (clipped by the sentinels). H is
// a compile-time constant so that the 2H comparisons of one output stay in registers and the loop
// over c vectorises; `row_max` dispatches the common half-widths to it.
template <int H>
void row_max_fixed(const float* start, int cols, float* __restrict out) {
    for (int c = 0; c < cols; ++c) {
        float m = start[c];
        for (int k = 1; k <= 2 * H; ++k) m = std::max(m, start[c + k]);
        out[c] = m;
    }
}

HYBRIDTRAV_VECTOR_CLONES void row_max(const float* start, int cols, int h, float* out) {
    switch (h) {
        case 0: std::copy(start, start + cols, out); return;
        case 1: row_max_fixed<1>(start, cols, out); return;
        case 2: row_max_fixed<2>(start, cols, out); return;
        case 3: row_max_fixed<3>(start, cols, out); return;
        case 4: row_max_fixed<4>(start, cols, out); return;
        default: break;
    }
    std::copy(start, start + cols, out);  // wider windows: one pass per shift
    for (int k = 1; k <= 2 * h; ++k) {
        const float* shifted = start + k;
        for (int c = 0; c < cols; ++c) out[c] = std::max(out[c], shifted[c]);
    }
}

// out[c] = max over N rows; N a compile-time constant for the same reason as row_max_fixed.
template <int N>
void rows_max_fixed(const float* const* rows, int cols, float* __restrict out) {
    for (int c = 0; c < cols; ++c) {
        float m = rows[0][c];
        for (int k = 1; k < N; ++k) m = std::max(m, rows[k][c]);
        out[c] = m;
    }
}

// out[c] = max over the rows [center - h, center + h] (clipped to [0, rows)) of ring rows.
HYBRIDTRAV_VECTOR_CLONES void column_max(RowRing& ring, int center, int h, int rows, int cols, float* out) {
    const int first = std::max(0, center - h), last = std::min(rows - 1, center + h);
    const float* sources[9];
    const int n = last - first + 1;
    if (n <= 9) {
        for (int q = first; q <= last; ++q) sources[q - first] = ring.row(q);
        switch (n) {
            case 1: std::copy(sources[0], sources[0] + cols, out); return;
            case 2: rows_max_fixed<2>(sources, cols, out); return;
            case 3: rows_max_fixed<3>(sources, cols, out); return;
            case 5: rows_max_fixed<5>(sources, cols, out); return;
            case 7: rows_max_fixed<7>(sources, cols, out); return;
            case 9: rows_max_fixed<9>(sources, cols, out); return;
            default: break;
        }
    }
    std::copy(ring.row(first), ring.row(first) + cols, out);  // edge rows and wide windows
    for (int q = first + 1; q <= last; ++q) {
        const float* src = ring.row(q);
        for (int c = 0; c < cols; ++c) out[c] = std::max(out[c], src[c]);
    }
}

HYBRIDTRAV_VECTOR_CLONES void load(const float* src, int cols, float sign, float* dst) {
    for (int c = 0; c < cols; ++c) dst[c] = finite_or_lowest(sign * src[c]);
}

HYBRIDTRAV_VECTOR_CLONES void copy_row(const float* __restrict src, int cols, float* __restrict dst) {
    for (int c = 0; c < cols; ++c) dst[c] = src[c];
}

// `load` with sign 1 into `pos` and -1 into `neg` in one pass (the same values: -x is exact).
HYBRIDTRAV_VECTOR_CLONES void load_both(const float* __restrict src, int cols, float* __restrict pos, float* __restrict neg) {
    for (int c = 0; c < cols; ++c) {
        const float x = src[c];
        pos[c] = finite_or_lowest(x);
        neg[c] = finite_or_lowest(-x);
    }
}

// load_both of the centre heights as the step's rule reads them (step_height.hpp).
HYBRIDTRAV_VECTOR_CLONES void load_centre(const float* __restrict elevation, const float* __restrict centre, int cols,
                                          float* __restrict pos, float* __restrict neg) {
    for (int c = 0; c < cols; ++c) {
        const float x = centre_step_height(elevation[c], centre[c]);
        pos[c] = finite_or_lowest(x);
        neg[c] = finite_or_lowest(-x);
    }
}

// into = wheel_window_step(into, other), unknown (-inf) where both are.
HYBRIDTRAV_VECTOR_CLONES void step_of_ranges(float* __restrict into, const float* __restrict other, int cols) {
    for (int c = 0; c < cols; ++c) into[c] = wheel_window_step(into[c], other[c]);
}

HYBRIDTRAV_VECTOR_CLONES void to_nan_if_unknown(float* values, int cols) {
    for (int c = 0; c < cols; ++c) values[c] = values[c] == kLowest ? kNaN : values[c];
}

}  // namespace

void sweep_uncertainty_windows(const LayerMatrix& variance, const LayerMatrix& lower, const LayerMatrix& upper,
                               const LayerMatrix& elevation, const UncertaintyWindowHalves& halves,
                               const std::function<void(const UncertaintyWindowRow&)>& emit,
                               const LayerMatrix* centre_height) {
    if (halves.fit < 0 || halves.first < 0 || halves.second < 0) {
        throw std::invalid_argument("uncertainty window half-widths must be >= 0");
    }
    const int rows = static_cast<int>(elevation.rows()), cols = static_cast<int>(elevation.cols());
    for (const LayerMatrix* m : {&variance, &lower, &upper, centre_height ? centre_height : &elevation}) {
        if (m->rows() != rows || m->cols() != cols) {
            throw std::invalid_argument("uncertainty windows: all layers must have the same size");
        }
    }
    if (rows == 0 || cols == 0) return;
    const int hf = halves.fit, h1 = halves.first, h2 = halves.second;
    // Stage A rows are read from min(s - hf, s + h2 - h1) up to max(s + h2 + h1, s + hf): this many slots suffice.
    const int slots_a = 2 * (hf + h1 + h2) + 2, slots_b = 2 * h2 + 2;
    RowRing up(slots_a, cols), neg_low(slots_a, cols), z_max(slots_a, cols), z_neg(slots_a, cols), var(slots_a, cols);
    RowRing step_up(slots_b, cols), step_z(slots_b, cols), wheel_up(slots_b, cols), wheel_z(slots_b, cols);
    // the centre heights' first window (only with centre_height: else one unused slot)
    const int slots_c = centre_height ? slots_a : 1;
    RowRing c_max(slots_c, cols), c_neg(slots_c, cols), wheel_c(centre_height ? slots_b : 1, cols);
    PaddedLine line(cols, std::max(hf, h1)), neg_line(cols, h1);
    PaddedLine up_line(cols, h2), z_line(cols, h2);
    std::vector<float> a(static_cast<std::size_t>(cols)), b(a.size()), var_out(a.size()), up_out(a.size()), z_out(a.size()),
        wheel_up_out(a.size()), wheel_z_out(a.size()), wheel_step_out(a.size());
    const auto row_of = [cols](const LayerMatrix& m, int r) { return m.data() + static_cast<std::size_t>(r) * cols; };

    int next_a = 0, next_b = 0;
    const auto stage_a_until = [&](int q_last) {
        for (; next_a <= std::min(q_last, rows - 1); ++next_a) {
            const int q = next_a;
            load(row_of(upper, q), cols, 1.0f, line.values());
            row_max(line.window_start(h1), cols, h1, up.row(q));
            load(row_of(lower, q), cols, -1.0f, line.values());  // max of -lower = -(min of lower)
            row_max(line.window_start(h1), cols, h1, neg_low.row(q));
            load_both(row_of(elevation, q), cols, line.values(), neg_line.values());
            row_max(line.window_start(h1), cols, h1, z_max.row(q));
            row_max(neg_line.window_start(h1), cols, h1, z_neg.row(q));
            if (centre_height) {
                load_centre(row_of(elevation, q), row_of(*centre_height, q), cols, line.values(), neg_line.values());
                row_max(line.window_start(h1), cols, h1, c_max.row(q));
                row_max(neg_line.window_start(h1), cols, h1, c_neg.row(q));
            }
            load(row_of(variance, q), cols, 1.0f, line.values());
            row_max(line.window_start(hf), cols, hf, var.row(q));
        }
    };
    const bool on_demand = halves.second_on_demand;
    const auto stage_b_until = [&](int t_last) {
        for (; next_b <= std::min(t_last, rows - 1); ++next_b) {
            const int t = next_b;
            stage_a_until(t + h1);
            // (on demand the first window's fields go straight to their rings: no second window pass)
            float* up_values = on_demand ? wheel_up.row(t) : up_line.values();
            float* z_values = on_demand ? wheel_z.row(t) : z_line.values();
            column_max(up, t, h1, rows, cols, a.data());
            column_max(neg_low, t, h1, rows, cols, b.data());
            for (int c = 0; c < cols; ++c) up_values[c] = finite_or_lowest(a[c] + b[c]);  // max upper - min lower
            column_max(z_max, t, h1, rows, cols, a.data());
            column_max(z_neg, t, h1, rows, cols, b.data());
            for (int c = 0; c < cols; ++c) z_values[c] = finite_or_lowest(a[c] + b[c]);  // max z - min z
            if (centre_height) {
                column_max(c_max, t, h1, rows, cols, a.data());
                column_max(c_neg, t, h1, rows, cols, b.data());
                float* centre_values = wheel_c.row(t);
                for (int c = 0; c < cols; ++c) centre_values[c] = finite_or_lowest(a[c] + b[c]);
            }
            if (on_demand) continue;
            std::copy(up_values, up_values + cols, wheel_up.row(t));  // the first window alone
            std::copy(z_values, z_values + cols, wheel_z.row(t));
            row_max(up_line.window_start(h2), cols, h2, step_up.row(t));
            row_max(z_line.window_start(h2), cols, h2, step_z.row(t));
        }
    };
    std::vector<const float*> window_up(static_cast<std::size_t>(2 * h2 + 1)), window_z(window_up.size());
    for (int s = 0; s < rows; ++s) {
        stage_b_until(s + h2);
        stage_a_until(s + hf);
        column_max(var, s, hf, rows, cols, var_out.data());
        to_nan_if_unknown(var_out.data(), cols);
        UncertaintyWindowRow out{s, var_out.data(), nullptr, nullptr, wheel_up_out.data(), wheel_z_out.data(),
                                 centre_height ? wheel_step_out.data() : wheel_z_out.data()};
        if (on_demand) {  // the rings hold the rows [s - h2, s + h2] (slots_b = 2 h2 + 2)
            const int first = std::max(0, s - h2), last = std::min(rows - 1, s + h2);
            for (int t = first; t <= last; ++t) {
                window_up[static_cast<std::size_t>(t - first)] = wheel_up.row(t);
                window_z[static_cast<std::size_t>(t - first)] = wheel_z.row(t);
            }
            out.first_upper_rows = window_up.data();
            out.first_range_rows = window_z.data();
            out.window_rows = last - first + 1;
            out.second = h2;
            out.cols = cols;
        } else {
            column_max(step_up, s, h2, rows, cols, up_out.data());
            column_max(step_z, s, h2, rows, cols, z_out.data());
            to_nan_if_unknown(up_out.data(), cols);
            to_nan_if_unknown(z_out.data(), cols);
            out.step_upper = up_out.data();
            out.step_raw = z_out.data();
        }
        // (loops, not std::copy: without the clones GCC 12 inlines the copies and then warns of a
        // negative size it cannot rule out, -Wstringop-overflow, an error under -Werror)
        copy_row(wheel_up.row(s), cols, wheel_up_out.data());
        copy_row(wheel_z.row(s), cols, wheel_z_out.data());
        if (centre_height) {
            copy_row(wheel_z.row(s), cols, wheel_step_out.data());
            step_of_ranges(wheel_step_out.data(), wheel_c.row(s), cols);
            to_nan_if_unknown(wheel_step_out.data(), cols);
        }
        to_nan_if_unknown(wheel_up_out.data(), cols);
        to_nan_if_unknown(wheel_z_out.data(), cols);
        emit(out);
    }
}

void second_window_at(const UncertaintyWindowRow& row, int c, float& step_upper, float& step_raw) {
    // The maxima over the same cells as the sweep's row and column passes (max is exact: the same
    // value, whatever the order), -inf standing for unknown until the end.
    const int first = std::max(0, c - row.second), last = std::min(row.cols - 1, c + row.second);
    float up = kLowest, z = kLowest;
    for (int t = 0; t < row.window_rows; ++t) {
        for (int k = first; k <= last; ++k) {
            up = std::max(up, row.first_upper_rows[t][k]);
            z = std::max(z, row.first_range_rows[t][k]);
        }
    }
    step_upper = up == kLowest ? kNaN : up;
    step_raw = z == kLowest ? kNaN : z;
}

}  // namespace hybridtrav
