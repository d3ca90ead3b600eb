#pragma once
// The whole drive: a persistent map of every cell the robot-centric window has known.
//
// The robot-centric GridMap forgets the cells it moves away from. A GlobalMap keeps them: after
// each frame (or before each move) `absorb(window, layers)` copies the window's known cells into
// fixed-size tiles on the same world lattice (tile_key.hpp), held in RAM up to a byte budget and
// spilled to disk beyond it (tile_store.hpp). `extract(center, length)` gives back a GridMap over
// any region, for a planner or an export; `save(folder)` / `load(folder)` make it persistent.
//
// Semantics of absorb, per layer and per cell:
// - a known value (anything but NaN; +-inf included) in the window replaces the stored value:
//   the latest absorb wins, so the global map shows the window's latest estimate of each cell;
// - NaN (unknown) in the window never overwrites a stored value: a cell the window has forgotten
//   (moved out, or cleared) keeps what the global map knew of it;
// - layers are matched by name; a layer name seen for the first time is added to the map.
// The window's resolution must equal the map's (same lattice), else std::invalid_argument.
// Positions never enter the copy: cells are matched by integer lattice index, so a map 10 km or
// 1000 km from the origin is as exact as one at the origin.
//
// Thread-safety: none. One thread at a time (a single writer; reads reorder the tile LRU and may
// load or spill tiles, so concurrent reads are not safe either).
#include <Eigen/Core>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hybridtrav/global_map_manifest.hpp"
#include "hybridtrav/grid_map.hpp"
#include "hybridtrav/tile_store.hpp"

namespace hybridtrav {

struct GlobalMapConfig {
    double resolution = 0.1;                 ///< metres per cell; absorbed windows must match
    int tile_size = 128;                     ///< cells per tile side (128 at 0.1 m: 12.8 m tiles)
    std::size_t max_ram_bytes = 512u << 20;  ///< RAM budget of the tiles; beyond it they spill to disk
    std::filesystem::path spill_dir;         ///< parent of the spill folder; empty: system temp folder
};

class GlobalMap {
public:
    /// Throws std::invalid_argument for a bad resolution or tile size.
    explicit GlobalMap(const GlobalMapConfig& config);

    /// Open a map saved with `save`. Tiles are read lazily (each file's header and size are
    /// checked now, its cells and checksum when first used), so loading a large map costs no RAM
    /// beyond the budget. Throws std::invalid_argument naming the file that is missing or corrupt.
    static GlobalMap load(const std::filesystem::path& folder, std::size_t max_ram_bytes = 512u << 20,
                          const std::filesystem::path& spill_dir = {});

    /// Copy the window's known cells of `layers` (all of the window's layers when empty) into the
    /// tiles; see the header comment for the rules. Works on a moved (unnormalized) window.
    void absorb(const GridMap& window, const std::vector<std::string>& layers = {});

    /// A GridMap of `length` metres centred (as the lattice allows) at `center`, with the stored
    /// values of `layers` (all layers when empty; a name the map lacks is std::invalid_argument);
    /// cells never absorbed are NaN.
    GridMap extract(const Eigen::Vector2d& center, const Eigen::Vector2d& length,
                    const std::vector<std::string>& layers = {});
    /// The smallest GridMap holding every known cell (std::invalid_argument when none is known).
    GridMap extract_known(const std::vector<std::string>& layers = {});

    /// Write the map into `folder` (made if missing): global_map.txt and one file per tile.
    void save(const std::filesystem::path& folder);

    double resolution() const { return store_.config().resolution; }
    int tile_size() const { return store_.config().tile_size; }
    const std::vector<std::string>& layer_names() const { return store_.layer_names(); }
    /// Bounding box of the cells that were ever absorbed as known, in lattice indices.
    const std::optional<LatticeBox>& known_cells() const { return known_cells_; }
    /// The same box in metres: (min x, min y) and (max x, max y) of the outer cell edges.
    std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> bounds() const;
    const TileStore& store() const { return store_; }

private:
    GlobalMap(const GlobalMapConfig& config, const GlobalMapManifest& manifest, const std::filesystem::path& folder);
    std::vector<std::pair<std::string, int>> checked_layers(const std::vector<std::string>& names) const;

    TileStore store_;
    std::optional<LatticeBox> known_cells_;
};

}  // namespace hybridtrav
