#pragma once
// Confidence bounds and fused elevation that account for horizontal uncertainty.
//
// elevation_mapping's fused map asks, per cell, where the cell's true surface could be given its
// 2x2 horizontal covariance: it takes neighbours inside the 95 % ellipse, weights them by Gaussian
// probability mass and reports the weighted 1 %/99 % quantiles of h -/+ 2 sigma. This is an
// equivalent that runs every frame on a 400 x 400 map in a few milliseconds:
//   sigma_h  = sqrt(largest eigenvalue of the horizontal covariance)        (isotropic, conservative)
//   k        = min(max_radius_cells, round(2 sigma_h / resolution))         (neighbourhood radius)
//   neighbours N = known cells j with |j - i| <= k cells (a disc)
//   fused_elevation = sum_j w_j h_j / sum_j w_j,  w_j = exp(-d_ij^2 / (2 sigma_h^2))
//   lower_bound = min_j (h_j - s sigma_j),   upper_bound = max_j (h_j + s sigma_j),   s = sigma_factor
// i.e. the envelope instead of the 1 %/99 % quantiles (more conservative, no sorting). A lone cell
// (sigma_h small) gets h -/+ s sigma. Unknown cells stay NaN; unknown neighbours are ignored.

#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/mapper_config.hpp"

namespace hybridtrav {

/// A rectangle of cells in logical (row, col) order: rows [row, row + rows), cols [col, col + cols).
struct CellRegion {
    int row = 0;
    int col = 0;
    int rows = 0;
    int cols = 0;
};

/// Layer names written by `compute_confidence_bounds`.
inline constexpr const char* kLowerBound = "lower_bound";
inline constexpr const char* kUpperBound = "upper_bound";
inline constexpr const char* kFusedElevation = "fused_elevation";

/// Write `lower_bound`, `upper_bound` and `fused_elevation` (added when missing) for the cells of
/// `region` (clipped to the map), reading `elevation`, `variance` and `horizontal_variance_x/_y/_xy`.
/// Neighbours outside the region but inside the map are used. The map is normalized first.
void compute_confidence_bounds(GridMap& map, const CellRegion& region, const BoundsConfig& config);

/// Same for the whole map.
void compute_confidence_bounds(GridMap& map, const BoundsConfig& config);

}  // namespace hybridtrav
