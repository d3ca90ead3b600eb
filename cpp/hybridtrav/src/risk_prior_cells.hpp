#pragma once
// The risk layers of cells the camera never saw, in batches (private to risk_fusion.cpp).
//
// Such a cell's class distribution is its prior: the same for all of them (most of a map), or the
// same for all cells of one slope bin, so only P_g and the safe geometric cost vary. Cell by cell,
// the CVaR walk over the classes (a loop with an early exit) cost more than all the rest of the
// fusion; here the cells of a block walk the classes together (classes outer, cells inner), an atom
// that the tail no longer needs adding exactly 0, so that the loops vectorise (and the walk stops
// when every cell's tail is full). A block whose cells fall in several slope bins is walked run by
// run of equal bins (the plane fit's slope is smooth), or, where the runs are short, with each cell's
// prior looked up per cell (an AVX2 permute, at most 8 priors) or else each bin's cells gathered;
// each walks its own prior's classes. The
// float operations and their order are those of risk_fusion.cpp's cell loop, so the results are the
// same bit for bit (tested).

#include <cstddef>
#include <vector>

#include "risk_class_model.hpp"

namespace hybridtrav::detail {

/// At most this many priors (slope bins and the pooled one; RiskFusionConfig allows 30 edges).
inline constexpr std::size_t kMaxPriors = 32;

struct PriorCellModel {
    float semantic_weight = 0.5f;  ///< a; b = 1 - a
    float tail = 0.1f;             ///< 1 - alpha
    float lethal_mass = 0.0f;      ///< prior mass of the lethal classes
    float mean = 0.0f, std_dev = 0.0f;    ///< semantic_expected_cost / semantic_cost_std of the prior
    float safe_mass = 0.0f, safe_cost_sum = 0.0f;  ///< the non-lethal classes' mass and cost-weighted mass
    std::vector<float> atom_mass;  ///< prior of the non-lethal classes, most expensive first
    std::vector<float> atom_cost;  ///< a * their cost, same order
};

struct PriorCellLayers {
    const float* elevation;
    const float* p_geo;
    const float* safe;
    const float* slope;  ///< the ground's slope, read only when the classes have slope priors
    float* traversable;
    float* expected;
    float* risk;
    float* sem_mean;
    float* sem_std;
};

/// The model of prior `index` of `classes` (risk_class_model.hpp) for CVaR tail `tail` and eq. 5
/// weight `semantic_weight`.
PriorCellModel prior_cell_model(const RiskClassModel& classes, std::size_t index, float semantic_weight, float tail);

/// Writes the five risk layers of cells [0, n) of `layers` as if none had class counts; cell i
/// takes models[classes.prior_of_slope(slope[i])] (models.size() == classes.priors()).
void prior_cells_risk(const RiskClassModel& classes, const std::vector<PriorCellModel>& models, std::ptrdiff_t n,
                      const PriorCellLayers& layers);

}  // namespace hybridtrav::detail
