#pragma once
// The class side of the risk fusion (private to risk_fusion.cpp): the classes' costs, the priors
// (one per slope bin and the pooled one, or the pooled one alone), the segmenter's confusion, and a
// seen cell's posterior class distribution p_k = (c'_k + s0 pi_k) / (sum c + s0), c' = c M, with
// the summaries of it that the CVaR reads (see risk_fusion.hpp).

#include <cstddef>
#include <vector>

#include "hybridtrav/risk_fusion.hpp"

namespace hybridtrav::detail {

/// Mass and cost-weighted mass of the non-lethal classes.
struct SafeSums {
    float mass = 0.0f, cost_sum = 0.0f;
};

/// What the CVaR reads of a class distribution: its lethal mass, the mean and spread of t_k under
/// it, and its non-lethal classes' sums.
struct ClassMoments {
    float lethal_mass = 0.0f, mean = 0.0f, std_dev = 0.0f;
    float second = 0.0f;  ///< the mean of t_k^2
    SafeSums safe;
};

/// The class properties a confusion is summed over: lethal_k, t_k, t_k^2, safe_k, safe_k t_k.
inline constexpr std::size_t kConfusionSums = 5;
/// Floats per said class in RiskClassModel::mapped_properties (kConfusionSums used, padded for the
/// vector unit).
inline constexpr std::size_t kMappedProperties = 8;
static_assert(kConfusionSums <= kMappedProperties);

class RiskClassModel {
public:
    /// From a validated config.
    explicit RiskClassModel(const RiskFusionConfig& config);

    std::size_t classes() const { return cost_.size(); }
    const std::vector<float>& cost() const { return cost_; }
    /// The non-lethal classes, most expensive first: the CVaR's order after the lethal mass.
    const std::vector<std::size_t>& safe_order() const { return safe_order_; }
    /// Number of priors: the slope bins' and the pooled one (last), or the pooled one alone.
    std::size_t priors() const { return priors_.size(); }
    const std::vector<float>& prior(std::size_t index) const { return priors_[index]; }
    const ClassMoments& prior_moments(std::size_t index) const { return prior_moments_[index]; }
    bool by_slope() const { return !edges_.empty() || priors_.size() > 1; }
    /// The prior of a cell whose ground has this slope (radians): its bin's; the pooled one where
    /// the slope is not finite or there are no bins.
    std::size_t prior_of_slope(float slope) const {
        if (!by_slope() || !(slope - slope == 0.0f)) return priors_.size() - 1;
        std::size_t bin = 0;
        for (float edge : edges_) bin += slope >= edge ? 1 : 0;
        return bin;
    }
    /// prior_of_slope of n slopes at once (a loop per edge, which vectorises).
    void priors_of_slopes(const float* slope, std::ptrdiff_t n, unsigned char* out) const;
    bool has_confusion() const { return !confusion_t_.empty(); }
    /// Whether confused_moments_from_sums reads the non-lethal sums (4 and 5 of kConfusionSums):
    /// only when lethal classes may cost less than 1 (else they follow from the lethal mass).
    bool reads_safe_sums() const { return lethal_below_one_; }
    /// A seen cell without confusion: `p` holds its counts (in class order, unknown read as 0) summing
    /// to `total` > 0; on return p is the posterior under prior `index`.
    ClassMoments posterior(float* p, float total, std::size_t index) const;
    /// A seen cell with confusion: the posterior's moments from its raw `counts`. The moments are
    /// linear in p = (c M + s0 pi) / (sum c + s0), so they are read from M's products with the class
    /// properties (K numbers a class, not K x K a cell); the CVaR, which visits a few classes,
    /// takes their probabilities from `confused_probability`.
    ClassMoments confused_moments(const float* counts, float total, std::size_t index) const;
    /// confused_moments from the sums it forms first, sum_j c_j (M property)_j over the said classes
    /// j (kMappedProperties floats, of which the first kConfusionSums are read): for cells whose sums were formed
    /// in a batch (risk_seen_cells.hpp).
    ClassMoments confused_moments_from_sums(const float* sums, float total, std::size_t index) const;
    /// Row j of those properties (kMappedProperties floats): sum_k M[j][k] times lethal_k, t_k,
    /// t_k^2, safe_k, safe_k t_k, then zeros.
    const float* mapped_properties(std::size_t j) const { return mapped_properties_.data() + j * kMappedProperties; }
    /// p_k of a seen cell with confusion (as confused_moments).
    float confused_probability(std::size_t k, const float* counts, float total, std::size_t index) const;
    /// Column k of M (P(true k | said j) over the said classes j): sum_j counts_j column_j, summed in
    /// j order, is the `mapped` count of confused_probability_of.
    const float* confusion_column(std::size_t k) const { return confusion_t_.data() + k * cost_.size(); }
    /// confused_probability from the cell's mapped count of class k.
    float confused_probability_of(std::size_t k, float mapped, float total, std::size_t index) const {
        return (mapped + prior_strength_ * priors_[index][k]) * (1.0f / (total + prior_strength_));
    }

private:
    ClassMoments moments(const float* q) const;

    std::vector<float> cost_;
    std::vector<unsigned char> lethal_;  // not vector<bool>: read per class in the cell loop
    std::vector<std::size_t> safe_order_;
    bool lethal_below_one_ = false;
    float prior_strength_ = 1.0f;
    std::vector<float> edges_;  // the slope bins' edges as the smallest float >= each
    std::vector<std::vector<float>> priors_;
    std::vector<ClassMoments> prior_moments_;
    std::vector<float> confusion_t_;  // M transposed (row k: P(true k | said j) over j), empty: none
    // Per said class j: sum_k M[j][k] times lethal_k, t_k, t_k^2, safe_k, safe_k t_k (and 3 zeros).
    std::vector<float> mapped_properties_;
};

}  // namespace hybridtrav::detail
