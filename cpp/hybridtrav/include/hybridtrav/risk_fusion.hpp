#pragma once
// Risk-aware fusion of the semantic class distribution and the geometric exceedance probability:
// traversable_probability, expected_cost and risk_cost (CVaR) per cell.
//
// Semantic part. The decayed class counts c_k of class_counts.hpp are Dirichlet pseudo-counts; with
// a prior pi over the classes of strength s0 (pseudo-observations) the predictive class
// probabilities are p_k = (c_k + s0 pi_k) / (sum c + s0). A cell never seen by the camera has p = pi
// (the site's class frequencies), a cell seen once is pulled towards the prior, one seen fifty times
// follows its counts: weak semantic evidence leans on the prior, i.e. on what the classes could be.
// Geometric part. P_g = geometric_lethal_probability (geometric_uncertainty.hpp) and, when not
// lethal, the cost g = geometric_safe_cost.
// Cost distribution of the cell, the class and the geometric event taken as independent:
//   cost 1 (lethal)           with probability  P_g + (1 - P_g) * sum_{k lethal} p_k
//   cost a t_k + b g          with probability  (1 - P_g) p_k   for every non-lethal class k
// (a, b the normalised eq. 5 weights; a class is lethal when its cost >= `lethal`). Where the
// geometry is unknown but the camera has seen the cell: P_g = 0 and the cost is t_k alone (eq. 5's
// use_known); where neither the geometry nor any class count is known: NaN (unknown stays unknown).
// Layers: traversable_probability = 1 - P(lethal); expected_cost = its mean; risk_cost = CVaR at
// level alpha = mean of the worst (1 - alpha) of the probability mass (1 as soon as P(lethal) >=
// 1 - alpha); semantic_expected_cost and semantic_cost_std = mean and spread of t_k under p.
// The atoms are visited in the order of the class costs, which is the same for every cell (b g is a
// common offset), so the CVaR costs O(classes) per cell without sorting.
// Prior by the ground's slope (optional): water is level, so the class frequencies differ by slope;
// a cell takes the prior of its slope bin (the map's `slope` layer), the pooled `prior` where the
// slope is unknown. The segmenter's confusion (optional): the network's class scores are not
// calibrated; with its measured confusion M[j][k] = P(true class k | it says j) the counts are read
// as c'_k = sum_j c_j M[j][k] (each observation's class probabilities mapped to the true classes';
// the map is linear, so mapping the decayed sums is the same; M keeps sum c).

#include <string>
#include <vector>

#include "hybridtrav/grid_map.hpp"

namespace hybridtrav {

struct RiskFusionConfig {
    std::vector<int> class_ids;       ///< raw ids of the counted classes (SemanticProjector::counted_classes)
    std::vector<double> class_costs;  ///< t_t of each, in [0, 1]
    std::vector<double> prior;        ///< pi, same order, >= 0, summing to 1 within 1e-6
    double prior_strength = 1.0;      ///< s0 > 0, in pseudo-observations
    double cvar_alpha = 0.9;          ///< in (0, 1)
    double semantic_weight = 0.5;     ///< a of eq. 5 (normalised); b = 1 - a
    double lethal = 1.0;              ///< costs >= lethal are lethal, in (0, 1]
    /// Upper edges (radians, ascending, in (0, pi/2]) of the slope bins but the last; bin b holds
    /// the slopes in [edges[b - 1], edges[b]). Empty with slope_priors empty: `prior` everywhere.
    std::vector<double> slope_bin_edges;
    /// One prior per slope bin (slope_bin_edges.size() + 1 of them), each like `prior`.
    std::vector<std::vector<double>> slope_priors;
    /// The segmenter's confusion, class_ids x class_ids, rows = said class, columns = true class,
    /// each row >= 0 and summing to 1 within 1e-6. Empty: the counts as they are.
    std::vector<std::vector<double>> confusion;

    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

inline constexpr const char* kTraversableProbability = "traversable_probability";
inline constexpr const char* kExpectedCost = "expected_cost";
inline constexpr const char* kRiskCost = "risk_cost";
inline constexpr const char* kSemanticExpectedCost = "semantic_expected_cost";
inline constexpr const char* kSemanticCostStd = "semantic_cost_std";

/// Reads geometric_lethal_probability, geometric_safe_cost (and `slope` with slope priors) from `map`, the count layers
/// (`semantic_count_<id>`, missing = never seen) from `evidence` (a map of the same geometry and
/// position, e.g. the projector's own grid; may be `map`), and writes the five layers above into `map`
/// (only cells with a known elevation in `map` get values). Throws std::invalid_argument for a missing
/// layer, different geometries or a bad config.
void compute_risk(GridMap& map, const GridMap& evidence, const RiskFusionConfig& config);

}  // namespace hybridtrav
