// SemanticProjector: cells projected by hand, the wall occlusion test, class fusion, refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "hybridtrav/class_fusion.hpp"
#include "hybridtrav/semantic_projector.hpp"

using namespace hybridtrav;

namespace {

constexpr std::uint8_t kGrass = 3, kSky = 7, kFence = 18, kBush = 19, kPuddle = 31;

PinholeCamera test_camera() {
    Eigen::Matrix3d K;
    K << 100, 0, 50, 0, 100, 50, 0, 0, 1;
    return PinholeCamera(K, 101, 101);
}

/// Camera at (0, 0, height) in the map, looking along +x (optical z = map x, x = -map y, y = -map z).
Eigen::Isometry3d looking_along_x(double height) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
    T.translation() = -T.linear() * Eigen::Vector3d(0, 0, height);
    return T;
}

std::array<float, 256> costs() {
    std::array<float, 256> c;
    c.fill(NAN);
    c[kGrass] = 0.1f;
    c[kFence] = 1.0f;
    c[kBush] = 0.8f;
    c[kPuddle] = 0.5f;
    return c;
}

std::array<bool, 256> no_update() {
    std::array<bool, 256> n{};
    n[0] = n[kSky] = true;
    return n;
}

float cell(const GridMap& map, const std::string& layer, double x, double y) {
    const auto index = index_of(map.geometry(), {x, y});
    if (!index) throw std::logic_error("test asks for a cell outside the map");
    return map.at(layer, *index);
}

}  // namespace

TEST(SemanticProjector, CellsLandOnHandComputedPixels) {
    GridMap map({7, 5}, 1.0, {3, 0});  // cell centres x = 0..6, y = -2..2
    map.add_layer("elevation", 0.0f);
    std::vector<std::uint8_t> mask(101 * 101, kGrass);
    // Cell (4, 0, 0): camera point (0, 1, 4) -> u = 50, v = 100 / 4 + 50 = 75.
    mask[75 * 101 + 50] = kBush;
    // Cell (2, 1, 0): camera point (-1, 1, 2) -> u = -100 / 2 + 50 = 0, v = 100 / 2 + 50 = 100.
    mask[100 * 101 + 0] = kPuddle;
    // Cell (5, -1, 0.5): camera point (1, 0.5, 5) -> u = 70, v = 60.
    map.set("elevation", *index_of(map.geometry(), {5, -1}), 0.5f);
    mask[60 * 101 + 70] = kFence;
    SemanticProjectorConfig config;
    config.occlusion = false;  // a bare projection test
    SemanticProjector projector(test_camera(), costs(), no_update(), config);
    const ProjectionStats stats = projector.update(map, mask.data(), 101, 101, looking_along_x(1.0));
    EXPECT_EQ(cell(map, "semantic_class", 4, 0), kBush);
    EXPECT_FLOAT_EQ(cell(map, "semantic_cost", 4, 0), 0.8f);
    EXPECT_EQ(cell(map, "semantic_class", 2, 1), kPuddle);
    EXPECT_EQ(cell(map, "semantic_class", 5, -1), kFence);
    EXPECT_EQ(cell(map, "semantic_class", 3, 0), kGrass);
    EXPECT_FLOAT_EQ(cell(map, "semantic_confidence", 3, 0), 1.0f);
    // x = 0 is in the camera plane (skipped); (1, -2) projects to u = 250 (outside): neither is labelled.
    EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 0, 0)));
    EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 1, -2)));
    EXPECT_EQ(stats.known_cells, 35u);
    EXPECT_EQ(stats.updated, stats.in_view);
}

namespace {

/// What a camera at height 1 looking along +x sees in image row v: a wall of `wall_height` across
/// x in [5, 5.2), flat grass elsewhere, sky above.
std::vector<std::uint8_t> wall_scene_mask(double wall_height) {
    std::vector<std::uint8_t> mask(101 * 101);
    for (int v = 0; v < 101; ++v) {
        const double down = (v - 50) / 100.0;  // the ray drops this much per metre forward
        const double height_at_wall = 1.0 - 5.0 * down;
        const std::uint8_t id = (height_at_wall >= 0 && height_at_wall <= wall_height) ? kFence
                                : down > 0                                              ? kGrass
                                                                                        : kSky;
        for (int u = 0; u < 101; ++u) mask[v * 101 + u] = id;
    }
    return mask;
}

GridMap wall_scene_map(float wall_height) {
    GridMap map({16, 8}, 0.1, {8, 0});  // cell centres x = 0.1 .. 16.0, y = -3.9 .. 4.0
    map.add_layer("elevation", 0.0f);
    for (int r = 0; r < map.rows(); ++r) {
        for (int c = 0; c < map.cols(); ++c) {
            const double x = position_of(map.geometry(), {r, c}).x();
            if (x > 4.99 && x < 5.19) map.set("elevation", {r, c}, wall_height);
        }
    }
    return map;
}

}  // namespace

TEST(SemanticProjector, WallHidesTheGrassBehindIt) {
    GridMap map = wall_scene_map(2.0f);
    const auto mask = wall_scene_mask(2.0);
    SemanticProjector projector(test_camera(), costs(), no_update());
    const ProjectionStats stats = projector.update(map, mask.data(), 101, 101, looking_along_x(1.0));
    for (int k = 20; k <= 45; ++k) EXPECT_EQ(cell(map, "semantic_class", 0.1 * k, 0.0), kGrass) << k;
    EXPECT_EQ(cell(map, "semantic_class", 5.0, 0.0), kFence);
    EXPECT_EQ(cell(map, "semantic_class", 5.1, -1.0), kFence);
    for (int k = 55; k <= 160; ++k) {
        EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 0.1 * k, 0.0))) << k;
        EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 0.1 * k, 1.0))) << k;
    }
    EXPECT_GT(stats.occluded, 0u);

    // Without the occlusion test (the paper), the grass behind the wall takes the wall's label.
    GridMap naive = wall_scene_map(2.0f);
    SemanticProjectorConfig config;
    config.occlusion = false;
    SemanticProjector(test_camera(), costs(), no_update(), config).update(naive, mask.data(), 101, 101, looking_along_x(1.0));
    EXPECT_EQ(cell(naive, "semantic_class", 8.0, 0.0), kFence);
}

TEST(SemanticProjector, LowWallShadowEndsWhereTheRayClearsIt) {
    // A 0.5 m wall at x = 5 seen from 1 m: the ray over its top meets the ground at x = 10.
    GridMap map = wall_scene_map(0.5f);
    const auto mask = wall_scene_mask(0.5);
    SemanticProjector projector(test_camera(), costs(), no_update());
    projector.update(map, mask.data(), 101, 101, looking_along_x(1.0));
    for (int k = 55; k <= 95; ++k) EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 0.1 * k, 0.0))) << k;
    // x = 10.5 still falls in pixel row 60, which the wall's top edge (at x = 4.95) covers.
    for (int k = 106; k <= 160; ++k) EXPECT_EQ(cell(map, "semantic_class", 0.1 * k, 0.0), kGrass) << k;
}

TEST(SemanticProjector, FlatGroundAtGrazingAnglesIsNotSelfOccluded) {
    // 40 m x 40 m at 0.1 m, camera 1.8 m up, pitched 10 degrees down: all of the ground it sees is visible.
    GridMap map({40, 40}, 0.1, {0, 0});
    map.add_layer("elevation", 0.0f);
    Eigen::Matrix3d K;
    K << 468, 0, 319.5, 0, 468, 199.5, 0, 0, 1;
    const PinholeCamera camera(K, 640, 400);
    Eigen::Isometry3d T = looking_along_x(1.8);
    T.linear() = Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix() * T.linear();
    T.translation() = -T.linear() * Eigen::Vector3d(0, 0, 1.8);
    std::vector<std::uint8_t> mask(640 * 400, kGrass);
    SemanticProjector projector(camera, costs(), no_update());
    const ProjectionStats stats = projector.update(map, mask.data(), 640, 400, T);
    EXPECT_GT(stats.in_view, 10000u);
    EXPECT_LT(static_cast<double>(stats.occluded), 0.005 * stats.in_view);
}

TEST(ClassFusion, HandComputedEvidence) {
    ClassEvidence e;
    fuse_observation(e, kGrass, 0.5f);
    EXPECT_EQ(e.best_class, kGrass);
    EXPECT_FLOAT_EQ(e.confidence(), 1.0f);
    fuse_observation(e, kGrass, 0.5f);  // best 1.5, total 1.5
    fuse_observation(e, kBush, 0.5f);   // grass 0.75, bush 1, total 1.75: bush leads
    EXPECT_EQ(e.best_class, kBush);
    EXPECT_EQ(e.second_class, kGrass);
    EXPECT_FLOAT_EQ(e.best, 1.0f);
    EXPECT_FLOAT_EQ(e.second, 0.75f);
    EXPECT_FLOAT_EQ(e.confidence(), 1.0f / 1.75f);
    fuse_observation(e, kPuddle, 0.5f);  // bush 0.5, puddle replaces grass with 1 and leads
    EXPECT_EQ(e.best_class, kPuddle);
    EXPECT_EQ(e.second_class, kBush);
    EXPECT_FLOAT_EQ(e.total, 1.875f);
}

TEST(ClassFusion, OneWrongFrameDoesNotFlipALongHistory) {
    ClassEvidence e;
    for (int i = 0; i < 50; ++i) fuse_observation(e, kGrass, 0.9f);
    fuse_observation(e, kBush, 0.9f);
    EXPECT_EQ(e.best_class, kGrass);
    // A real change wins on the 7th consecutive frame: 10 * 0.9^n < 10 * (1 - 0.9^n) from n = 7.
    ClassEvidence f;
    for (int i = 0; i < 200; ++i) fuse_observation(f, kGrass, 0.9f);
    int frames = 0;
    while (f.best_class == kGrass && frames < 100) {
        fuse_observation(f, kBush, 0.9f);
        ++frames;
    }
    EXPECT_EQ(frames, 7);
}

TEST(SemanticProjector, RefusesBadInput) {
    GridMap map({7, 5}, 1.0, {3, 0});
    std::vector<std::uint8_t> mask(101 * 101, kGrass);
    SemanticProjector projector(test_camera(), costs(), no_update());
    EXPECT_THROW(projector.update(map, mask.data(), 101, 101, looking_along_x(1)), std::invalid_argument);  // no elevation
    map.add_layer("elevation", 0.0f);
    EXPECT_THROW(projector.update(map, mask.data(), 100, 101, looking_along_x(1)), std::invalid_argument);  // size
    mask[5] = 200;  // an id with no cost
    EXPECT_THROW(projector.update(map, mask.data(), 101, 101, looking_along_x(1)), std::invalid_argument);
    EXPECT_FALSE(map.has_layer("semantic_class"));  // nothing written
    auto bad = costs();
    bad[kGrass] = 1.5f;
    EXPECT_THROW(SemanticProjector(test_camera(), bad, no_update()), std::invalid_argument);
    auto both = costs();
    both[kSky] = 0.0f;
    EXPECT_THROW(SemanticProjector(test_camera(), both, no_update()), std::invalid_argument);
    SemanticProjectorConfig config;
    config.evidence_decay = 0.0;
    EXPECT_THROW(SemanticProjector(test_camera(), costs(), no_update(), config), std::invalid_argument);
}

TEST(SemanticProjector, SkyNeverUpdatesACell) {
    GridMap map({7, 5}, 1.0, {3, 0});
    map.add_layer("elevation", 0.0f);
    std::vector<std::uint8_t> mask(101 * 101, kSky);
    SemanticProjector projector(test_camera(), costs(), no_update());
    const ProjectionStats stats = projector.update(map, mask.data(), 101, 101, looking_along_x(1.0));
    EXPECT_GT(stats.in_view, 0u);
    EXPECT_EQ(stats.updated, 0u);
    EXPECT_EQ(stats.no_update + stats.occluded, stats.in_view);
    EXPECT_TRUE(std::isnan(cell(map, "semantic_class", 3, 0)));
}

TEST(DepthBuffer, SplatCoversPixelCentresInsideTheRectangleAndClips) {
    DepthBuffer buffer(4, 3);
    buffer.clear();
    // Pixel centres u = 1, 2 and v = 0, 1 lie inside [0.6, 2.4] x [-0.3, 1.2]; pixel (3, 2) always.
    buffer.splat(0.6, 2.4, -0.3, 1.2, 5.0f, 2 * 4 + 3);
    const float inf = DepthBuffer::kEmpty;
    const std::vector<float> expected = {inf, 5, 5, inf, inf, 5, 5, inf, inf, inf, inf, 5};
    EXPECT_EQ(buffer.data(), expected);
    buffer.splat(-100, 100, -100, 100, 7.0f, 0);  // far away rectangle clipped to the image; keeps the minimum
    EXPECT_FLOAT_EQ(buffer.at(1), 5.0f);
    EXPECT_FLOAT_EQ(buffer.at(0), 7.0f);
    EXPECT_FLOAT_EQ(buffer.at(11), 5.0f);
    buffer.splat(1.0, 0.0, 1.0, 0.0, 1.0f, 6);  // empty rectangle: only its own pixel
    EXPECT_FLOAT_EQ(buffer.at(6), 1.0f);
    EXPECT_FLOAT_EQ(buffer.at(5), 5.0f);
}
