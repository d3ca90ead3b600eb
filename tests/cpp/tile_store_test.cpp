// TileStore: least recently used tiles are spilled first, spilled tiles come back bit for bit, clean
// tiles are not written again, layer names are checked.
#include <gtest/gtest.h>

#include <cmath>

#include <string>
#include "hybridtrav/tile_store.hpp"

using hybridtrav::Tile;
using hybridtrav::TileKey;
using hybridtrav::TileStore;
using hybridtrav::TileStoreConfig;

namespace {

/// A store whose budget holds exactly `tiles` tiles of 4 x 4 cells with one layer.
TileStore store_for(int tiles) {
    Tile probe(4);
    probe.layer(0);
    TileStoreConfig config;
    config.resolution = 0.5;
    config.tile_size = 4;
    config.max_ram_bytes = static_cast<std::size_t>(tiles) * probe.bytes();
    return TileStore(config);
}

void write(TileStore& store, const TileKey& key, float value) {
    float* cells = store.get_or_create(key).layer(store.layer_index("elevation"));
    for (int i = 0; i < 16; ++i) cells[i] = value + static_cast<float>(i);
}

}  // namespace

TEST(TileStore, TheLeastRecentlyUsedTileIsSpilledFirst) {
    TileStore store = store_for(2);
    const TileKey a{0, 0}, b{1, 0}, c{-1, 5};
    write(store, a, 100.0f);
    write(store, b, 200.0f);
    EXPECT_EQ(store.ram_tile_count(), 2u);
    ASSERT_NE(store.find(a), nullptr);  // a is now more recent than b
    write(store, c, 300.0f);            // over budget: b goes, not a
    EXPECT_EQ(store.spill_writes(), 1u);
    EXPECT_EQ(store.ram_tile_count(), 2u);
    EXPECT_EQ(store.tile_count(), 3u);
    store.find(a);
    EXPECT_EQ(store.disk_reads(), 0u);  // a was still in RAM
    const Tile* back = store.find(b);   // read back from the spill folder
    EXPECT_EQ(store.disk_reads(), 1u);
    ASSERT_NE(back, nullptr);
    const float* cells = back->find_layer(0);
    ASSERT_NE(cells, nullptr);
    for (int i = 0; i < 16; ++i) EXPECT_EQ(cells[i], 200.0f + static_cast<float>(i));
    EXPECT_EQ(store.find({7, 7}), nullptr);
}

TEST(TileStore, ATileReadButNotChangedIsNotWrittenAgain) {
    TileStore store = store_for(1);
    write(store, {0, 0}, 1.0f);
    write(store, {0, 1}, 2.0f);  // spills (0, 0)
    EXPECT_EQ(store.spill_writes(), 1u);
    store.find({0, 0});  // reads (0, 0) back, spills the changed (0, 1)
    EXPECT_EQ(store.spill_writes(), 2u);
    store.find({0, 1});  // (0, 0) is unchanged since it was read: dropped, not written
    EXPECT_EQ(store.spill_writes(), 2u);
    EXPECT_EQ(store.disk_reads(), 2u);
    EXPECT_EQ(store.find({0, 0})->find_layer(0)[15], 16.0f);
}

TEST(TileStore, TheTileInUseStaysEvenWhenItAloneExceedsTheBudget) {
    TileStoreConfig config;
    config.tile_size = 8;
    config.max_ram_bytes = 1;
    TileStore store(config);
    write(store, {3, 3}, 0.0f);
    EXPECT_EQ(store.ram_tile_count(), 1u);
    EXPECT_EQ(store.spill_writes(), 0u);
    EXPECT_GT(store.ram_bytes(), config.max_ram_bytes);
}

TEST(TileStore, LayerNamesAreCheckedAndNumberedInOrder) {
    TileStore store = store_for(4);
    EXPECT_EQ(store.layer_index("elevation"), 0);
    EXPECT_EQ(store.layer_index("cost"), 1);
    EXPECT_EQ(store.layer_index("elevation"), 0);
    EXPECT_EQ(store.find_layer("cost"), 1);
    EXPECT_FALSE(store.find_layer("slope").has_value());
    EXPECT_THROW(store.layer_index(""), std::invalid_argument);
    EXPECT_THROW(store.layer_index("two\nlines"), std::invalid_argument);
    EXPECT_THROW(store.layer_index(std::string(256, 'x')), std::invalid_argument);
    TileStoreConfig bad;
    bad.resolution = std::nan("");
    EXPECT_THROW(TileStore{bad}, std::invalid_argument);
}
