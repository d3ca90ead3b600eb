#pragma once
// The geometric lethal probability under docs/lethal.md's definition of lethal, one map row at a
// time (private to geometric_uncertainty.cpp; LethalEvent::kDefinition).
//
// Lethal is defined once for the whole project: a lethal class, a step over h_crit within the cell's
// wheel window, or a slope over s_crit of the ground under the cell. t_g's filter windows (the step's
// second window, the plane fit) see an obstacle from 3-4 cells away and roughness flags the ground
// around anything tall; on the training worlds that band held most of the calibration error. Here,
// in the same Gaussian model as the filter's exceedances:
//   step:  r1 = max - min of the elevation over the wheel window (NaN where the cell's own elevation
//          is), u1 = max(upper) - min(lower) over the same window, sd = max(u1 - r1, 0) / (s sqrt 2)
//          (sqrt(2 v) of the cell's own variance where no bound is known); P_h = g P(r1 > h_crit):
//          the map's surface includes what stands on the ground, and only a share g of such steps
//          is the ground's (the rest are trunks and bushes, priced by their class).
//   slope: per axis the gentler of the two one-sided differences over `half` cells where they
//          agree in sign, 0 where they disagree, the known one where only one is; each difference
//          of two heights has variance (v_a + v_b) / run^2; |g| = |(gx, gy)| is taken as Gaussian
//          with the larger of the two axes' variances. Where an axis has no known side, the
//          filter's plane-fit exceedance stays.
//   P_lethal = 1 - (1 - P_s)(1 - P_h) (roughness is not a lethal event), NaN when a term is unknown
//          unless P_s >= 0.5 or P_h >= g / 2 decides; which cells are known stays the filter's:
//          unknown where its P_lethal is, its value where this one is unknown.

#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/uncertainty_windows.hpp"

namespace hybridtrav::detail {

struct DefinitionLimits {
    float h_crit = 0.2f;        ///< the robot's step limit (m)
    float tan_crit = 0.5f;      ///< tan of its slope limit
    float inv_sxx = 1.0f;       ///< the plane fit's 1 / Sxx (the filter's gradient variance per height variance)
    float step_scale2 = 0.125f; ///< 1 / (2 s^2), s the bounds' sigma factor
    float ground_share = 1.0f;  ///< g in (0, 1]
    float run = 0.4f;           ///< half * resolution (m): the one-sided differences' run
    float run2 = 0.16f;         ///< run^2 (rounded from the double, not squared in float)
    int half = 4;               ///< the one-sided differences' span in cells (the plane fit's half-width)
};

/// The filter's step exceedance is left unevaluated (kNeedsTail, exceedance_screen.hpp) where its z
/// is above this: there P < 0.5 - 3e-7, which cannot decide P_lethal; its value is needed only where
/// the definition falls back on the filter's P_lethal, and is evaluated there.
inline constexpr float kDecidingZ = 1e-6f;

/// The filter's slope exceedance is left unevaluated (kNeedsTan) where the slope is more than this
/// (rad) below its limit: tan(s) < tan(s_crit) by far more than float's rounding, so P < 0.5.
inline constexpr float kDeferredSlopeMargin = 1e-4f;

/// One map row of compute_geometric_uncertainty (pointers at that row).
struct DefinitionRow {
    int row = 0;
    const UncertaintyWindowRow* windows = nullptr;
    const float* filter_slope = nullptr;   ///< the plane fit's slope (rad), for a deferred p_slope
    const float* p_rough = nullptr;        ///< the filter's roughness exceedance
    const float* z_filter_step = nullptr;  ///< the filter step's z where its p_step is kNeedsTail
    float* p_slope = nullptr;              ///< in: the filter's (maybe deferred); out: the definition's
    float* p_step = nullptr;               ///< in: the filter's (maybe deferred); out: the definition's
    float* p_lethal = nullptr;             ///< in: not NaN where the filter's is known; out: the definition's
    /// (half + 1) x 2 cols floats kept from row to row: the rows must come in order 0, 1, ... (the sweep's)
    float* gradient_rows = nullptr;
};

/// Floats of scratch definition_row needs per column of the row.
inline constexpr int kDefinitionScratchPerColumn = 13;

/// Rewrites p_slope, p_step and p_lethal of one row as the header comment says.
void definition_row(DefinitionLimits limits, const LayerMatrix& elevation, const LayerMatrix& variance,
                    const DefinitionRow& io, float* scratch);

}  // namespace hybridtrav::detail
