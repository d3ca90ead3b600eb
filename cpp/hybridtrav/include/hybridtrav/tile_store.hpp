#pragma once
// The tiles of a global map, held in RAM up to a byte budget and spilled to disk beyond it.
//
// Tiles live in an LRU list: when the bytes held in RAM exceed `max_ram_bytes`, the least recently
// used tiles are written to the spill folder (only when changed since they were last written) and
// dropped from RAM; a later `find`/`get_or_create` reads them back. The tile handed out by the
// latest call is never evicted, so RAM use stays below max_ram_bytes plus one tile, whatever the
// budget (a budget smaller than one tile keeps one tile in RAM).
//
// The spill folder is a fresh subfolder "hybridtrav-spill-*" of `spill_dir` (of the system's
// temporary folder when empty), made on the first spill and deleted with the store. Tiles adopted
// from a saved folder (`adopt_file`) are read from there and never written back to it: a changed
// tile goes to the spill folder.
//
// The store also owns the list of layer names; tiles address layers by index in that list.
//
// Thread-safety: none. One thread at a time may use a store (reading also reorders the LRU list
// and may load or spill tiles). A pointer or reference to a tile stays valid until the next call.
#include <cstddef>
#include <filesystem>
#include <list>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hybridtrav/tile.hpp"
#include "hybridtrav/tile_key.hpp"

namespace hybridtrav {

struct TileStoreConfig {
    double resolution = 0.1;                   ///< metres per cell, > 0
    int tile_size = 128;                       ///< cells per tile side, 1..kMaxTileSize
    std::size_t max_ram_bytes = 512u << 20;    ///< RAM budget for the tiles' cells
    std::filesystem::path spill_dir;           ///< where the spill folder is made; empty: system temp
    /// Throws std::invalid_argument naming the first bad field.
    void validate() const;
};

/// A folder deleted (with its contents) when its owner goes; moving hands the duty over.
class OwnedFolder {
public:
    OwnedFolder() = default;
    explicit OwnedFolder(std::filesystem::path path) : path_(std::move(path)) {}
    OwnedFolder(OwnedFolder&& other) noexcept : path_(std::move(other.path_)) { other.path_.clear(); }
    OwnedFolder& operator=(OwnedFolder&& other) noexcept;
    OwnedFolder(const OwnedFolder&) = delete;
    OwnedFolder& operator=(const OwnedFolder&) = delete;
    ~OwnedFolder();
    const std::filesystem::path& path() const { return path_; }
    bool empty() const { return path_.empty(); }

private:
    std::filesystem::path path_;
};

class TileStore {
public:
    explicit TileStore(const TileStoreConfig& config);

    const TileStoreConfig& config() const { return config_; }

    /// Index of a layer name, added to the list when new. Throws std::invalid_argument for an
    /// empty name, one longer than 255 bytes or one with a line break (the file formats' limits).
    int layer_index(const std::string& name);
    std::optional<int> find_layer(const std::string& name) const;
    const std::vector<std::string>& layer_names() const { return layer_names_; }

    /// The tile for reading, or nullptr when none is stored at `key`.
    const Tile* find(const TileKey& key);
    /// The tile for writing, created (all unknown) when absent.
    Tile& get_or_create(const TileKey& key);
    /// Register a tile stored in `file` (a saved folder's); it is read when first used.
    void adopt_file(const TileKey& key, const std::filesystem::path& file);

    /// Every stored tile's key, sorted (by y, then x).
    std::vector<TileKey> keys() const;
    std::size_t tile_count() const { return entries_.size(); }
    std::size_t ram_tile_count() const { return lru_.size(); }
    /// Bytes of the tiles now in RAM (Tile::bytes, summed).
    std::size_t ram_bytes() const { return ram_bytes_; }
    /// How many times a tile was written to the spill folder, and read back from disk.
    std::size_t spill_writes() const { return spill_writes_; }
    std::size_t disk_reads() const { return disk_reads_; }
    /// The spill folder; empty until the first spill.
    const std::filesystem::path& spill_folder() const { return spill_folder_.path(); }

    /// Write every tile into `folder` as tile_file_name(key) (tiles on disk are copied there).
    void write_all(const std::filesystem::path& folder);

private:
    struct Entry {
        std::unique_ptr<Tile> tile;     ///< null while the tile is on disk only
        std::filesystem::path file;     ///< where the tile was last written (empty: never)
        bool dirty = true;              ///< changed since it was last written to `file`
        std::size_t bytes = 0;          ///< bytes counted in ram_bytes_
        std::list<TileKey>::iterator lru;
    };

    Entry& use(const TileKey& key, Entry& entry);
    void refresh_latest();
    void load(const TileKey& key, Entry& entry);
    void evict(const TileKey& key, Entry& entry);
    const std::filesystem::path& make_spill_folder();

    TileStoreConfig config_;
    std::vector<std::string> layer_names_;
    std::unordered_map<TileKey, Entry, TileKeyHash> entries_;
    std::list<TileKey> lru_;  ///< tiles in RAM, most recently used first
    std::optional<TileKey> latest_;
    std::size_t ram_bytes_ = 0;
    std::size_t spill_writes_ = 0;
    std::size_t disk_reads_ = 0;
    OwnedFolder spill_folder_;
};

}  // namespace hybridtrav
