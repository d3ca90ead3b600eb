#pragma once
// The filter's step exceedance in the lethal definition's mode, only where it is read (private to
// geometric_uncertainty.cpp; LethalEvent::kDefinition).
//
// The definition replaces the filter's step exceedance (the step over t_g's second window) by the
// wheel window's; the filter's is still read where the definition keeps the filter's say, which is
// only at cells whose filter P_lethal is not already known from all three terms, or whose
// definition term is unknown: cells with a known step (step_height) whose elevation, slope or
// roughness is not finite (lethal_definition_rows.hpp: a finite elevation, slope and roughness give
// the definition both its terms and the filter all three). Those are a few edge cells of a map;
// the sweep then runs without the second window (uncertainty_windows.hpp second_on_demand) and the
// cells' second window is formed here, cell by cell, with the float operations of the filter's
// vectorised loop, so that the values read are the same bit for bit.

#include "hybridtrav/uncertainty_windows.hpp"

namespace hybridtrav::detail {

/// Writes p_step and z_step of one row: NaN where the step is; at the cells above the screened
/// exceedance and its z, as the filter's loop (exceedance_screen.hpp, kNeedsTail where the tail is
/// still to be taken); elsewhere kNeedsTail with z = +inf (never read: a deferred tail).
/// `work` holds cols ints.
void filter_step_on_demand(float h_crit, float step_scale2, int cols, const float* elevation, const float* slope,
                           const float* roughness, const float* step, const UncertaintyWindowRow& windows,
                           float* p_step, float* z_step, int* work);

}  // namespace hybridtrav::detail
