// GlobalMap: cells that leave the window come back identical, far from the origin too; NaN never
// overwrites; extracts across tile borders; RAM bound with spill; save/load; bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "global_map_test_support.hpp"
#include "hybridtrav/global_map.hpp"

using hybridtrav::GlobalMap;
using hybridtrav::GlobalMapConfig;
using hybridtrav::GridMap;
using hybridtrav::LatticeIndex;
using namespace global_map_test;

namespace {

const std::vector<std::string> kLayers{"elevation", "variance"};

GlobalMapConfig config(double resolution, int tile_size, std::size_t max_ram_bytes = 1u << 30) {
    GlobalMapConfig c;
    c.resolution = resolution;
    c.tile_size = tile_size;
    c.max_ram_bytes = max_ram_bytes;
    return c;
}

}  // namespace

TEST(GlobalMap, CellsThatMoveOutAndBackAreIdentical) {
    GridMap window({8.0, 6.0}, 0.5, {1.3, -0.4});  // 16 x 12 cells, tiles of 5 cells: borders everywhere
    fill_by_index(window, kLayers);
    const GridMap original = window;
    GlobalMap map(config(0.5, 5));
    map.absorb(window, kLayers);
    window.move_to({100.0, 0.0});  // every cell leaves the window
    ASSERT_TRUE(std::isnan(window.at("elevation", {0, 0})));
    map.absorb(window, kLayers);   // all unknown: changes nothing
    window.move_to({1.3, -0.4});   // back, still unknown in the window
    EXPECT_TRUE(std::isnan(window.at("elevation", {3, 3})));
    map.absorb(window, kLayers);   // the unknown window over the stored cells erases nothing
    const GridMap back = map.extract(original.center(), original.length());
    EXPECT_TRUE(same_cells(back, original, kLayers));
    EXPECT_EQ(map.layer_names(), kLayers);
}

TEST(GlobalMap, TenKilometresFromTheOriginIsExact) {
    // 0.05 m cells 10 km out: lattice index 200,000; positions there carry rounding, indices do not.
    const Eigen::Vector2d far(10000.013, -9999.962);
    GridMap window({6.0, 4.0}, 0.05, far);
    fill_by_index(window, kLayers);
    GlobalMap map(config(0.05, 64));
    map.absorb(window, kLayers);
    window.move_to({0.0, 0.0});
    map.absorb(window, kLayers);
    const GridMap back = map.extract(far, {6.0, 4.0});
    // Centre at 200000.26 cells, 120 cells wide: the first cell is floor(200000.26 - 59.5 + 0.5).
    EXPECT_EQ(back.geometry().origin.x, 199941);
    GridMap expected({6.0, 4.0}, 0.05, far);
    fill_by_index(expected, kLayers);
    EXPECT_TRUE(same_cells(back, expected, kLayers));
    const auto bounds = map.bounds();
    ASSERT_TRUE(bounds.has_value());
    EXPECT_NEAR(bounds->first.x(), (199941 - 0.5) * 0.05, 1e-9);
    EXPECT_TRUE(same_cells(map.extract_known(), expected, kLayers));
}

TEST(GlobalMap, UnknownNeverOverwritesAndTheLatestKnownWins) {
    GridMap window({2.0, 2.0}, 1.0, {0.5, 0.5});  // cells (0..1, 0..1)
    window.add_layer("elevation", 1.0f);
    GlobalMap map(config(1.0, 4));
    map.absorb(window);
    window.set("elevation", {0, 0}, std::numeric_limits<float>::quiet_NaN());
    window.set("elevation", {0, 1}, 2.0f);
    window.set("elevation", {1, 0}, std::numeric_limits<float>::infinity());
    map.absorb(window);
    const GridMap out = map.extract({0.5, 0.5}, {2.0, 2.0});
    EXPECT_EQ(out.at("elevation", {0, 0}), 1.0f);  // NaN in the window: kept
    EXPECT_EQ(out.at("elevation", {0, 1}), 2.0f);  // latest known value wins
    EXPECT_EQ(out.at("elevation", {1, 0}), std::numeric_limits<float>::infinity());
    EXPECT_EQ(out.at("elevation", {1, 1}), 1.0f);
}

TEST(GlobalMap, ExtractAcrossTileBordersEqualsTheSource) {
    GridMap window({9.0, 7.0}, 1.0, {-2.0, 3.0});  // 9 x 7 cells, origin (-6, 0)
    fill_by_index(window, kLayers);
    GlobalMap map(config(1.0, 4));  // tiles split the window at x = -4, 0, 4 and y = 4
    map.absorb(window, kLayers);
    EXPECT_EQ(map.store().tile_count(), 3u * 2u);
    // Cells x -8..-4, y 3..8: partly outside the window, across the tile borders x = -4 and y = 4.
    const GridMap out = map.extract({-6.0, 5.0}, {5.0, 6.0});
    ASSERT_EQ(out.geometry().origin.x, -8);
    ASSERT_EQ(out.geometry().origin.y, 3);
    for (int r = 0; r < out.rows(); ++r) {
        for (int c = 0; c < out.cols(); ++c) {
            const LatticeIndex cell{out.geometry().origin.x + c, out.geometry().origin.y + r};
            const bool inside = cell.x >= -6 && cell.x <= 2 && cell.y >= 0 && cell.y <= 6;
            for (std::size_t k = 0; k < kLayers.size(); ++k) {
                const float value = out.at(kLayers[k], {r, c});
                if (inside) {
                    EXPECT_EQ(value, cell_value(cell, static_cast<int>(k))) << "cell " << cell.x << ", " << cell.y;
                } else {
                    EXPECT_TRUE(std::isnan(value)) << "cell " << cell.x << ", " << cell.y;
                }
            }
        }
    }
    ASSERT_TRUE(map.known_cells().has_value());
    EXPECT_EQ(map.known_cells()->min.x, -6);
    EXPECT_EQ(map.known_cells()->max.y, 6);
    EXPECT_TRUE(same_cells(map.extract_known(), window, kLayers));
}

TEST(GlobalMap, AMovedWindowIsReadInLogicalOrder) {
    GridMap window({6.0, 5.0}, 1.0, {0.0, 0.0});
    window.add_layer("elevation");
    window.move_to({2.0, -1.0});  // rotated buffers: storage order differs from logical order
    ASSERT_FALSE(window.is_normalized());
    fill_by_index(window, {"elevation"});
    GlobalMap map(config(1.0, 3));
    map.absorb(window);
    GridMap expected = window;
    expected.normalize();
    EXPECT_TRUE(same_cells(map.extract(window.center(), window.length()), expected, {"elevation"}));
}

TEST(GlobalMap, RamBoundIsRespectedAndSpilledTilesComeBackIdentical) {
    const int tile = 16;
    const std::size_t tile_bytes = hybridtrav::Tile(tile).bytes() + 2 * tile * tile * sizeof(float) + 64;
    const std::size_t budget = 24 * tile_bytes;  // more than one window (at most 5 x 4 tiles): no thrashing
    GlobalMap bounded(config(0.1, tile, budget));
    GlobalMap reference(config(0.1, tile));
    GridMap window({6.4, 4.8}, 0.1, {0.0, 0.0});
    for (int step = 0; step <= 60; ++step) {  // a 60 m drive along x with a slow sway in y
        window.move_to({1.0 * step, 3.0 * std::sin(0.2 * step)});
        fill_by_index(window, kLayers);
        bounded.absorb(window, kLayers);
        reference.absorb(window, kLayers);
        EXPECT_LE(bounded.store().ram_bytes(), budget + tile_bytes) << "step " << step;
    }
    EXPECT_GT(bounded.store().spill_writes(), 0u);
    EXPECT_GT(bounded.store().tile_count(), 6u * 10u);
    EXPECT_LT(bounded.store().ram_tile_count(), bounded.store().tile_count());
    EXPECT_TRUE(std::filesystem::is_directory(bounded.store().spill_folder()));
    const GridMap all = bounded.extract_known();
    EXPECT_GT(bounded.store().disk_reads(), 0u);
    EXPECT_TRUE(same_cells(all, reference.extract_known(), kLayers));
    EXPECT_LE(bounded.store().ram_bytes(), budget + tile_bytes);
}

TEST(GlobalMap, SpillFolderIsRemovedWithTheMap) {
    std::filesystem::path spill;
    {
        GlobalMap map(config(1.0, 2, 1));  // budget below one tile: one tile in RAM at a time
        GridMap window({8.0, 8.0}, 1.0, {0.0, 0.0});
        fill_by_index(window, {"elevation"});
        map.absorb(window);
        spill = map.store().spill_folder();
        EXPECT_EQ(map.store().ram_tile_count(), 1u);
        EXPECT_TRUE(same_cells(map.extract({0.0, 0.0}, {8.0, 8.0}), window, {"elevation"}));
    }
    EXPECT_FALSE(spill.empty());
    EXPECT_FALSE(std::filesystem::exists(spill));
}

TEST(GlobalMap, SaveAndLoadRoundTripIsIdentical) {
    ScratchFolder folder("save_load");
    GlobalMap map(config(0.2, 8, 20000));  // small budget: some tiles are spilled when saved
    GridMap window({6.0, 4.0}, 0.2, {-50.0, 20.0});
    for (int step = 0; step < 10; ++step) {
        window.move_to({-50.0 + 1.5 * step, 20.0 - 0.7 * step});
        fill_by_index(window, kLayers);
        map.absorb(window, kLayers);
    }
    ASSERT_GT(map.store().spill_writes(), 0u);
    map.save(folder.path());
    GlobalMap loaded = GlobalMap::load(folder.path(), 30000);
    EXPECT_EQ(loaded.resolution(), 0.2);
    EXPECT_EQ(loaded.tile_size(), 8);
    EXPECT_EQ(loaded.layer_names(), kLayers);
    EXPECT_EQ(loaded.store().tile_count(), map.store().tile_count());
    EXPECT_EQ(loaded.store().ram_tile_count(), 0u);  // lazy: nothing read yet
    ASSERT_TRUE(loaded.known_cells().has_value());
    EXPECT_EQ(loaded.known_cells()->min.x, map.known_cells()->min.x);
    EXPECT_EQ(loaded.known_cells()->max.y, map.known_cells()->max.y);
    EXPECT_TRUE(same_cells(loaded.extract_known(), map.extract_known(), kLayers));
    // Saving the loaded map again (some tiles still only in the folder) round-trips too.
    ScratchFolder again("save_again");
    loaded.save(again.path());
    EXPECT_TRUE(same_cells(GlobalMap::load(again.path()).extract_known(), map.extract_known(), kLayers));
}

TEST(GlobalMap, BadInputIsRefusedWithAClearMessage) {
    EXPECT_THROW(GlobalMap(config(0.0, 8)), std::invalid_argument);
    EXPECT_THROW(GlobalMap(config(0.1, 0)), std::invalid_argument);
    GlobalMap map(config(0.1, 8));
    GridMap coarse({2.0, 2.0}, 0.5, {0.0, 0.0});
    coarse.add_layer("elevation");
    EXPECT_NE(invalid_argument_message([&] { map.absorb(coarse); }).find("resolution 0.1"), std::string::npos);
    GridMap window({2.0, 2.0}, 0.1, {0.0, 0.0});
    window.add_layer("elevation");
    EXPECT_NE(invalid_argument_message([&] { map.absorb(window, {"slope"}); }).find("no layer 'slope'"),
              std::string::npos);
    map.absorb(window);
    EXPECT_NE(invalid_argument_message([&] { map.extract({0, 0}, {1, 1}, {"cost"}); }).find("'elevation'"),
              std::string::npos);
    EXPECT_THROW(map.extract({0, 0}, {0.25, 1.0}), std::invalid_argument);  // not a multiple of 0.1
    EXPECT_THROW(GlobalMap(config(0.1, 8)).extract_known(), std::invalid_argument);
    EXPECT_FALSE(GlobalMap(config(0.1, 8)).bounds().has_value());
    EXPECT_FALSE(map.bounds().has_value());  // absorbed only unknown cells
}
