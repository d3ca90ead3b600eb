#pragma once
// Step height: the largest height difference a robot meets around a cell, with
// traversability_estimation's second-window correction for a few isolated high cells.
//
// 1. First window (half-width h1): dh = max - min of the valid elevations around each cell.
// 2. Second window (half-width h2): dmax = max of dh, and N = number of cells whose dh exceeds the
//    count height tau. traversability_estimation reports min(dmax, N / n_crit * dmax), so a step
//    seen by fewer than n_crit cells is scaled down. With tau = h_crit that formula also reports 0
//    for every step below h_crit (N = 0), which would make the layer useless as a height in metres
//    and the cost jump at h_crit. We keep the value below tau as measured and only down-weight
//    above it: step = max(min(dmax, tau), dmax * min(1, N / n_crit)) -- identical to
//    traversability_estimation whenever that one reports a step above tau, continuous everywhere.
//
// A cell with unknown elevation has an unknown step; otherwise the windows use whatever valid
// cells they hold (the centre at least), clipped at the map edge. Both windows cost O(1) per cell
// (van Herk / Gil-Werman extrema, a summed-area count).

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

struct StepWindows {
    int first_half = 1;          ///< h1, cells
    int second_half = 3;         ///< h2, cells
    double count_height = 0.2;   ///< tau, metres
    int critical_cells = 12;     ///< n_crit
};

/// Step height (metres) of every cell of `elevation` (see the header comment) into `step`.
/// Throws std::invalid_argument for negative half-widths, tau <= 0 or n_crit < 1.
void compute_step_height(const LayerMatrix& elevation, const StepWindows& windows, LayerMatrix& step);

}  // namespace hybridtrav
