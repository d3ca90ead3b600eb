// The risk fusion's class model (see risk_class_model.hpp). The float operations of a cell's
// posterior and of the priors' moments are those the fusion always did, in the same order, so that
// without slope priors and confusion the layers are the same bit for bit.
#include "risk_class_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vector_clones.hpp"

namespace hybridtrav::detail {
namespace {

// The smallest float >= `edge`: for a float slope s, s >= edge (in double) exactly when s >= it.
float float_edge(double edge) {
    float f = static_cast<float>(edge);
    if (static_cast<double>(f) < edge) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
}

std::vector<float> to_float(const std::vector<double>& values) { return {values.begin(), values.end()}; }

constexpr std::size_t kProperties = kMappedProperties;

}  // namespace

RiskClassModel::RiskClassModel(const RiskFusionConfig& config)
    : lethal_below_one_(config.lethal < 1.0), prior_strength_(static_cast<float>(config.prior_strength)) {
    const std::size_t k_count = config.class_ids.size();
    for (std::size_t k = 0; k < k_count; ++k) {
        cost_.push_back(static_cast<float>(config.class_costs[k]));
        lethal_.push_back(config.class_costs[k] >= config.lethal ? 1 : 0);
        if (!lethal_.back()) safe_order_.push_back(k);
    }
    std::stable_sort(safe_order_.begin(), safe_order_.end(),
                     [&](std::size_t i, std::size_t j) { return cost_[i] > cost_[j]; });
    for (double edge : config.slope_bin_edges) edges_.push_back(float_edge(edge));
    for (const std::vector<double>& prior : config.slope_priors) priors_.push_back(to_float(prior));
    priors_.push_back(to_float(config.prior));  // the pooled one, last
    for (const std::vector<float>& prior : priors_) prior_moments_.push_back(moments(prior.data()));
    if (!config.confusion.empty()) {
        confusion_t_.resize(k_count * k_count);
        mapped_properties_.assign(k_count * kProperties, 0.0f);
        for (std::size_t j = 0; j < k_count; ++j) {
            double sums[kProperties] = {};
            for (std::size_t k = 0; k < k_count; ++k) {
                const double m = config.confusion[j][k], t = config.class_costs[k], safe = lethal_[k] ? 0.0 : 1.0;
                confusion_t_[k * k_count + j] = static_cast<float>(m);
                const double properties[kConfusionSums] = {1.0 - safe, t, t * t, safe, safe * t};
                for (std::size_t i = 0; i < kConfusionSums; ++i) sums[i] += m * properties[i];
            }
            for (std::size_t i = 0; i < kProperties; ++i) mapped_properties_[j * kProperties + i] = static_cast<float>(sums[i]);
        }
    }
}

ClassMoments RiskClassModel::moments(const float* q) const {
    ClassMoments m;
    float second = 0.0f;
    for (std::size_t k = 0; k < cost_.size(); ++k) {
        if (lethal_[k]) m.lethal_mass += q[k];
        m.mean += q[k] * cost_[k];
        second += q[k] * cost_[k] * cost_[k];
    }
    m.std_dev = std::sqrt(std::max(second - m.mean * m.mean, 0.0f));
    m.second = second;
    // 1 - lethal and mean - lethal when every lethal class costs exactly 1, summed explicitly when
    // lethal classes may cost less.
    m.safe = {1.0f - m.lethal_mass, m.mean - m.lethal_mass};
    if (lethal_below_one_) {
        m.safe = {0.0f, 0.0f};
        for (std::size_t k : safe_order_) {
            m.safe.mass += q[k];
            m.safe.cost_sum += q[k] * cost_[k];
        }
    }
    return m;
}

HYBRIDTRAV_VECTOR_CLONES void RiskClassModel::priors_of_slopes(const float* slope, std::ptrdiff_t n, unsigned char* out) const {
    const auto pooled = static_cast<unsigned char>(priors_.size() - 1);
    if (!by_slope()) {
        std::fill(out, out + n, pooled);
        return;
    }
    std::fill(out, out + n, static_cast<unsigned char>(0));
    for (float edge : edges_) {
        for (std::ptrdiff_t i = 0; i < n; ++i) out[i] = static_cast<unsigned char>(out[i] + (slope[i] >= edge ? 1 : 0));
    }
    for (std::ptrdiff_t i = 0; i < n; ++i) out[i] = slope[i] - slope[i] == 0.0f ? out[i] : pooled;
}

ClassMoments RiskClassModel::posterior(float* p, float total, std::size_t index) const {
    const std::size_t k_count = cost_.size();
    const float s0 = prior_strength_;
    const float norm = 1.0f / (total + s0);
    const std::vector<float>& prior = priors_[index];
    for (std::size_t k = 0; k < k_count; ++k) p[k] = (p[k] + s0 * prior[k]) * norm;
    return moments(p);
}

ClassMoments RiskClassModel::confused_moments(const float* counts, float total, std::size_t index) const {
    float sums[kProperties] = {};  // sum_j c_j (M property)_j: classes the cell was never seen as add nothing
    for (std::size_t j = 0; j < cost_.size(); ++j) {
        const float c = counts[j];
        if (c == 0.0f) continue;
        const float* row = mapped_properties_.data() + j * kProperties;
        for (std::size_t i = 0; i < kProperties; ++i) sums[i] += c * row[i];
    }
    return confused_moments_from_sums(sums, total, index);
}

ClassMoments RiskClassModel::confused_moments_from_sums(const float* sums, float total, std::size_t index) const {
    const float s0 = prior_strength_;
    const float norm = 1.0f / (total + s0);
    const ClassMoments& prior = prior_moments_[index];  // its own moments, as sum pi = 1
    ClassMoments m;
    m.lethal_mass = (sums[0] + s0 * prior.lethal_mass) * norm;
    m.mean = (sums[1] + s0 * prior.mean) * norm;
    m.second = (sums[2] + s0 * prior.second) * norm;
    m.std_dev = std::sqrt(std::max(m.second - m.mean * m.mean, 0.0f));
    m.safe = {1.0f - m.lethal_mass, m.mean - m.lethal_mass};
    if (lethal_below_one_) {
        m.safe = {(sums[3] + s0 * prior.safe.mass) * norm, (sums[4] + s0 * prior.safe.cost_sum) * norm};
    }
    return m;
}

float RiskClassModel::confused_probability(std::size_t k, const float* counts, float total, std::size_t index) const {
    const std::size_t k_count = cost_.size();
    const float* column = confusion_t_.data() + k * k_count;
    float mapped = 0.0f;
    for (std::size_t j = 0; j < k_count; ++j) mapped += counts[j] * column[j];
    return confused_probability_of(k, mapped, total, index);
}

}  // namespace hybridtrav::detail
