// RiskFusionConfig::validate: every field the risk fusion reads, checked before a cell is touched.
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "hybridtrav/risk_fusion.hpp"

namespace hybridtrav {
namespace {

constexpr double kSumTolerance = 1e-6;
constexpr double kRightAngle = 1.5707963267948966;
constexpr std::size_t kMaxSlopeBinEdges = 30;  // 31 bins and the pooled prior: risk_prior_cells.hpp kMaxPriors

// The message is built only when the check fails: built eagerly, its std::to_string calls (one per
// confusion entry and prior value, ~500 a call) cost more than a tenth of a millisecond per frame.
template <class Message>
void require(bool ok, Message&& message) {
    if (!ok) throw std::invalid_argument(message());
}

// A distribution over the classes: `what` names it in the message ("prior", "slope_priors[1]").
void require_distribution(const std::vector<double>& values, const std::vector<int>& class_ids, const std::string& what) {
    require(values.size() == class_ids.size(), [&] {
        return "RiskFusionConfig." + what + " must have one value per class (" + std::to_string(class_ids.size()) +
               "), it has " + std::to_string(values.size());
    });
    double sum = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        require(values[i] >= 0.0 && std::isfinite(values[i]), [&] {
            return "RiskFusionConfig." + what + " must be finite and >= 0, class " + std::to_string(class_ids[i]) +
                   " has " + std::to_string(values[i]);
        });
        sum += values[i];
    }
    require(std::abs(sum - 1.0) <= kSumTolerance,
            [&] { return "RiskFusionConfig." + what + " must sum to 1, it sums to " + std::to_string(sum); });
}

void validate_slope_priors(const RiskFusionConfig& c) {
    if (c.slope_bin_edges.empty() && c.slope_priors.empty()) return;
    require(c.slope_bin_edges.size() <= kMaxSlopeBinEdges, [&] {
        return "RiskFusionConfig.slope_bin_edges: at most " + std::to_string(kMaxSlopeBinEdges) + " edges, got " +
               std::to_string(c.slope_bin_edges.size());
    });
    require(c.slope_priors.size() == c.slope_bin_edges.size() + 1, [&] {
        return "RiskFusionConfig: " + std::to_string(c.slope_bin_edges.size()) + " slope_bin_edges make " +
               std::to_string(c.slope_bin_edges.size() + 1) + " bins, but there are " +
               std::to_string(c.slope_priors.size()) + " slope_priors";
    });
    for (std::size_t i = 0; i < c.slope_bin_edges.size(); ++i) {
        const double edge = c.slope_bin_edges[i];
        require(std::isfinite(edge) && edge > 0.0 && edge <= kRightAngle, [&] {
            return "RiskFusionConfig.slope_bin_edges must lie in (0, pi/2] radians, edge " + std::to_string(i) +
                   " is " + std::to_string(edge);
        });
        require(i == 0 || edge > c.slope_bin_edges[i - 1],
                [] { return std::string("RiskFusionConfig.slope_bin_edges must be ascending"); });
    }
    for (std::size_t b = 0; b < c.slope_priors.size(); ++b) {
        require_distribution(c.slope_priors[b], c.class_ids, "slope_priors[" + std::to_string(b) + "]");
    }
}

void validate_confusion(const RiskFusionConfig& c) {
    if (c.confusion.empty()) return;
    const std::size_t k = c.class_ids.size();
    require(c.confusion.size() == k, [&] {
        return "RiskFusionConfig.confusion must be " + std::to_string(k) + " x " + std::to_string(k) +
               " (one row per class), it has " + std::to_string(c.confusion.size()) + " rows";
    });
    for (std::size_t j = 0; j < k; ++j) {
        const std::vector<double>& row = c.confusion[j];
        const auto which = [&] {
            return "RiskFusionConfig.confusion row " + std::to_string(j) + " (class " + std::to_string(c.class_ids[j]) + ")";
        };
        require(row.size() == k, [&] {
            return which() + " must have " + std::to_string(k) + " entries, it has " + std::to_string(row.size());
        });
        double sum = 0.0;
        for (double value : row) {
            require(std::isfinite(value) && value >= 0.0,
                    [&] { return which() + " must be finite and >= 0, it holds " + std::to_string(value); });
            sum += value;
        }
        require(std::abs(sum - 1.0) <= kSumTolerance,
                [&] { return which() + " must sum to 1, it sums to " + std::to_string(sum); });
    }
}

}  // namespace

void RiskFusionConfig::validate() const {
    const std::size_t k = class_ids.size();
    require(k > 0, [] { return std::string("RiskFusionConfig.class_ids must not be empty"); });
    require(class_costs.size() == k && prior.size() == k, [] {
        return std::string("RiskFusionConfig: class_ids, class_costs and prior must have the same length");
    });
    for (std::size_t i = 0; i < k; ++i) {
        require(class_costs[i] >= 0.0 && class_costs[i] <= 1.0, [&] {
            return "RiskFusionConfig.class_costs must lie in [0, 1], class " + std::to_string(class_ids[i]) + " has " +
                   std::to_string(class_costs[i]);
        });
    }
    require_distribution(prior, class_ids, "prior");
    require(std::isfinite(prior_strength) && prior_strength > 0.0,
            [&] { return "RiskFusionConfig.prior_strength must be > 0, got " + std::to_string(prior_strength); });
    require(cvar_alpha > 0.0 && cvar_alpha < 1.0,
            [&] { return "RiskFusionConfig.cvar_alpha must lie in (0, 1), got " + std::to_string(cvar_alpha); });
    require(semantic_weight >= 0.0 && semantic_weight <= 1.0,
            [&] { return "RiskFusionConfig.semantic_weight must lie in [0, 1], got " + std::to_string(semantic_weight); });
    require(lethal > 0.0 && lethal <= 1.0,
            [&] { return "RiskFusionConfig.lethal must lie in (0, 1], got " + std::to_string(lethal); });
    validate_slope_priors(*this);
    validate_confusion(*this);
}

}  // namespace hybridtrav
