#pragma once
// Geometric traversability cost t_g from slope, roughness and step height (seed paper, eq. 4):
//
//   t_g = w1 s / s_crit + w2 r / r_crit + w3 h / h_crit,   w1 + w2 + w3 = 1,
//   t_g = 1 (lethal) as soon as one property exceeds its robot-specific critical value.
//
// Slope and roughness come from plane fits (plane_fit.hpp), step height from step_height.hpp.
// Every stage costs O(1) per cell whatever the radii. Unknown cells: a cell whose slope, roughness
// or step is unknown gets an unknown cost (NaN), unless a known property already exceeds its
// critical value, which makes the cell lethal whatever the others are.
// A step is not a slope (docs/lethal.md, rule 3): where the plane-fit window holds a lethal step
// cell and the cell's own 3 x 3 range is below 2 res tan(s_crit) (its ground is not steeper than
// the limit), s and r enter t_g capped at their limits (costly, not lethal); the layers keep the
// measured values.

#include <string>

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

/// Robot-specific parameters of the geometric cost. All lengths in metres, angles in radians.
struct GeometricConfig {
    double critical_slope = 0.5236;      ///< s_crit, radians (30 deg), in (0, pi/2)
    double critical_roughness = 0.05;    ///< r_crit, metres
    double critical_step = 0.2;          ///< h_crit, metres
    double weight_slope = 0.4;           ///< w1
    double weight_roughness = 0.3;       ///< w2
    double weight_step = 0.3;            ///< w3; w1 + w2 + w3 = 1 within 1e-6
    double plane_fit_radius = 0.3;       ///< radius of the slope/roughness plane fit
    double step_first_radius = 0.1;      ///< radius of the max - min window
    double step_second_radius = 0.4;     ///< radius of the correction window
    int step_critical_cells = 12;        ///< n_crit of the correction
    double step_count_ratio = 1.0;       ///< tau = ratio * h_crit, in (0, 1]
    double min_valid_fraction = 0.5;     ///< of the plane-fit window, in (0, 1]

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

/// t_g of one cell (see the header comment); NaN inputs follow the unknown-cell rule.
float geometric_cost(float slope, float roughness, float step, const GeometricConfig& config);

/// Names of the layers written by `compute_geometric_traversability`.
struct GeometricLayers {
    std::string elevation = "elevation";
    /// Read when the map has it (the elevation mapper writes it): the height at each cell's centre,
    /// for the step's wheel window (step_height.hpp); without it the step is measured between
    /// the cells' elevations only.
    std::string centre_height = "centre_height";
    std::string slope = "slope";
    std::string roughness = "roughness";
    std::string step_height = "step_height";
    std::string cost = "geometric_cost";
};

/// Add (or overwrite) the slope, roughness, step-height and cost layers of `map` from its
/// elevation layer. Throws std::invalid_argument when the elevation layer is missing or the
/// configuration is invalid.
void compute_geometric_traversability(GridMap& map, const GeometricConfig& config,
                                      const GeometricLayers& layers = GeometricLayers{});

}  // namespace hybridtrav
