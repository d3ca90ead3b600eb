#pragma once
// First pass of a measurement update: reduce one scan to one surface per cell.
//
// Each accepted point gets a height variance (sensor noise model + first-order propagation of the
// sensor's roll/pitch uncertainty) and is reduced into a per-cell scratch record. Within one scan
// the highest surface wins: a point that lies inside the Mahalanobis gate of the cell's scan
// surface is fused with it (inverse-variance), one clearly above replaces it, one clearly below is
// ignored. The map itself is not touched here; the second pass fuses the scan surfaces into it.
//
// Rotation term: a small rotation d of the sensor (map-frame axes) moves a point at v = R p from
// the sensor by d x v, whose height part is d_x v_y - d_y v_x; its variance is
//   S_xx v_y^2 - 2 S_xy v_x v_y + S_yy v_x^2   (S = roll/pitch block of the pose covariance).
// Yaw does not change heights. Translation uncertainty enters through the motion update instead.
//
// Centre height: besides the surface, each cell keeps the height of the point nearest to its
// centre. The surface is a mean over the whole cell (and the highest of several surfaces); across
// a step's edge it mixes both levels and is the height of neither. The truth judges a step between
// the heights *at* the cell centres (docs/lethal.md, rule 2), which the nearest point estimates
// with the least of the mix: a step's face lies between two centres, and the densely hit face
// pulls a whole-cell mean (or even a mean over a disc around the centre) towards the other level.
//
// Slope term: a cell's height is that of its centre, and a point lands off-centre and off its true
// position; on terrain of slope g that adds g^2 x (horizontal variance). The slope is not known
// when the point arrives, so a prior (fusion.slope_prior, per axis) stands in for it.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hybridtrav/point_preprocessing.hpp"
#include "hybridtrav/sensor_noise.hpp"

namespace hybridtrav {

/// Scratch record of one cell for the current scan (20 bytes, one cache line access per point).
struct ScanCell {
    std::uint32_t stamp = 0;  ///< scan id that wrote z/var; other ids mean "empty in this scan"
    float z = 0.0f;           ///< height of the highest surface seen in this scan
    float var = 0.0f;         ///< its variance
    float centre_z = 0.0f;   ///< height of the scan's point nearest to the cell centre (see below)
    float centre_d2 = 0.0f;  ///< its squared horizontal distance from the centre, in cells^2
};

/// Constants of one scan, prepared once (float for the hot loop).
struct ScanFrame {
    Eigen::Matrix3f rotation;    ///< R_map_sensor
    Eigen::Vector3f offset;      ///< sensor origin relative to the corner of logical cell (0, 0); z absolute
    float inverse_resolution = 1.0f;
    int rows = 0, cols = 0;
    const std::uint32_t* row_offset = nullptr;  ///< buffer offset of logical row r: ((r + start_row) % rows) * cols
    const std::uint32_t* col_index = nullptr;   ///< buffer column of logical col c: (c + start_col) % cols
    float rot_yy = 0.0f, rot_xy = 0.0f, rot_xx = 0.0f;  ///< rotation term: rot_yy vy^2 + rot_xy vx vy + rot_xx vx^2
    float min_variance = 0.0f;
    float slope2 = 0.0f;                ///< squared terrain slope prior (fusion.slope_prior)
    float cell_offset_variance = 0.0f;  ///< r^2 / 6: horizontal variance of a point's offset from its cell centre
    float gate2 = 6.25f;  ///< squared Mahalanobis threshold
    PointFilter filter;
    SensorNoiseType noise_type = SensorNoiseType::laser;
    NoiseCoefficients noise;
    std::uint32_t stamp = 1;
    int ray_stride = 0;  ///< 0: collect no rays
};

/// What the first pass found.
struct ScanAccumulation {
    std::size_t nonfinite = 0, range_rejected = 0, height_rejected = 0, outside_map = 0, accepted = 0;
    std::vector<std::uint32_t> touched;    ///< buffer offsets of cells with a scan surface (each once)
    std::vector<Eigen::Vector3f> ray_ends;  ///< every ray_stride-th accepted point: (x, y) in cells from the corner, z in m

    void clear();
};

/// Reduce `n` points (row-major xyz, sensor frame) into `cells` (one per buffer cell of the map).
void accumulate_scan(const float* xyz, std::size_t n, const ScanFrame& frame, ScanCell* cells, ScanAccumulation& out);

}  // namespace hybridtrav
