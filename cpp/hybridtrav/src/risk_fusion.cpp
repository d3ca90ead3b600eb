#include "hybridtrav/risk_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hybridtrav/class_counts.hpp"
#include "risk_prior_cells.hpp"

namespace hybridtrav {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void require(bool ok, const std::string& message) {
    if (!ok) throw std::invalid_argument(message);
}

// Storage offset of (row, col) = rows[row] + cols[col], for any circular-buffer state of `map`.
struct Offsets {
    std::vector<std::ptrdiff_t> rows, cols;
    explicit Offsets(const GridMap& map) : rows(static_cast<std::size_t>(map.rows())), cols(static_cast<std::size_t>(map.cols())) {
        const auto origin = static_cast<std::ptrdiff_t>(map.storage_offset({0, 0}));
        for (int r = 0; r < map.rows(); ++r) rows[static_cast<std::size_t>(r)] = static_cast<std::ptrdiff_t>(map.storage_offset({r, 0}));
        for (int c = 0; c < map.cols(); ++c) {
            cols[static_cast<std::size_t>(c)] = static_cast<std::ptrdiff_t>(map.storage_offset({0, c})) - origin;
        }
    }
};

const float* read(const GridMap& map, const char* name, const char* which) {
    require(map.has_layer(name), std::string("risk fusion needs the layer '") + name + "' in the " + which +
                                     " (compute the geometric uncertainty first)");
    return map.raw_data(name);
}

// The two maps address every cell at the same storage offset (same circular-buffer start).
bool same_storage_order(const GridMap& map, const GridMap& evidence) {
    return map.storage_offset({0, 0}) == evidence.storage_offset({0, 0}) &&
           (map.rows() < 2 || map.storage_offset({1, 0}) == evidence.storage_offset({1, 0})) &&
           (map.cols() < 2 || map.storage_offset({0, 1}) == evidence.storage_offset({0, 1}));
}

// Mass and cost-weighted mass of the non-lethal classes under q: 1 - lethal and mean - lethal when
// every lethal class costs exactly 1, summed explicitly when lethal classes may cost less.
struct SafeSums {
    float mass, cost_sum;
};

SafeSums safe_sums(const std::vector<float>& q, const std::vector<float>& cost, const std::vector<std::size_t>& safe_order,
                   float lethal_mass, float mean, bool lethal_below_one) {
    SafeSums sums{1.0f - lethal_mass, mean - lethal_mass};
    if (lethal_below_one) {
        sums = {0.0f, 0.0f};
        for (std::size_t k : safe_order) {
            sums.mass += q[k];
            sums.cost_sum += q[k] * cost[k];
        }
    }
    return sums;
}

}  // namespace

void RiskFusionConfig::validate() const {
    const std::size_t k = class_ids.size();
    require(k > 0, "RiskFusionConfig.class_ids must not be empty");
    require(class_costs.size() == k && prior.size() == k,
            "RiskFusionConfig: class_ids, class_costs and prior must have the same length");
    double sum = 0.0;
    for (std::size_t i = 0; i < k; ++i) {
        require(class_costs[i] >= 0.0 && class_costs[i] <= 1.0,
                "RiskFusionConfig.class_costs must lie in [0, 1], class " + std::to_string(class_ids[i]) + " has " +
                    std::to_string(class_costs[i]));
        require(prior[i] >= 0.0 && std::isfinite(prior[i]),
                "RiskFusionConfig.prior must be finite and >= 0, class " + std::to_string(class_ids[i]) + " has " +
                    std::to_string(prior[i]));
        sum += prior[i];
    }
    require(std::abs(sum - 1.0) <= 1e-6, "RiskFusionConfig.prior must sum to 1, it sums to " + std::to_string(sum));
    require(std::isfinite(prior_strength) && prior_strength > 0.0,
            "RiskFusionConfig.prior_strength must be > 0, got " + std::to_string(prior_strength));
    require(cvar_alpha > 0.0 && cvar_alpha < 1.0,
            "RiskFusionConfig.cvar_alpha must lie in (0, 1), got " + std::to_string(cvar_alpha));
    require(semantic_weight >= 0.0 && semantic_weight <= 1.0,
            "RiskFusionConfig.semantic_weight must lie in [0, 1], got " + std::to_string(semantic_weight));
    require(lethal > 0.0 && lethal <= 1.0, "RiskFusionConfig.lethal must lie in (0, 1], got " + std::to_string(lethal));
}

void compute_risk(GridMap& map, const GridMap& evidence, const RiskFusionConfig& config) {
    config.validate();
    const GridGeometry& g = map.geometry();
    const GridGeometry& ge = evidence.geometry();
    require(g.rows == ge.rows && g.cols == ge.cols && g.resolution == ge.resolution && g.origin.x == ge.origin.x &&
                g.origin.y == ge.origin.y,
            "risk fusion: the evidence map must have the map's size, resolution and position (move it first)");
    const float* elevation = read(map, "elevation", "map");
    const float* p_geo = read(map, "geometric_lethal_probability", "map");
    const float* safe = read(map, "geometric_safe_cost", "map");
    const std::size_t k_count = config.class_ids.size();
    std::vector<const float*> counts(k_count, nullptr);  // nullptr: no count layer, never observed
    // The projector's total decayed count says which cells were ever observed: the counts of the
    // others (most of the map) need not be read. Without it every count layer is read.
    const float* seen_total = evidence.has_layer("semantic_evidence_total") ? evidence.raw_data("semantic_evidence_total") : nullptr;
    for (std::size_t k = 0; k < k_count; ++k) {
        const std::string name = class_count_layer(config.class_ids[k]);
        if (evidence.has_layer(name)) counts[k] = evidence.raw_data(name);
    }
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        if (!map.has_layer(name)) map.add_layer(name);
    }
    float* traversable = map.raw_data(kTraversableProbability);
    float* expected = map.raw_data(kExpectedCost);
    float* risk = map.raw_data(kRiskCost);
    float* sem_mean = map.raw_data(kSemanticExpectedCost);
    float* sem_std = map.raw_data(kSemanticCostStd);

    // Non-lethal classes, most expensive first: the CVaR's visiting order after the lethal mass.
    std::vector<float> cost(k_count), prior(k_count);
    std::vector<unsigned char> lethal(k_count);  // not vector<bool>: read per class in the cell loop
    std::vector<std::size_t> safe_order;
    for (std::size_t k = 0; k < k_count; ++k) {
        cost[k] = static_cast<float>(config.class_costs[k]);
        prior[k] = static_cast<float>(config.prior[k]);
        lethal[k] = config.class_costs[k] >= config.lethal ? 1 : 0;
        if (!lethal[k]) safe_order.push_back(k);
    }
    std::stable_sort(safe_order.begin(), safe_order.end(), [&](std::size_t i, std::size_t j) { return cost[i] > cost[j]; });
    const auto s0 = static_cast<float>(config.prior_strength);
    const auto tail = static_cast<float>(1.0 - config.cvar_alpha);
    const auto a = static_cast<float>(config.semantic_weight);
    const bool lethal_below_one = config.lethal < 1.0;
    std::vector<float> p(k_count);
    float prior_lethal = 0.0f, prior_mean = 0.0f, prior_second = 0.0f;  // of the prior alone (unseen cells)
    for (std::size_t k = 0; k < k_count; ++k) {
        if (lethal[k]) prior_lethal += prior[k];
        prior_mean += prior[k] * cost[k];
        prior_second += prior[k] * cost[k] * cost[k];
    }
    // What depends on the class distribution alone is the same for every cell the camera never saw
    // (most of the map): worked out once, with the float operations the cell loop would do.
    const float prior_std = std::sqrt(std::max(prior_second - prior_mean * prior_mean, 0.0f));
    const SafeSums prior_safe = safe_sums(prior, cost, safe_order, prior_lethal, prior_mean, lethal_below_one);

    // Cell (map storage i, evidence storage j).
    const auto cell = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
        float total = 0.0f;
        if (seen_total == nullptr || seen_total[j] > 0.0f) {
            for (std::size_t k = 0; k < k_count; ++k) {
                const float v = counts[k] ? counts[k][j] : 0.0f;
                p[k] = v == v ? v : 0.0f;
                total += p[k];
            }
        }
        float pg = p_geo[i], gsafe = safe[i];
        const bool seen = total > 0.0f;
        const bool geo_known = std::isfinite(pg) && (pg == 1.0f || std::isfinite(gsafe));
        if (!std::isfinite(elevation[i]) || (!geo_known && !seen)) {
            traversable[i] = expected[i] = risk[i] = sem_mean[i] = sem_std[i] = kNaN;
            return;
        }
        float lethal_mass = prior_lethal, mean = prior_mean, std_dev = prior_std;
        SafeSums sums = prior_safe;
        const float* q = prior.data();
        if (seen) {
            const float norm = 1.0f / (total + s0);
            float second = 0.0f;
            lethal_mass = mean = 0.0f;
            for (std::size_t k = 0; k < k_count; ++k) {
                p[k] = (p[k] + s0 * prior[k]) * norm;
                if (lethal[k]) lethal_mass += p[k];
                mean += p[k] * cost[k];
                second += p[k] * cost[k] * cost[k];
            }
            std_dev = std::sqrt(std::max(second - mean * mean, 0.0f));
            sums = safe_sums(p, cost, safe_order, lethal_mass, mean, lethal_below_one);
            q = p.data();
        }
        sem_mean[i] = mean;
        sem_std[i] = std_dev;
        float wa = a, wb = 1.0f - a;
        if (!geo_known) {  // camera only: the class cost alone (eq. 5's use_known)
            pg = 0.0f;
            wa = 1.0f;
            wb = 0.0f;
        }
        if (!std::isfinite(gsafe)) gsafe = 0.0f;  // only when pg == 1: no safe mass left
        const float safe_scale = 1.0f - pg;
        const float lethal_total = pg + safe_scale * lethal_mass;
        float mean_cost = lethal_total;
        float taken = std::min(lethal_total, tail);
        float tail_cost = taken;
        // mean of the safe atoms: a * sum q_k t_k + b * g * sum q_k over the non-lethal classes
        mean_cost += safe_scale * (wa * sums.cost_sum + wb * gsafe * sums.mass);
        for (std::size_t k : safe_order) {  // the tail: most expensive safe atoms first
            if (taken >= tail) break;
            const float t = std::min(safe_scale * q[k], tail - taken);
            tail_cost += t * (wa * cost[k] + wb * gsafe);
            taken += t;
        }
        traversable[i] = 1.0f - lethal_total;
        expected[i] = std::min(mean_cost, 1.0f);
        risk[i] = std::min(tail_cost / std::max(taken, 1e-12f), 1.0f);
    };
    if (same_storage_order(map, evidence)) {  // the usual case: linear passes over the storage
        const auto cells = static_cast<std::ptrdiff_t>(g.rows) * g.cols;
        if (seen_total == nullptr) {  // which cells were seen is not known: each reads its counts
            for (std::ptrdiff_t i = 0; i < cells; ++i) cell(i, i);
            return;
        }
        // Every cell as if unseen (batched, risk_prior_cells.hpp), then the seen ones again.
        detail::PriorCellModel model;
        model.semantic_weight = a;
        model.tail = tail;
        model.lethal_mass = prior_lethal;
        model.mean = prior_mean;
        model.std_dev = prior_std;
        model.safe_mass = prior_safe.mass;
        model.safe_cost_sum = prior_safe.cost_sum;
        for (std::size_t k : safe_order) {
            model.atom_mass.push_back(prior[k]);
            model.atom_cost.push_back(a * cost[k]);
        }
        detail::prior_cells_risk(model, cells, {elevation, p_geo, safe, traversable, expected, risk, sem_mean, sem_std});
        for (std::ptrdiff_t i = 0; i < cells; ++i) {
            if (seen_total[i] > 0.0f) cell(i, i);
        }
        return;
    }
    const Offsets om(map), oe(evidence);
    for (int r = 0; r < g.rows; ++r) {
        for (int c = 0; c < g.cols; ++c) {
            cell(om.rows[static_cast<std::size_t>(r)] + om.cols[static_cast<std::size_t>(c)],
                 oe.rows[static_cast<std::size_t>(r)] + oe.cols[static_cast<std::size_t>(c)]);
        }
    }
}

}  // namespace hybridtrav
