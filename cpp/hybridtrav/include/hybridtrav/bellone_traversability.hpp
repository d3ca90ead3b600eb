#pragma once
// Bellone's traversability functions (the "Watch your step" chapter), on a GridMap.
//
// Each method gives a fuzzy membership T in [0, 1] (1 = fully traversable) and is turned into a
// cost (0 = free, 1 = lethal, NaN = unknown) at exactly one place, `cost_from_traversability`.
//   binary           eq. 10 with C_free = {|z| <= z_max}:         T = 1 if |z| <= z_max else 0
//   elevation        eq. 12:                                      T = 1 - |z / z_max|, clipped to [0, 1]
//   roughness_index  eqs. 13-14, B = population std of the elevations under the robot footprint
//                    (axis-aligned length x width rectangle centred on the cell): T = 1 - B / B_max
//   upd              eq. 17 on the UPD layers (upd.hpp); see `upd_traversability` for T = zeta
// z is the cell elevation minus `reference_height` (e.g. the height of the ground under the robot).

#include <string>
#include <vector>

#include "hybridtrav/footprint.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

enum class BelloneMethod { binary, elevation, roughness_index, upd };

/// "binary", "elevation", "roughness_index" or "upd"; throws std::invalid_argument otherwise.
BelloneMethod bellone_method_from_name(const std::string& name);
std::string bellone_method_name(BelloneMethod method);

struct BelloneConfig {
    double z_max = 0.3;             ///< metres, binary and elevation methods
    double reference_height = 0.0;  ///< metres, z = elevation - reference_height
    double b_max = 0.05;            ///< metres, roughness index at which T reaches 0
    double footprint_length = 1.0;  ///< metres along x, roughness index footprint
    double footprint_width = 1.0;   ///< metres along y
    double min_valid_fraction = 0.5;  ///< of the footprint's cells, roughness index
    double zeta_min = 0.0;          ///< UPD: zeta at which T reaches 0, in [0, 1)
    double theta_max = 0.5236;      ///< UPD: surface inclination (radians) above which T = 0

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

/// THE conversion from a traversability score (1 = traversable) to a cost (1 = lethal): 1 - T,
/// clipped to [0, 1]; NaN (unknown) stays NaN.
float cost_from_traversability(float traversability);

/// Eq. 10: 1 when |z| <= z_max, else 0; NaN for unknown z.
float binary_traversability(float z, double z_max);
/// Eq. 12: 1 - |z / z_max|, clipped to [0, 1].
float elevation_traversability(float z, double z_max);
/// Eq. 14: 1 - B / B_max, clipped to [0, 1].
float roughness_index_traversability(float roughness_index, double b_max);
/// UPD membership. Eq. 17 reads T = 1 - zeta, but zeta = |sum of unit normals| / k is 1 on a
/// perfectly even surface (all normals parallel) and falls as the normals scatter: it is an
/// *inverse* unevenness index, so 1 - zeta would call a flat floor untraversable. We use the
/// reading consistent with the chapter's own description and its Fig. 7-8 results (even ramp =
/// traversable): T = (zeta - zeta_min) / (1 - zeta_min) clipped to [0, 1] (T = zeta for zeta_min = 0),
/// and T = 0 where the mean surface inclination theta exceeds theta_max.
float upd_traversability(float zeta, float theta, double zeta_min, double theta_max);

/// Eq. 13 for one footprint: population std of the valid elevations of `cells`; NaN when none is valid.
double roughness_index(const GridMap& map, const std::string& elevation_layer, const std::vector<CellIndex>& cells);

/// Eq. 13 at every cell with the axis-aligned length x width footprint centred on it (O(1) per
/// cell, summed-area tables); NaN where the cell is unknown or fewer than `min_valid_fraction` of
/// the footprint's cells (cells beyond the map edge count as unknown) are valid.
void roughness_index_layer(const LayerMatrix& elevation, double resolution, double length, double width,
                           double min_valid_fraction, LayerMatrix& out);

/// Write `<method>_cost` (and `roughness_index` in metres for that method) from `elevation`, or
/// `upd_cost` from the `upd_zeta` and `upd_theta` layers. Throws std::invalid_argument when an
/// input layer is missing or the configuration is invalid.
void compute_bellone_cost(GridMap& map, BelloneMethod method, const BelloneConfig& config,
                          const std::string& elevation_layer = "elevation");

}  // namespace hybridtrav
