#include "hybridtrav/risk_fusion.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "hybridtrav/class_counts.hpp"
#include "risk_class_model.hpp"
#include "risk_prior_cells.hpp"
#include "risk_seen_cells.hpp"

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

}  // namespace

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
    const detail::RiskClassModel classes(config);
    // The ground's slope picks a cell's prior (the pooled one without slope priors).
    const float* slope = classes.by_slope() ? read(map, "slope", "map (the slope priors read it)") : nullptr;
    // (after every check: the new layers are not filled, as every cell of them is written below)
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        if (!map.has_layer(name)) map.add_layer_for_overwrite(name);
    }
    float* traversable = map.raw_data(kTraversableProbability);
    float* expected = map.raw_data(kExpectedCost);
    float* risk = map.raw_data(kRiskCost);
    float* sem_mean = map.raw_data(kSemanticExpectedCost);
    float* sem_std = map.raw_data(kSemanticCostStd);

    const auto tail = static_cast<float>(1.0 - config.cvar_alpha);
    const auto a = static_cast<float>(config.semantic_weight);
    const std::vector<float>& cost = classes.cost();
    std::vector<float> p(k_count);

    // Cell i (map storage) whose counts are p (unknown read as 0; all 0 if never seen) summing to
    // total; `confusion_sums`: its confusion sums if formed in a batch (risk_seen_cells.hpp), and then
    // `batch` and `in_batch` say where its mapped counts are formed (p is not read then); else nullptr.
    const auto price = [&](std::ptrdiff_t i, float* p, float total, const float* confusion_sums,
                           detail::SeenCellBatch* batch, std::ptrdiff_t in_batch) {
        float pg = p_geo[i], gsafe = safe[i];
        const bool seen = total > 0.0f;
        const bool geo_known = std::isfinite(pg) && (pg == 1.0f || std::isfinite(gsafe));
        if (!std::isfinite(elevation[i]) || (!geo_known && !seen)) {
            traversable[i] = expected[i] = risk[i] = sem_mean[i] = sem_std[i] = kNaN;
            return;
        }
        const std::size_t prior_index = slope ? classes.prior_of_slope(slope[i]) : classes.priors() - 1;
        detail::ClassMoments moments = classes.prior_moments(prior_index);
        const float* q = classes.prior(prior_index).data();
        const bool confused = seen && classes.has_confusion();  // p then stays the raw counts
        if (confused) {
            moments = confusion_sums ? classes.confused_moments_from_sums(confusion_sums, total, prior_index)
                           : classes.confused_moments(p, total, prior_index);
        } else if (seen) {
            moments = classes.posterior(p, total, prior_index);
            q = p;
        }
        const float lethal_mass = moments.lethal_mass;
        const detail::SafeSums sums = moments.safe;
        sem_mean[i] = moments.mean;
        sem_std[i] = moments.std_dev;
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
        const std::vector<std::size_t>& safe_order = classes.safe_order();
        for (std::size_t s = 0; s < safe_order.size(); ++s) {  // the tail: most expensive safe atoms first
            if (taken >= tail) break;
            const std::size_t k = safe_order[s];
            const float qk = !confused ? q[k]
                             : batch ? classes.confused_probability_of(
                                                 k, detail::seen_mapped_counts(classes, *batch, s)[in_batch], total, prior_index)
                                      : classes.confused_probability(k, p, total, prior_index);
            const float t = std::min(safe_scale * qk, tail - taken);
            tail_cost += t * (wa * cost[k] + wb * gsafe);
            taken += t;
        }
        traversable[i] = 1.0f - lethal_total;
        expected[i] = std::min(mean_cost, 1.0f);
        risk[i] = std::min(tail_cost / std::max(taken, 1e-12f), 1.0f);
    };
    // Cell (map storage i, evidence storage j), its counts read here.
    const auto cell = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
        float total = 0.0f;
        if (seen_total == nullptr || seen_total[j] > 0.0f) {
            for (std::size_t k = 0; k < k_count; ++k) {
                const float v = counts[k] ? counts[k][j] : 0.0f;
                p[k] = v == v ? v : 0.0f;
                total += p[k];
            }
        }
        price(i, p.data(), total, nullptr, nullptr, 0);
    };
    if (same_storage_order(map, evidence)) {  // the usual case: linear passes over the storage
        const auto cells = static_cast<std::ptrdiff_t>(g.rows) * g.cols;
        if (seen_total == nullptr) {  // which cells were seen is not known: each reads its counts
            for (std::ptrdiff_t i = 0; i < cells; ++i) cell(i, i);
            return;
        }
        // Every cell as if unseen (batched, risk_prior_cells.hpp), then the seen ones again.
        std::vector<detail::PriorCellModel> models;
        for (std::size_t b = 0; b < classes.priors(); ++b) models.push_back(detail::prior_cell_model(classes, b, a, tail));
        detail::prior_cells_risk(classes, models, cells,
                                 {elevation, p_geo, safe, slope, traversable, expected, risk, sem_mean, sem_std});
        // The seen cells in batches of consecutive ones, their counts read class by class.
        const bool confused = classes.has_confusion();
        detail::SeenCellBatch batch(k_count, confused ? classes.safe_order().size() : 0);
        float sums[detail::kMappedProperties] = {};
        const auto next_seen = [&](std::ptrdiff_t from) {
            while (from < cells && !(seen_total[from] > 0.0f)) ++from;
            return from;
        };
        for (std::ptrdiff_t i = next_seen(0); i < cells;) {
            std::ptrdiff_t end = i + 1;
            while (end < cells && end - i < detail::kSeenBatch && seen_total[end] > 0.0f) ++end;
            detail::load_seen_cells(classes, counts, i, end - i, confused, batch);
            for (std::ptrdiff_t c = 0; c < end - i; ++c) {
                if (confused) {  // (the sums and mapped counts stand for the counts)
                    for (std::size_t m = 0; m < detail::kConfusionSums; ++m) sums[m] = batch.sums[m][c];
                    price(i + c, nullptr, batch.total[c], sums, &batch, c);
                    continue;
                }
                for (std::size_t k = 0; k < k_count; ++k) p[k] = batch.counts[k * detail::kSeenBatch + static_cast<std::size_t>(c)];
                price(i + c, p.data(), batch.total[c], nullptr, nullptr, 0);
            }
            i = next_seen(end);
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
