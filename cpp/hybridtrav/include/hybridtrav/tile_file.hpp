#pragma once
// The file of one tile: a small binary format that a tile is spilled to and saved as.
//
// Layout (all little-endian, whatever the host):
//   offset  size  field
//   0       8     magic "HTRVTILE"
//   8       4     uint32 format version (kTileFileVersion)
//   12      4     uint32 tile_size (cells per side)
//   16      8     float64 resolution (metres per cell)
//   24      16    int64 tile index x, int64 tile index y
//   40      4     uint32 layer count L
//   44      ...   L layer names, each uint32 byte length (1..255) then the bytes
//   ...     ...   L x tile_size^2 float32 cells, layer after layer, row-major (row along y)
//   end-8   8     uint64 FNV-1a hash of every byte before it
// Reading checks every field, the exact file size and the hash, and throws std::invalid_argument
// naming the file and what is wrong (truncated, not a tile file, newer version, corrupt data).
// Writing goes to "<file>.tmp" and is renamed into place, so a crash never leaves half a tile
// under the real name.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "hybridtrav/tile.hpp"
#include "hybridtrav/tile_key.hpp"

namespace hybridtrav {

inline constexpr std::uint32_t kTileFileVersion = 1;
inline constexpr int kMaxTileSize = 4096;

/// What a tile file says about itself (everything but the cells).
struct TileFileHeader {
    std::uint32_t version = 0;
    int tile_size = 0;
    double resolution = 0.0;
    TileKey key;
    std::vector<std::string> layer_names;
};

/// A whole tile file: its header and one vector of tile_size^2 cells per named layer.
struct TileFileContents {
    TileFileHeader header;
    std::vector<std::vector<float>> layers;  ///< same order as header.layer_names
};

/// The file name of a tile inside a folder: "tile_<x>_<y>.htt".
std::string tile_file_name(const TileKey& key);

/// Write the allocated layers of `tile`; `layer_names[i]` names the tile's layer index i.
/// Throws std::runtime_error naming the file when it cannot be written.
void write_tile_file(const std::filesystem::path& path, double resolution, const TileKey& key, const Tile& tile,
                     const std::vector<std::string>& layer_names);

/// Read and check a whole tile file. Throws std::invalid_argument naming the file when it is
/// missing, truncated, corrupt or of another format version.
TileFileContents read_tile_file(const std::filesystem::path& path);

/// Read and check only the header and the file size (cheap: for listing a saved folder).
TileFileHeader read_tile_header(const std::filesystem::path& path);

}  // namespace hybridtrav
