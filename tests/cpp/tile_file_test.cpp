// Tile files and saved folders: exact round trip, and every kind of damage refused with a message
// naming the file (never a crash or a silently wrong map).
#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "global_map_test_support.hpp"
#include "hybridtrav/global_map.hpp"
#include "hybridtrav/tile_file.hpp"

using hybridtrav::GlobalMap;
using hybridtrav::GlobalMapConfig;
using hybridtrav::GridMap;
using hybridtrav::Tile;
using hybridtrav::TileKey;
using namespace global_map_test;

namespace {

std::vector<unsigned char> read_all(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

/// A saved 3 x 3-tile map (8 x 8 cells from -3 to 4, tile size 4 at 1 m) with layers elevation and variance.
std::filesystem::path save_small_map(const ScratchFolder& folder) {
    GlobalMapConfig config;
    config.resolution = 1.0;
    config.tile_size = 4;
    GlobalMap map(config);
    GridMap window({8.0, 8.0}, 1.0, {0.0, 0.0});
    fill_by_index(window, {"elevation", "variance"});
    map.absorb(window);
    map.save(folder.path());
    return folder.path();
}

}  // namespace

TEST(TileFile, RoundTripIsBitExact) {
    ScratchFolder folder("tile_round_trip");
    Tile tile(3);
    float* cells = tile.layer(1);  // layer 0 never written: not stored
    for (int i = 0; i < 9; ++i) cells[i] = i == 4 ? std::numeric_limits<float>::quiet_NaN() : -1.5f * i;
    const auto path = folder.path() / hybridtrav::tile_file_name({-7, 12});
    EXPECT_EQ(path.filename().string(), "tile_-7_12.htt");
    hybridtrav::write_tile_file(path, 0.05, {-7, 12}, tile, {"unused", "elevation"});
    EXPECT_EQ(std::filesystem::file_size(path), 44u + 4u + 9u + 9u * 4u + 8u);
    const auto contents = hybridtrav::read_tile_file(path);
    EXPECT_EQ(contents.header.key, (TileKey{-7, 12}));
    EXPECT_EQ(contents.header.tile_size, 3);
    EXPECT_EQ(contents.header.resolution, 0.05);
    EXPECT_EQ(contents.header.layer_names, std::vector<std::string>{"elevation"});
    ASSERT_EQ(contents.layers.size(), 1u);
    for (int i = 0; i < 9; ++i) {
        if (i == 4) {
            EXPECT_TRUE(std::isnan(contents.layers[0][4]));
        } else {
            EXPECT_EQ(contents.layers[0][static_cast<std::size_t>(i)], -1.5f * i);
        }
    }
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(TileFile, DamagedFilesAreRefusedNamingTheFile) {
    ScratchFolder folder("tile_damage");
    Tile tile(4);
    tile.layer(0)[5] = 2.0f;
    const auto path = folder.path() / "tile_0_0.htt";
    hybridtrav::write_tile_file(path, 0.1, {0, 0}, tile, {"elevation"});
    const auto good = read_all(path);
    const auto message_for = [&](const std::vector<unsigned char>& bytes) {
        write_all(path, bytes);
        return invalid_argument_message([&] { hybridtrav::read_tile_file(path); });
    };
    auto flipped = good;
    flipped[good.size() / 2] ^= 0x10;  // one bit in the cells
    EXPECT_NE(message_for(flipped).find("checksum"), std::string::npos);
    EXPECT_NE(message_for(flipped).find(path.string()), std::string::npos);
    EXPECT_NE(message_for({good.begin(), good.begin() + 30}).find("truncated"), std::string::npos);
    EXPECT_NE(message_for({good.begin(), good.end() - 1}).find("truncated"), std::string::npos);
    auto longer = good;
    longer.push_back(0);
    EXPECT_NE(message_for(longer).find("stray bytes"), std::string::npos);
    auto magic = good;
    magic[0] = 'X';
    EXPECT_NE(message_for(magic).find("not a hybridtrav tile file"), std::string::npos);
    auto version = good;
    version[8] = 9;
    EXPECT_NE(message_for(version).find("format version 9"), std::string::npos);
    auto tile_size = good;
    tile_size[12] = 0;
    tile_size[13] = 0x80;  // 32768 cells per side: refused before anything is allocated
    EXPECT_NE(message_for(tile_size).find("tile size"), std::string::npos);
    EXPECT_NE(message_for({}).find("truncated"), std::string::npos);
    std::filesystem::remove(path);
    EXPECT_NE(invalid_argument_message([&] { hybridtrav::read_tile_file(path); }).find(path.string()), std::string::npos);
}

TEST(TileFile, ACorruptTileInASavedMapIsReportedWithItsName) {
    ScratchFolder folder("corrupt_map");
    const auto saved = save_small_map(folder);
    const auto victim = saved / "tile_-1_0.htt";
    ASSERT_TRUE(std::filesystem::exists(victim));
    auto bytes = read_all(victim);
    bytes[bytes.size() - 20] ^= 0x01;  // data damaged, size intact: found when the tile is read
    write_all(victim, bytes);
    GlobalMap map = GlobalMap::load(saved);
    const std::string message = invalid_argument_message([&] { map.extract({0.0, 0.0}, {8.0, 8.0}); });
    EXPECT_NE(message.find(victim.string()), std::string::npos) << message;
    EXPECT_NE(message.find("checksum"), std::string::npos) << message;
    // A truncated tile is found at load time already (header and size are checked).
    bytes.resize(bytes.size() / 2);
    write_all(victim, bytes);
    const std::string truncated = invalid_argument_message([&] { GlobalMap::load(saved); });
    EXPECT_NE(truncated.find(victim.string()), std::string::npos) << truncated;
    EXPECT_NE(truncated.find("truncated"), std::string::npos) << truncated;
    std::filesystem::remove(victim);
    EXPECT_NE(invalid_argument_message([&] { GlobalMap::load(saved); }).find(victim.string()), std::string::npos);
}

TEST(TileFile, ABadManifestIsReportedWithItsLine) {
    ScratchFolder folder("bad_manifest");
    const auto saved = save_small_map(folder);
    const auto manifest = saved / hybridtrav::kGlobalMapManifestName;
    std::ofstream(manifest, std::ios::app) << "colour blue\n";
    const std::string unknown = invalid_argument_message([&] { GlobalMap::load(saved); });
    EXPECT_NE(unknown.find("unknown field 'colour'"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find(manifest.string()), std::string::npos) << unknown;
    std::ofstream(manifest, std::ios::trunc) << "hybridtrav-global-map 1\nresolution 1\ntile_size 4\ntile 5 5\n";
    EXPECT_NE(invalid_argument_message([&] { GlobalMap::load(saved); }).find("tile_5_5.htt"), std::string::npos);
    std::ofstream(manifest, std::ios::trunc) << "hybridtrav-global-map 1\nresolution 0.5\ntile_size 4\ntile 0 0\n";
    EXPECT_NE(invalid_argument_message([&] { GlobalMap::load(saved); }).find("but the manifest says"), std::string::npos);
    std::filesystem::remove(manifest);
    EXPECT_NE(invalid_argument_message([&] { GlobalMap::load(saved); }).find("missing"), std::string::npos);
    EXPECT_NE(invalid_argument_message([&] { GlobalMap::load(saved / "nowhere"); }).find("does not exist"),
              std::string::npos);
}

TEST(TileKey, FloorDivisionGivesTheTileOfNegativeCells) {
    EXPECT_EQ(hybridtrav::tile_key_of({-1, 0}, 4), (TileKey{-1, 0}));
    EXPECT_EQ(hybridtrav::tile_key_of({-4, 3}, 4), (TileKey{-1, 0}));
    EXPECT_EQ(hybridtrav::tile_key_of({-5, 4}, 4), (TileKey{-2, 1}));
    EXPECT_EQ(hybridtrav::tile_key_of({200000, -200001}, 128), (TileKey{1562, -1563}));
    EXPECT_EQ(hybridtrav::tile_origin({-2, 1}, 4).x, -8);
}
