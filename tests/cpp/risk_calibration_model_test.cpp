// The risk fusion's calibration model in the core, against values worked out by hand: the prior
// per slope bin and the segmenter's confusion (compute_risk), and the errors for bad settings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "hybridtrav/class_counts.hpp"
#include "hybridtrav/geometric_uncertainty.hpp"
#include "hybridtrav/risk_fusion.hpp"

namespace hybridtrav {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Cells along x with P_g = 0 and no geometric cost, the given slopes; classes grass (0.1) and water (1).
GridMap flat_cells(const std::vector<float>& slopes) {
    GridMap map(Eigen::Vector2d(static_cast<double>(slopes.size()), 1.0), 1.0, Eigen::Vector2d(0.0, 0.0));
    map.add_layer("elevation", 0.0f);
    map.add_layer(kGeometricLethalProbability, 0.0f);
    map.add_layer(kGeometricSafeCost, 0.0f);
    map.add_layer("slope");
    for (int c = 0; c < map.cols(); ++c) map.set("slope", {0, c}, slopes[static_cast<std::size_t>(c)]);
    return map;
}

RiskFusionConfig grass_water_by_slope() {
    RiskFusionConfig config;
    config.class_ids = {3, 6};
    config.class_costs = {0.1, 1.0};
    config.prior = {0.8, 0.2};                         // pooled: where the slope is unknown
    config.slope_bin_edges = {1.0 / 64.0};             // level ground below 0.9 deg (a float edge) ...
    config.slope_priors = {{0.5, 0.5}, {1.0, 0.0}};    // ... is half water, steeper ground grass
    return config;
}

TEST(RiskSlopePrior, EachCellTakesItsSlopeBinsPrior) {
    GridMap map = flat_cells({0.0f, static_cast<float>(5.0 * kDeg), NAN, 1.0f / 64.0f});
    compute_risk(map, map, grass_water_by_slope());
    // unseen: P(traversable) = the bin's grass share; risk_cost 1 where water >= 1 - alpha = 0.1,
    // else the grass atom a * 0.1 = 0.05; an edge belongs to the bin above it (as np.digitize)
    const float traversable[] = {0.5f, 1.0f, 0.8f, 1.0f}, risk[] = {1.0f, 0.05f, 1.0f, 0.05f};
    for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(map.at(kTraversableProbability, {0, c}), traversable[c], 1e-6f) << c;
        EXPECT_NEAR(map.at(kRiskCost, {0, c}), risk[c], 1e-6f) << c;
    }
    map.add_layer(class_count_layer(3), 1.0f);  // seen once as grass: p = (1 + pi) / 2
    compute_risk(map, map, grass_water_by_slope());
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 0}), 0.75f, 1e-6f);  // water (0 + 0.5) / 2
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 1}), 1.0f, 1e-6f);
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 2}), 0.9f, 1e-6f);   // water (0 + 0.2) / 2
}

// The unseen cells priced in batches (with the projector's total) against every cell through the
// per-cell path (without it): the layers must be the same bits.
void expect_batched_equals_cell_by_cell(const std::vector<float>& slopes, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    GridMap batched = flat_cells(slopes);
    for (int c = 0; c < batched.cols(); ++c) {
        batched.set(kGeometricLethalProbability, {0, c}, unit(rng) < 0.05f ? NAN : 0.2f * unit(rng));
        batched.set(kGeometricSafeCost, {0, c}, unit(rng));
    }
    GridMap cell_by_cell = batched;
    GridMap evidence = batched;
    evidence.add_layer("semantic_evidence_total", 0.0f);
    compute_risk(batched, evidence, grass_water_by_slope());
    compute_risk(cell_by_cell, cell_by_cell, grass_water_by_slope());
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        for (int c = 0; c < batched.cols(); ++c) {
            const float a = batched.at(name, {0, c}), b = cell_by_cell.at(name, {0, c});
            EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << name << " " << c << ": " << a << " vs " << b;
        }
    }
}

TEST(RiskSlopePrior, BatchedUnseenCellsEqualTheCellByCellPathBitForBit) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<float> noisy(1000), smooth(1000);  // bins cell by cell (gathered) and in runs (in place)
    for (float& s : noisy) s = unit(rng) < 0.1f ? NAN : static_cast<float>(unit(rng) * 4.0 * kDeg);
    for (std::size_t i = 0; i < smooth.size(); ++i) smooth[i] = (i / 70) % 3 == 2 ? NAN : static_cast<float>((i / 70) % 2) * 0.1f;
    expect_batched_equals_cell_by_cell(noisy, 5);
    expect_batched_equals_cell_by_cell(smooth, 6);
}

TEST(RiskConfusion, BatchedSeenCellsEqualTheCellByCellPathBitForBit) {
    // Counts on runs of cells (some zero, some unknown), a confusion matrix: the seen cells read in
    // batches (with the projector's total) against each cell reading its own (without it).
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<float> slopes(300);
    for (float& s : slopes) s = static_cast<float>(unit(rng) * 4.0 * kDeg);
    GridMap batched = flat_cells(slopes);
    batched.add_layer(class_count_layer(3), NAN);
    batched.add_layer(class_count_layer(6), NAN);
    batched.add_layer("semantic_evidence_total", 0.0f);
    for (int c = 0; c < batched.cols(); ++c) {
        batched.set(kGeometricLethalProbability, {0, c}, 0.3f * unit(rng));
        if ((c / 50) % 2 == 1) continue;  // runs of seen and unseen cells
        const float grass = unit(rng) < 0.2f ? 0.0f : 3.0f * unit(rng), water = unit(rng) < 0.1f ? NAN : unit(rng);
        batched.set(class_count_layer(3), {0, c}, grass);
        batched.set(class_count_layer(6), {0, c}, water);
        batched.set("semantic_evidence_total", {0, c}, grass + (water == water ? water : 0.0f));
    }
    GridMap cell_by_cell = batched;
    cell_by_cell.remove_layer("semantic_evidence_total");
    RiskFusionConfig config = grass_water_by_slope();
    config.confusion = {{0.7, 0.3}, {0.2, 0.8}};
    config.cvar_alpha = 0.5;  // a tail of 0.5, past the water mass: the CVaR reads the grass atom
    compute_risk(batched, batched, config);
    compute_risk(cell_by_cell, cell_by_cell, config);
    int seen = 0;
    for (const char* name : {kTraversableProbability, kExpectedCost, kRiskCost, kSemanticExpectedCost, kSemanticCostStd}) {
        for (int c = 0; c < batched.cols(); ++c) {
            const float a = batched.at(name, {0, c}), b = cell_by_cell.at(name, {0, c});
            EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << name << " " << c << ": " << a << " vs " << b;
            seen += std::string(name) == kTraversableProbability && (c / 50) % 2 == 0 && a > 0.0f ? 1 : 0;
        }
    }
    EXPECT_GT(seen, 100);  // the seen cells were priced (not all unknown)
}

TEST(RiskConfusion, CountsAreReadAsTheTrueClasses) {
    // The network's "grass" is water half of the time: a cell seen once as grass, prior all grass,
    // p(water) = (0.5 + 0) / (1 + 1) = 0.25; expected cost 0.25 + 0.75 * a * 0.1 = 0.2875.
    GridMap map = flat_cells({static_cast<float>(5.0 * kDeg)});
    map.add_layer(class_count_layer(3), 1.0f);
    RiskFusionConfig config;
    config.class_ids = {3, 6};
    config.class_costs = {0.1, 1.0};
    config.prior = {1.0, 0.0};
    config.confusion = {{0.5, 0.5}, {0.0, 1.0}};
    compute_risk(map, map, config);
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 0}), 0.75f, 1e-6f);
    EXPECT_NEAR(map.at(kExpectedCost, {0, 0}), 0.2875f, 1e-6f);
    EXPECT_FLOAT_EQ(map.at(kRiskCost, {0, 0}), 1.0f);
    config.lethal = 0.5;  // the safe classes' sums taken explicitly: the same numbers
    compute_risk(map, map, config);
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 0}), 0.75f, 1e-6f);
    EXPECT_NEAR(map.at(kExpectedCost, {0, 0}), 0.2875f, 1e-6f);
    config.confusion.clear();  // without it the cell is grass for sure
    compute_risk(map, map, config);
    EXPECT_NEAR(map.at(kTraversableProbability, {0, 0}), 1.0f, 1e-6f);
}

// The message of the std::invalid_argument that `config` raises (empty: none).
std::string refusal(const RiskFusionConfig& config, GridMap map = flat_cells({0.0f})) {
    try {
        compute_risk(map, map, config);
    } catch (const std::invalid_argument& error) {
        return error.what();
    }
    return "";
}

TEST(RiskCalibrationModel, BadSettingsAreRefusedNamingTheProblem) {
    const auto expect_refused = [](const RiskFusionConfig& config, const char* words) {
        const std::string message = refusal(config);
        EXPECT_NE(message.find(words), std::string::npos) << "expected '" << words << "' in: '" << message << "'";
    };
    RiskFusionConfig c = grass_water_by_slope();
    c.slope_priors.push_back({1.0, 0.0});
    expect_refused(c, "1 slope_bin_edges make 2 bins, but there are 3 slope_priors");
    c = grass_water_by_slope();
    c.slope_priors[1] = {0.7, 0.0};
    expect_refused(c, "slope_priors[1] must sum to 1");
    c = grass_water_by_slope();
    c.slope_priors[0] = {0.5};
    expect_refused(c, "slope_priors[0] must have one value per class");
    c = grass_water_by_slope();
    c.slope_bin_edges = {2.0};
    expect_refused(c, "slope_bin_edges must lie in (0, pi/2]");
    c = grass_water_by_slope();
    c.slope_bin_edges = {0.2, 0.1};
    c.slope_priors.push_back({1.0, 0.0});
    expect_refused(c, "ascending");
    c = grass_water_by_slope();
    c.confusion = {{1.0, 0.0}};
    expect_refused(c, "confusion must be 2 x 2");
    c.confusion = {{1.0, 0.0}, {1.0}};
    expect_refused(c, "confusion row 1 (class 6) must have 2 entries");
    c.confusion = {{0.6, 0.6}, {0.0, 1.0}};
    expect_refused(c, "confusion row 0 (class 3) must sum to 1, it sums to 1.2");
    c.confusion = {{static_cast<double>(NAN), 1.0}, {0.0, 1.0}};
    expect_refused(c, "confusion row 0 (class 3) must be finite and >= 0");
    c.confusion = {{-0.5, 1.5}, {0.0, 1.0}};
    expect_refused(c, "must be finite and >= 0");
    GridMap no_slope(Eigen::Vector2d(1.0, 1.0), 1.0, Eigen::Vector2d(0.0, 0.0));
    for (const char* name : {"elevation", kGeometricLethalProbability, kGeometricSafeCost}) no_slope.add_layer(name, 0.0f);
    EXPECT_NE(refusal(grass_water_by_slope(), no_slope).find("'slope'"), std::string::npos);
    EXPECT_EQ(refusal(grass_water_by_slope()), "");  // and the good one passes
}

}  // namespace
}  // namespace hybridtrav
