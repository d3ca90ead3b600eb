#pragma once
// Step height: the height difference under a cell's wheel window, with
// traversability_estimation's support count against a few isolated high cells.
//
// 1. First window (half-width h1): dh = max - min of the valid elevations around each cell: what a
//    wheel on the cell has to climb (docs/lethal.md, rule 2).
// 2. Second window (half-width h2): N = number of cells whose dh exceeds the count height tau.
//    traversability_estimation reports min(dmax, N / n_crit * dmax) with dmax the largest dh in the
//    second window; we keep the count but report the cell's *own* dh: taking dmax spread every step
//    h2 cells out onto the flat ground beside it, which the definition does not call a step (the
//    robot's body is kept off the edge by the planner's footprint, not by a wider band). And we keep
//    the value below tau as measured and only down-weight above it:
//    step = max(min(dh, tau), dh * min(1, N / n_crit)), continuous everywhere.
//
// A cell with unknown elevation has an unknown step; otherwise the windows use whatever valid
// cells they hold (the centre at least), clipped at the map edge. Both windows cost O(1) per cell
// (van Herk / Gil-Werman range, a summed-area count).

#include <algorithm>

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

// The wheel window's step with centre heights, one cell at a time: the rule of the overload below
// taking centre_height, shared with the risk layers' lethal definition (geometric_uncertainty.hpp),
// so that eq. 5's step and the risk's are the same step. (x - x == 0 is x's finiteness: it vectorises.)

/// The height a cell stands for in the centre heights' range: its centre height where both that and
/// its elevation are finite, else its elevation (so an unknown elevation stays unknown).
inline float centre_step_height(float elevation, float centre_height) {
    const bool both = (elevation - elevation == 0.0f) & (centre_height - centre_height == 0.0f);
    return both ? centre_height : elevation;
}

/// The first-window step dh of a cell from its window's range of elevations and of centre heights
/// (centre_step_height): the larger of the two.
inline float wheel_window_step(float elevation_range, float centre_range) {
    return std::max(elevation_range, centre_range);
}

struct StepWindows {
    int first_half = 1;          ///< h1, cells
    int second_half = 3;         ///< h2, cells
    double count_height = 0.2;   ///< tau, metres
    int critical_cells = 12;     ///< n_crit
};

/// Step height (metres) of every cell of `elevation` (see the header comment) into `step`.
/// Throws std::invalid_argument for negative half-widths, tau <= 0 or n_crit < 1.
void compute_step_height(const LayerMatrix& elevation, const StepWindows& windows, LayerMatrix& step);

/// As above, with the height at each cell's centre (the elevation mapper's centre_height: its
/// point nearest to the centre): dh is the larger of the first-window ranges of the elevations
/// and of the centre heights (NaN centre heights fall back to the elevation). The truth measures a
/// step between the heights at the window's cell centres (docs/lethal.md, rule 2); across a step's
/// edge a cell's elevation is a mean over both levels, which the multi-world evaluation found
/// reading 0.21-0.27 m edges as 0.07-0.19 m. Taking the larger keeps every step the elevations
/// show (an obstacle's top, which the centre point may miss). The layers must have the same shape
/// (std::invalid_argument otherwise).
void compute_step_height(const LayerMatrix& elevation, const LayerMatrix& centre_height, const StepWindows& windows,
                         LayerMatrix& step);

}  // namespace hybridtrav
