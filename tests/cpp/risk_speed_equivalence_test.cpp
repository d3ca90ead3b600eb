// The fast risk layers against the implementation they replaced (risk_reference.hpp, main at
// 1ec6360) on random maps with holes, infinities, odd sizes and a moved evidence map: the window
// sweep and the risk fusion are the same bit for bit, the exceedance probabilities within 1e-7
// (the tabulated normal tail, gaussian_tail.hpp), and the tail itself within 4e-8 of erfc.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "hybridtrav/gaussian_tail.hpp"
#include "hybridtrav/sliding_extrema.hpp"
#include "hybridtrav/step_height.hpp"
#include "hybridtrav/uncertainty_windows.hpp"
#include "risk_reference.hpp"

namespace hybridtrav {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

// Rolling ground with a ledge and a bump (so that slope, roughness and step come near their limits),
// 5 % unknown cells, an unknown band, a few infinities, and bounds whose spread varies per cell.
GridMap random_map(int rows, int cols, unsigned seed, Eigen::Vector2d center = {0.0, 0.0}) {
    GridMap map(Eigen::Vector2d(cols * 0.1, rows * 0.1), 0.1, center);
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (const char* name : {"elevation", "variance", "lower_bound", "upper_bound"}) map.add_layer(name);
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            float z = 0.3f * std::sin(c / 9.0f) * std::cos(r / 13.0f) + noise(rng) + (c > cols / 2 ? 0.17f : 0.0f);
            if (std::hypot(r - rows / 3.0f, c - cols / 3.0f) < 4.0f) z += 0.25f;
            const float v = unit(rng) < 0.05f ? 0.0f : 1e-4f + 4e-3f * unit(rng);
            float sigma = std::sqrt(v) * (0.5f + unit(rng));
            if (unit(rng) < 0.05f || (r > rows / 2 && r < rows / 2 + 3)) z = NAN;
            map.set("elevation", {r, c}, z);
            map.set("variance", {r, c}, std::isnan(z) ? NAN : v);
            map.set("lower_bound", {r, c}, z - 2.0f * sigma);
            map.set("upper_bound", {r, c}, z + 2.0f * sigma);
        }
    }
    map.set("upper_bound", {3, 4}, kInf);
    map.set("variance", {7, 8}, kInf);
    map.set("lower_bound", {9, 10}, -kInf);
    compute_geometric_traversability(map, GeometricConfig{});
    return map;
}

void expect_same_bits(const LayerMatrix& got, const LayerMatrix& want, const std::string& what) {
    ASSERT_EQ(got.size(), want.size()) << what;
    for (Eigen::Index i = 0; i < got.size(); ++i) {
        const float a = got.data()[i], b = want.data()[i];
        ASSERT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << what << " cell " << i << ": " << a << " vs " << b;
    }
}

void expect_near(const LayerMatrix& got, const LayerMatrix& want, float tolerance, const std::string& what) {
    for (Eigen::Index i = 0; i < got.size(); ++i) {
        const float a = got.data()[i], b = want.data()[i];
        ASSERT_EQ(std::isnan(a), std::isnan(b)) << what << " cell " << i;
        if (!std::isnan(a)) {
            ASSERT_LE(std::abs(a - b), tolerance) << what << " cell " << i;
        }
    }
}

TEST(RiskSpeedEquivalence, WindowSweepEqualsTheSlidingPasses) {
    const GridMap map = random_map(61, 47, 1);
    const LayerMatrix& z = map.layer("elevation");
    const LayerMatrix& v = map.layer("variance");
    const LayerMatrix& lo = map.layer("lower_bound");
    const LayerMatrix& up = map.layer("upper_bound");
    for (const UncertaintyWindowHalves halves : {UncertaintyWindowHalves{1, 1, 1}, {4, 1, 3}, {2, 0, 5}, {6, 2, 7}}) {
        LayerMatrix var_max, high, low, step_upper, range, step_raw;
        sliding_max(v, halves.fit, var_max);
        sliding_max(up, halves.first, high);
        sliding_min(lo, halves.first, low);
        high -= low;
        sliding_max(high, halves.second, step_upper);
        sliding_range(z, halves.first, range);
        sliding_max(range, halves.second, step_raw);
        LayerMatrix got_var(z.rows(), z.cols()), got_upper(z.rows(), z.cols()), got_raw(z.rows(), z.cols());
        LayerMatrix wheel_upper(z.rows(), z.cols()), wheel_range(z.rows(), z.cols());
        int next_row = 0;
        sweep_uncertainty_windows(v, lo, up, z, halves, [&](const UncertaintyWindowRow& row) {
            ASSERT_EQ(row.row, next_row++);
            for (Eigen::Index c = 0; c < z.cols(); ++c) {
                got_var(row.row, c) = row.var_max[c];
                got_upper(row.row, c) = row.step_upper[c];
                got_raw(row.row, c) = row.step_raw[c];
                wheel_upper(row.row, c) = row.wheel_upper[c];
                wheel_range(row.row, c) = row.wheel_range[c];
            }
        });
        EXPECT_EQ(next_row, z.rows());
        const std::string tag = " halves " + std::to_string(halves.fit) + "," + std::to_string(halves.first) + "," +
                                std::to_string(halves.second);
        expect_same_bits(got_var, var_max, "var_max" + tag);
        expect_same_bits(got_upper, step_upper, "step_upper" + tag);
        expect_same_bits(got_raw, step_raw, "step_raw" + tag);
        // without the second window: the same two values cell by cell, the rest unchanged; with
        // centre heights (a noisy copy of the elevation, some unknown) the wheel step of step_height.hpp
        LayerMatrix centre = z + LayerMatrix::Random(z.rows(), z.cols()) * 0.05f, fallback(z.rows(), z.cols());
        for (Eigen::Index i = 0; i < centre.size(); i += 7) centre.data()[i] = NAN;
        for (Eigen::Index i = 0; i < centre.size(); ++i) fallback.data()[i] = centre_step_height(z.data()[i], centre.data()[i]);
        LayerMatrix centre_range, wheel_step(z.rows(), z.cols());
        sliding_range(fallback, halves.first, centre_range);
        for (Eigen::Index i = 0; i < centre.size(); ++i) wheel_step.data()[i] = wheel_window_step(range.data()[i], centre_range.data()[i]);
        UncertaintyWindowHalves on_demand = halves;
        on_demand.second_on_demand = true;
        LayerMatrix demand_var(z.rows(), z.cols()), demand_wheel_upper(z.rows(), z.cols()), demand_wheel_range(z.rows(), z.cols());
        LayerMatrix demand_wheel_step(z.rows(), z.cols());
        sweep_uncertainty_windows(v, lo, up, z, on_demand, [&](const UncertaintyWindowRow& row) {
            ASSERT_EQ(row.step_upper, nullptr);
            for (int c = 0; c < static_cast<int>(z.cols()); ++c) {
                demand_var(row.row, c) = row.var_max[c];
                demand_wheel_upper(row.row, c) = row.wheel_upper[c];
                demand_wheel_range(row.row, c) = row.wheel_range[c];
                demand_wheel_step(row.row, c) = row.wheel_step[c];
                second_window_at(row, c, got_upper(row.row, c), got_raw(row.row, c));
            }
        }, &centre);
        expect_same_bits(demand_wheel_step, wheel_step, "wheel_step with centre heights" + tag);
        expect_same_bits(wheel_range, range, "wheel_range" + tag);
        expect_same_bits(demand_var, var_max, "on demand var_max" + tag);
        expect_same_bits(demand_wheel_upper, wheel_upper, "on demand wheel_upper" + tag);
        expect_same_bits(demand_wheel_range, wheel_range, "on demand wheel_range" + tag);
        expect_same_bits(got_upper, step_upper, "on demand step_upper" + tag);
        expect_same_bits(got_raw, step_raw, "on demand step_raw" + tag);
    }
}

RiskFusionConfig fusion_config() {
    RiskFusionConfig config;
    config.class_ids = {1, 3, 6, 19, 23, 33};
    config.class_costs = {0.1, 0.1, 1.0, 0.8, 0.05, 0.4};
    config.prior = {0.15, 0.6, 0.03, 0.02, 0.1, 0.1};
    config.semantic_weight = 0.3;  // a != b: a swapped weight shows
    return config;
}

// Counts on a wedge of the evidence map (and its total layer unless `with_total` is false).
void add_counts(GridMap& evidence, const RiskFusionConfig& config, bool with_total, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 3.0f);
    if (with_total) evidence.add_layer("semantic_evidence_total");
    for (int id : config.class_ids) evidence.add_layer(class_count_layer(id));
    for (int r = 0; r < evidence.rows(); ++r) {
        for (int c = 0; c < evidence.cols(); ++c) {
            if (std::abs(r - evidence.rows() / 2) > c / 3) continue;  // outside the camera's wedge
            float total = 0.0f;
            for (int id : config.class_ids) {
                const float count = unit(rng) < 1.0f ? 0.0f : unit(rng);
                evidence.set(class_count_layer(id), {r, c}, count);
                total += count;
            }
            if (with_total) evidence.set("semantic_evidence_total", {r, c}, total);
        }
    }
}

TEST(RiskSpeedEquivalence, GeometricUncertaintyMatchesTheOldImplementation) {
    for (unsigned seed : {2u, 3u}) {
        GridMap fast = random_map(83, 101, seed);
        GridMap old = fast;
        GeometricUncertaintyConfig config;
        compute_geometric_uncertainty(fast, config);
        reference::reference_geometric_uncertainty(old, config);
        // erfc -> tabulated tail: each within 1e-7 of the old float erfc, P_lethal within 2 ulp of 1
        for (const char* name : {kSlopeExceedProbability, kRoughnessExceedProbability, kStepExceedProbability}) {
            expect_near(fast.layer(name), old.layer(name), 1e-7f, name);
        }
        expect_near(fast.layer(kGeometricLethalProbability), old.layer(kGeometricLethalProbability), 2.4e-7f,
                    kGeometricLethalProbability);
        expect_same_bits(fast.layer(kGeometricSafeCost), old.layer(kGeometricSafeCost), kGeometricSafeCost);
        int between = 0;  // the test means something only if many cells need the tail
        for (Eigen::Index i = 0; i < fast.layer(kStepExceedProbability).size(); ++i) {
            const float p = fast.layer(kStepExceedProbability).data()[i];
            between += p > 1e-6f && p < 1.0f - 1e-6f;
        }
        EXPECT_GT(between, 1000);
        // and the whole chain (uncertainty + fusion) within the stated 1e-6: the CVaR at alpha 0.9
        // divides a difference in P_lethal by 1 - alpha
        GridMap evidence = fast;
        add_counts(evidence, fusion_config(), true, seed);
        compute_risk(fast, evidence, fusion_config());
        reference::reference_risk(old, evidence, fusion_config());
        for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost}) {
            expect_near(fast.layer(name), old.layer(name), 1e-6f, name);
        }
    }
}

void expect_risk_equal(GridMap map, const GridMap& evidence, const RiskFusionConfig& config, const std::string& what) {
    GridMap old = map;
    compute_risk(map, evidence, config);
    reference::reference_risk(old, evidence, config);
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        expect_same_bits(map.layer(name), old.layer(name), what + " " + name);
    }
}

TEST(RiskSpeedEquivalence, RiskFusionEqualsTheOldImplementationBitForBit) {
    GridMap map = random_map(67, 59, 4);
    compute_geometric_uncertainty(map, GeometricUncertaintyConfig{});
    map.set(kGeometricLethalProbability, {5, 5}, 1.0f);  // lethal geometry, safe cost unknown
    map.set(kGeometricSafeCost, {5, 5}, NAN);
    RiskFusionConfig config = fusion_config();
    GridMap evidence = map;  // same storage order: the batched path for unseen cells
    add_counts(evidence, config, true, 5);
    expect_risk_equal(map, evidence, config, "batched");
    GridMap no_total = map;
    add_counts(no_total, config, false, 5);
    expect_risk_equal(map, no_total, config, "without total");
    config.lethal = 0.8;  // lethal classes below 1: the explicit safe sums
    config.cvar_alpha = 0.95;
    expect_risk_equal(map, evidence, config, "lethal 0.8");
    // an evidence map whose circular buffer starts elsewhere: moved there from 1.3 m away
    GridMap moved(map.geometry().length(), 0.1, map.center() + Eigen::Vector2d(1.3, -0.7));
    moved.move_to(map.center());
    ASSERT_NE(moved.storage_offset({0, 0}), map.storage_offset({0, 0}));
    add_counts(moved, fusion_config(), true, 6);
    expect_risk_equal(map, moved, fusion_config(), "moved evidence");
}

TEST(GaussianTail, WithinFourE8OfErfcEverywhere) {
    double worst = 0.0;
    for (int k = -90000; k <= 90000; ++k) {
        const float z = static_cast<float>(k * 1e-4);
        const double exact = 0.5 * std::erfc(static_cast<double>(z) / std::sqrt(2.0));
        const float got = gaussian_upper_tail(z);
        ASSERT_GE(got, 0.0f);
        ASSERT_LE(got, 1.0f);
        worst = std::max(worst, std::abs(got - exact));
    }
    EXPECT_LE(worst, 4e-8);
    EXPECT_FLOAT_EQ(gaussian_upper_tail(0.0f), 0.5f);
    EXPECT_NEAR(gaussian_upper_tail(1.0f), 0.158655254, 4e-8);  // 1 - Phi(1), by hand from tables
    EXPECT_TRUE(std::isnan(gaussian_upper_tail(NAN)));
}

}  // namespace
}  // namespace hybridtrav
