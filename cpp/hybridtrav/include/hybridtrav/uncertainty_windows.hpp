#pragma once
// The sliding windows of the geometric uncertainty (geometric_uncertainty.hpp), computed in one
// streaming sweep over the rows with a few rows of scratch instead of whole-map temporaries.
//
// Per cell it gives exactly (bit for bit) what these sliding_extrema.hpp calls give:
//   var_max    = sliding_max(variance, fit_half)
//   step_upper = sliding_max(sliding_max(upper, first_half) - sliding_min(lower, first_half), second_half)
//   step_raw   = sliding_max(sliding_range(elevation, first_half), second_half)
//   wheel_upper = sliding_max(upper, first_half) - sliding_min(lower, first_half)
//   wheel_range = sliding_range(elevation, first_half)
//   wheel_step  = wheel_range, or with centre heights c (the mapper's centre_height) per cell
//                 wheel_window_step(wheel_range, sliding_range(centre_step_height(elevation, c), first_half))
// (the last three are the first window alone: the step of docs/lethal.md's wheel window; wheel_step
// is the one the cost layer's step takes, step_height.hpp, with the same per-cell rule)
// With `second_on_demand` the sweep skips the second window (step_upper and step_raw are then null)
// and `second_window_at` gives the same two values for the cells a caller asks for: the lethal
// definition's mode reads the filter's step only where it may decide (geometric_uncertainty.cpp), a
// few cells, and the second window was a third of the sweep.
// (NaN where a window holds no finite value; windows clipped at the grid edge). Why a separate
// sweep: the six separate passes wrote five 160,000-cell temporaries per call for a 400 x 400 map
// (memory traffic, and fresh pages for the allocator to fault in on every frame); here every input
// row is read once and the partial results live in ring buffers of a few rows (tens of kB). Each
// window is the plain maximum over its 2h + 1 values per axis (O(h) per cell, vectorised): the
// windows of the geometric filters are a few cells wide (h = 1, 2, 3 at 0.1 m), where this beats
// the O(1) van Herk scheme of sliding_extrema.cpp. max is exact, so the order of the comparisons
// changes nothing (only the sign of a zero maximum could differ, which no caller can see: it is
// squared or compared with 0).

#include <functional>

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

struct UncertaintyWindowHalves {
    int fit = 1;     ///< half-width of the plane fit window (variance maximum)
    int first = 1;   ///< the step's max - min window
    int second = 1;  ///< the step's correction window
    bool second_on_demand = false;  ///< skip the second window; second_window_at gives it per cell
};

/// One output row of the sweep: pointers to `cols` values each, valid during the call only.
struct UncertaintyWindowRow {
    int row = 0;
    const float* var_max = nullptr;
    const float* step_upper = nullptr;
    const float* step_raw = nullptr;
    const float* wheel_upper = nullptr;
    const float* wheel_range = nullptr;
    const float* wheel_step = nullptr;
    // With second_on_demand, for second_window_at: the first window's two step fields (-inf where
    // unknown) of the rows [row - second, row + second] clipped to the grid, `window_rows` of them.
    const float* const* first_upper_rows = nullptr;
    const float* const* first_range_rows = nullptr;
    int window_rows = 0;
    int second = 0;
    int cols = 0;
};

/// step_upper and step_raw of column c of a row emitted with second_on_demand, the same values as
/// the sweep without it gives (NaN where unknown).
void second_window_at(const UncertaintyWindowRow& row, int c, float& step_upper, float& step_raw);

/// Runs the sweep over matrices of equal size (storage order, as sliding_extrema.hpp) and calls
/// `emit` once per row, in order 0, 1, ... `centre_height` (optional) gives wheel_step its centre
/// heights. Throws std::invalid_argument for a half-width < 0 or matrices of different sizes.
void sweep_uncertainty_windows(const LayerMatrix& variance, const LayerMatrix& lower, const LayerMatrix& upper,
                               const LayerMatrix& elevation, const UncertaintyWindowHalves& halves,
                               const std::function<void(const UncertaintyWindowRow&)>& emit,
                               const LayerMatrix* centre_height = nullptr);

}  // namespace hybridtrav
