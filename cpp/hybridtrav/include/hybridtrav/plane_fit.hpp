#pragma once
// Least-squares planes z = a x + b y + c fitted to the cell centres in a window around every cell,
// in O(1) per cell whatever the window.
//
// The fit needs ten window sums (of 1, x, y, z, xx, xy, yy, xz, yz, zz over the valid cells). They
// are box sums, computed like a summed-area table but one row band at a time: running sums down
// each column (the row entering the window is added, the row leaving it removed), then a prefix
// sum along the row, whose differences give every window. All in double, with x, y in whole cells
// relative to the map centre (exact integers) and z relative to the mean valid elevation; the fit
// uses central moments, which do not depend on where x, y start. Slope is the angle between the
// fitted plane's normal and +z; roughness is the standard deviation of the perpendicular distances
// of the cell centres to the plane (residual sum of squares over n - 3 degrees of freedom).
//
// The window is a square (box sums give squares): for a fit "radius" r it is the odd square whose
// area is closest to the disc's, pi r^2 (see `window_half_width`). A cell gets a fit when its own
// elevation is valid, at least `min_valid_fraction` of the full (2h+1)^2 window is valid (cells
// beyond the map edge count as unknown), at least 3 cells are valid and they are not collinear;
// otherwise slope and roughness are NaN.

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

/// Running sums of a plane fit. x, y in cells, z in metres.
struct PlaneMoments {
    double n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, yy = 0, xz = 0, yz = 0, zz = 0;

    PlaneMoments& operator+=(const PlaneMoments& o);
    PlaneMoments operator+(const PlaneMoments& o) const { return PlaneMoments(*this) += o; }
    PlaneMoments operator-(const PlaneMoments& o) const;
    /// The moments of one point.
    static PlaneMoments of_point(double x, double y, double z);
};

/// Result of one fit; `valid` is false for fewer than 3 points or collinear points.
struct PlaneFit {
    bool valid = false;
    double gradient_x = 0;  ///< dz/dx, metres per metre
    double gradient_y = 0;  ///< dz/dy
    double slope = 0;       ///< radians, angle of the normal from +z
    double roughness = 0;   ///< metres, std of perpendicular residuals (n - 3 dof; 0 for n = 3)
};

/// Fit z = a x + b y + c to the points summed in `m` (x, y in cells of `cell_size` metres).
PlaneFit fit_plane(const PlaneMoments& m, double cell_size);

/// Half-width h (cells) of the odd square (2h+1 cells a side) closest in area to a disc of
/// `radius` metres, at least 1. Throws std::invalid_argument for a non-positive radius or cell size.
int window_half_width(double radius, double cell_size);

/// Minimum number of valid cells for a fit in a window of half-width `half`.
int min_valid_cells(int half, double min_valid_fraction);

/// Fit a plane in the (2 half + 1)^2 window around every cell of `elevation` (see the header
/// comment); writes `slope` (radians) and `roughness` (metres), NaN where no fit is possible.
void fit_local_planes(const LayerMatrix& elevation, double cell_size, int half, double min_valid_fraction,
                      LayerMatrix& slope, LayerMatrix& roughness);

}  // namespace hybridtrav
