#pragma once
// Probability that a cell's slope, roughness or step height exceeds the robot's limits, from the
// elevation map's uncertainty (its `variance` and its `lower_bound` / `upper_bound` layers).
//
// The geometric cost t_g thresholds the values computed from the mean elevation. Here each value is
// treated as a Gaussian around that mean value, with a spread propagated from the height uncertainty:
//   slope:     the gradient of a least-squares plane over the (2h+1)^2 fit window with independent
//              height errors of variance v has per-axis variance v / Sxx, Sxx = sum of x^2 over the
//              window (metres); v is the largest variance in the window (conservative). The gradient
//              norm |g| = tan(slope) is taken as Gaussian with that spread (it is Rician: this is
//              accurate when |g| is several sigma from 0, and the limit is, for slopes near it).
//              P_s = P(|g| > tan s_crit).
//   roughness: the residual spread of n = (2h+1)^2 cells has the sampling spread of a chi-square
//              with n - 3 degrees of freedom, sd(r) ~ sqrt((r^2 + v) / (2 (n - 3))): noise adds to
//              the measured roughness (v), and a few cells estimate it loosely. P_r = P(r > r_crit).
//   step:      the step is a max - min of heights; its upper bound is the same max - min taken over
//              the upper and lower bound layers (elevation +/- s sigma, s = bounds_sigma_factor), so
//              upper - raw ~ s (sigma_max + sigma_min) and sd(step) = (upper - raw) / (s sqrt 2)
//              (exact for equal sigmas of the two extreme cells; raw = the same windows over the
//              elevation, i.e. the step before its n_crit correction). P_h = P(step > h_crit).
//              Without bounds (NaN) sd = sqrt(2 v).
// P(x > limit) = 1 - Phi((limit - x) / sd); sd = 0 gives a hard threshold (x > limit), as t_g.
// The three exceedances are combined as independent: P_lethal = 1 - (1 - P_s)(1 - P_r)(1 - P_h).
// They are positively correlated in reality (the same noisy cells drive all three), for which the
// independent formula is an upper bound on the union, i.e. conservative. Unknown: as t_g, NaN when a
// term is unknown unless a known term is at or past its limit (P >= 0.5); then the known terms are
// combined and the unknown ones count at their full weight in the safe cost.
// Also written: geometric_safe_cost = w1 min(s / s_crit, 1) + w2 min(r / r_crit, 1) + w3 min(h / h_crit, 1),
// the cost of the cell when it is not lethal (eq. 4's sum; t_g itself jumps to 1 above a limit).
//
// LethalEvent::kDefinition (what the risk fusion wants; docs/lethal.md, docs/risk.md section 2b)
// rewrites the step, the slope and P_lethal as the project's one definition of lethal has them,
// in the same Gaussian model (lethal_definition_rows.hpp): the step over the wheel window only,
// times the share g of such steps that are the ground's; the slope per axis from the gentler
// one-sided difference; P_lethal = 1 - (1 - P_s)(1 - P_h), roughness not a lethal event. Which
// cells are known stays t_g's (the filter's terms above), so eq. 5 and the risk know the same cells.

#include <string>

#include "hybridtrav/geometric_traversability.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

/// Which event geometric_lethal_probability is the probability of.
enum class LethalEvent {
    kFilterWindows,  ///< any of t_g's three limits exceeded, over t_g's windows
    kDefinition,     ///< docs/lethal.md's step and slope (see the header comment)
};

struct GeometricUncertaintyConfig {
    GeometricConfig geometry;          ///< the robot's limits, weights and window radii (as for t_g)
    double bounds_sigma_factor = 2.0;  ///< s of the mapper's bounds: elevation -/+ s sigma
    LethalEvent lethal_event = LethalEvent::kFilterWindows;
    /// kDefinition only: g in (0, 1], the share of wheel-window steps over h_crit that are truly the
    /// ground's (1: all of them; the rest are objects standing on it, priced by their class).
    double step_ground_share = 1.0;

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

/// Layer names written by `compute_geometric_uncertainty`.
inline constexpr const char* kSlopeExceedProbability = "slope_exceed_probability";
inline constexpr const char* kRoughnessExceedProbability = "roughness_exceed_probability";
inline constexpr const char* kStepExceedProbability = "step_exceed_probability";
inline constexpr const char* kGeometricLethalProbability = "geometric_lethal_probability";
inline constexpr const char* kGeometricSafeCost = "geometric_safe_cost";

/// P(value > limit) for a Gaussian value with mean `mean` and standard deviation `sd` (NaN mean: NaN).
float exceed_probability(float mean, float sd, float limit);

/// Reads slope, roughness, step_height (compute_geometric_traversability first), variance,
/// lower_bound and upper_bound; writes the five layers above. Throws std::invalid_argument naming a
/// missing layer or a bad config.
void compute_geometric_uncertainty(GridMap& map, const GeometricUncertaintyConfig& config);

}  // namespace hybridtrav
