#pragma once
// The manifest of a saved global map: "global_map.txt" in the map's folder, beside its tile files.
//
// A short text file, readable by eye and by any language:
//   hybridtrav-global-map 1
//   resolution 0.10000000000000001      (17 significant digits: the double round-trips exactly)
//   tile_size 128
//   layer elevation                      (one line per layer, in the map's order)
//   known_min -200 -20                   (lattice indices of the known cells' bounding box; absent
//   known_max 19999 219                   when no cell is known)
//   tile -2 -1                           (one line per tile: its index; the file is tile_-2_-1.htt)
// Reading throws std::invalid_argument naming the file and the line that is wrong.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hybridtrav/grid_math.hpp"
#include "hybridtrav/tile_key.hpp"

namespace hybridtrav {

inline constexpr const char* kGlobalMapManifestName = "global_map.txt";
inline constexpr int kGlobalMapManifestVersion = 1;

/// Inclusive bounding box of cells, in lattice indices.
struct LatticeBox {
    LatticeIndex min;
    LatticeIndex max;
};

struct GlobalMapManifest {
    double resolution = 0.0;
    int tile_size = 0;
    std::vector<std::string> layer_names;
    std::optional<LatticeBox> known_cells;
    std::vector<TileKey> tiles;
};

/// Write `manifest` to `folder`/global_map.txt (through a temporary file renamed into place).
void write_global_map_manifest(const std::filesystem::path& folder, const GlobalMapManifest& manifest);

/// Read `folder`/global_map.txt; throws std::invalid_argument naming the problem.
GlobalMapManifest read_global_map_manifest(const std::filesystem::path& folder);

}  // namespace hybridtrav
