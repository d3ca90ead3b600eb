#pragma once
// Is a robot pose safe on a cost layer? Lethal if any known cell under the footprint is lethal,
// otherwise the mean and maximum cost of the cells under it.
//
// Unknown cells (NaN cost) follow `UnknownPolicy`:
//   lethal      one unknown cell makes the pose lethal (the conservative choice);
//   ignore      unknown cells are left out of the mean and the max;
//   fixed_cost  unknown cells count with `unknown_cost`;
// and with every policy the pose is lethal when more than `max_unknown_fraction` of its cells are
// unknown. Cells beyond the map edge count as unknown (the map knows nothing there), so a pose
// entirely outside the map has an unknown fraction of 1.

#include <Eigen/Core>
#include <string>

#include "hybridtrav/footprint.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

enum class UnknownPolicy { lethal, ignore, fixed_cost };

/// "lethal", "ignore" or "fixed_cost"; throws std::invalid_argument otherwise.
UnknownPolicy unknown_policy_from_name(const std::string& name);

/// A footprint in the body frame (x forward, y left), centred on the pose.
struct Footprint {
    enum class Shape { rectangle, circle, polygon };
    Shape shape = Shape::rectangle;
    double length = 1.0;  ///< rectangle, along body x
    double width = 1.0;   ///< rectangle, along body y
    double radius = 0.5;  ///< circle
    Polygon vertices;     ///< polygon, body frame

    static Footprint rectangle(double length, double width);
    static Footprint circle(double radius);
    static Footprint polygon(const Polygon& vertices);
    /// Throws std::invalid_argument for non-positive sizes or fewer than 3 finite vertices.
    void validate() const;
};

struct FootprintCheckConfig {
    UnknownPolicy unknown_policy = UnknownPolicy::ignore;
    double unknown_cost = 0.5;           ///< fixed_cost policy, in [0, 1]
    double max_unknown_fraction = 0.5;   ///< in [0, 1]
    double lethal_cost = 1.0;            ///< a cell with cost >= this is lethal, in (0, 1]
    void validate() const;
};

struct FootprintCheckResult {
    bool lethal = false;
    double mean_cost = 0;   ///< over the counted cells; NaN when none was counted
    double max_cost = 0;    ///< NaN when none was counted
    int cells = 0;          ///< cells under the footprint, those beyond the map edge included
    int unknown_cells = 0;  ///< of them, unknown or beyond the edge
    double unknown_fraction = 0;
    std::string reason;     ///< why the pose is lethal, empty otherwise
};

/// Check the pose (x, y, yaw) of `footprint` on `cost_layer` of `map`. Throws std::invalid_argument
/// for a missing layer, a non-finite pose or an invalid footprint/config.
FootprintCheckResult check_footprint(const GridMap& map, const std::string& cost_layer, const Eigen::Vector3d& pose,
                                     const Footprint& footprint, const FootprintCheckConfig& config);

}  // namespace hybridtrav
