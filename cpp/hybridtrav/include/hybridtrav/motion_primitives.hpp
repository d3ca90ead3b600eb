#pragma once
// Motion primitives of the state lattice: short feasible motions between lattice states.
//
// A lattice state is a cell centre and one of `yaw_bins` headings. So that every primitive starts
// and ends exactly on a state, the headings are the directions of small integer cell vectors
// (1, 0), (2, 1), (1, 1), ... chosen per octant as close as possible to uniform spacing (for 16
// bins: 0, 26.6, 45, 63.4, 90 deg, ...), as in SBPL-style lattices. Per start heading:
//   straight  k times the heading's cell vector, k chosen so the length is close to step_length;
//   turn      to a neighbouring heading: a straight piece, a circular arc at the minimum turning
//             radius, and a straight piece, the two straight lengths solved so that the end lies
//             exactly on a cell centre (the shortest such primitive at least step_length long);
//             the curvature never exceeds 1 / min_turning_radius;
//   reverse   the forward primitives driven backwards (positions negated), if allowed;
//   rotate    in place to the two neighbouring headings (skid-steer), if allowed.
// Each primitive carries its poses sampled at most one cell apart (rotations: the footprint's far
// corner moves at most one cell between samples), relative to the start cell centre; the footprint
// is checked at each of them.

#include <Eigen/Core>
#include <vector>

#include "hybridtrav/lattice_planner_settings.hpp"

namespace hybridtrav {

struct MotionPrimitive {
    enum class Kind { forward, reverse, rotate };
    Kind kind = Kind::forward;
    int start_heading = 0;
    int end_heading = 0;
    int end_dcol = 0;         ///< end cell minus start cell, along x
    int end_drow = 0;         ///< along y
    double length = 0;        ///< m travelled (0 for a rotation)
    double base_cost = 0;     ///< cost on zero-cost terrain: length (x reverse_penalty) or rotation cost
    /// Poses (x, y, yaw) after the start, relative to the start cell centre (yaw absolute), equally
    /// spaced along the primitive; the last one is the end state exactly.
    std::vector<Eigen::Vector3d> samples;
};

class MotionPrimitiveSet {
public:
    /// Primitives for a map of `resolution` m per cell. Throws std::invalid_argument for invalid
    /// settings or a non-positive resolution.
    MotionPrimitiveSet(const LatticePlannerSettings& settings, double resolution);

    int headings() const { return static_cast<int>(yaws_.size()); }
    double yaw(int heading) const { return yaws_[static_cast<std::size_t>(heading)]; }
    /// The heading whose yaw is nearest to `yaw` (any finite angle).
    int nearest_heading(double yaw) const;
    const std::vector<MotionPrimitive>& from(int heading) const { return by_heading_[static_cast<std::size_t>(heading)]; }
    double resolution() const { return resolution_; }

private:
    double resolution_;
    std::vector<double> yaws_;
    std::vector<Eigen::Vector2i> directions_;  ///< (dcol, drow) per heading
    std::vector<std::vector<MotionPrimitive>> by_heading_;
};

/// Angle wrapped to (-pi, pi].
double wrap_angle(double angle);

}  // namespace hybridtrav
