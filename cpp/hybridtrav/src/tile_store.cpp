#include "hybridtrav/tile_store.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "hybridtrav/tile_file.hpp"

namespace hybridtrav {

void TileStoreConfig::validate() const {
    if (!std::isfinite(resolution) || resolution <= 0.0) {
        std::ostringstream message;
        message << "global map resolution must be a positive finite number of metres, got " << resolution;
        throw std::invalid_argument(message.str());
    }
    if (tile_size < 1 || tile_size > kMaxTileSize) {
        throw std::invalid_argument("global map tile_size must be 1.." + std::to_string(kMaxTileSize) +
                                    " cells, got " + std::to_string(tile_size));
    }
}

OwnedFolder& OwnedFolder::operator=(OwnedFolder&& other) noexcept {
    if (this != &other) {
        OwnedFolder old(std::move(*this));
        path_ = std::move(other.path_);
        other.path_.clear();
    }
    return *this;
}

OwnedFolder::~OwnedFolder() {
    if (!path_.empty()) {
        std::error_code ignored;  // best effort: a destructor must not throw
        std::filesystem::remove_all(path_, ignored);
    }
}

TileStore::TileStore(const TileStoreConfig& config) : config_(config) { config_.validate(); }

int TileStore::layer_index(const std::string& name) {
    if (const auto found = find_layer(name)) return *found;
    if (name.empty() || name.size() > 255 || name.find_first_of("\r\n") != std::string::npos) {
        throw std::invalid_argument("global map layer name must be 1..255 bytes without line breaks, got '" + name + "'");
    }
    layer_names_.push_back(name);
    return static_cast<int>(layer_names_.size() - 1);
}

std::optional<int> TileStore::find_layer(const std::string& name) const {
    const auto it = std::find(layer_names_.begin(), layer_names_.end(), name);
    if (it == layer_names_.end()) return std::nullopt;
    return static_cast<int>(it - layer_names_.begin());
}

void TileStore::refresh_latest() {
    // The tile handed out last may have grown (a layer allocated on first write) since it was counted.
    if (!latest_) return;
    const auto it = entries_.find(*latest_);
    if (it == entries_.end() || !it->second.tile) return;
    Entry& entry = it->second;
    ram_bytes_ -= entry.bytes;
    entry.bytes = entry.tile->bytes();
    ram_bytes_ += entry.bytes;
}

TileStore::Entry& TileStore::use(const TileKey& key, Entry& entry) {
    if (!entry.tile) {
        load(key, entry);
        lru_.push_front(key);
    } else {
        lru_.splice(lru_.begin(), lru_, entry.lru);
    }
    entry.lru = lru_.begin();
    latest_ = key;
    refresh_latest();
    // Spill the least recently used tiles; the one just used stays (it is at the front).
    while (ram_bytes_ > config_.max_ram_bytes && lru_.size() > 1) {
        const TileKey victim = lru_.back();
        evict(victim, entries_.at(victim));
    }
    return entry;
}

const Tile* TileStore::find(const TileKey& key) {
    refresh_latest();
    const auto it = entries_.find(key);
    if (it == entries_.end()) return nullptr;
    return use(key, it->second).tile.get();
}

Tile& TileStore::get_or_create(const TileKey& key) {
    refresh_latest();
    auto it = entries_.find(key);
    if (it == entries_.end()) {
        it = entries_.emplace(key, Entry{}).first;
        Entry& entry = it->second;
        entry.tile = std::make_unique<Tile>(config_.tile_size);
        lru_.push_front(key);
        entry.lru = lru_.begin();
    }
    Entry& entry = use(key, it->second);
    entry.dirty = true;
    return *entry.tile;
}

void TileStore::adopt_file(const TileKey& key, const std::filesystem::path& file) {
    if (entries_.count(key) != 0) {
        throw std::invalid_argument("tile (" + std::to_string(key.x) + ", " + std::to_string(key.y) +
                                    ") is listed twice (file '" + file.string() + "')");
    }
    Entry entry;
    entry.file = file;
    entry.dirty = false;
    entries_.emplace(key, std::move(entry));
}

void TileStore::load(const TileKey& key, Entry& entry) {
    TileFileContents contents = read_tile_file(entry.file);
    const TileFileHeader& header = contents.header;
    if (header.key != key || header.tile_size != config_.tile_size || header.resolution != config_.resolution) {
        std::ostringstream message;
        message << "tile file '" << entry.file.string() << "' holds tile (" << header.key.x << ", " << header.key.y
                << ") of " << header.tile_size << " cells at " << header.resolution << " m; expected tile (" << key.x
                << ", " << key.y << ") of " << config_.tile_size << " cells at " << config_.resolution << " m";
        throw std::invalid_argument(message.str());
    }
    auto tile = std::make_unique<Tile>(config_.tile_size);
    for (std::size_t i = 0; i < header.layer_names.size(); ++i) {
        tile->set_layer(layer_index(header.layer_names[i]), std::move(contents.layers[i]));
    }
    entry.tile = std::move(tile);
    entry.bytes = 0;  // counted by refresh_latest()
    ++disk_reads_;
}

void TileStore::evict(const TileKey& key, Entry& entry) {
    if (entry.dirty || entry.file.empty()) {
        const std::filesystem::path file = make_spill_folder() / tile_file_name(key);
        write_tile_file(file, config_.resolution, key, *entry.tile, layer_names_);
        entry.file = file;
        entry.dirty = false;
        ++spill_writes_;
    }
    ram_bytes_ -= entry.bytes;
    entry.bytes = 0;
    entry.tile.reset();
    lru_.erase(entry.lru);
}

const std::filesystem::path& TileStore::make_spill_folder() {
    if (!spill_folder_.empty()) return spill_folder_.path();
    const std::filesystem::path parent =
        config_.spill_dir.empty() ? std::filesystem::temp_directory_path() : config_.spill_dir;
    std::error_code error;
    std::filesystem::create_directories(parent, error);
    if (error) {
        throw std::runtime_error("global map spill folder '" + parent.string() + "' cannot be made: " + error.message());
    }
    std::mt19937_64 random(std::random_device{}() ^
                           static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count()));
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::filesystem::path candidate = parent / ("hybridtrav-spill-" + std::to_string(random() % 1000000000));
        if (std::filesystem::create_directory(candidate, error) && !error) {
            spill_folder_ = OwnedFolder(candidate);
            return spill_folder_.path();
        }
    }
    throw std::runtime_error("global map spill folder cannot be made under '" + parent.string() + "'");
}

std::vector<TileKey> TileStore::keys() const {
    std::vector<TileKey> out;
    out.reserve(entries_.size());
    for (const auto& item : entries_) out.push_back(item.first);
    std::sort(out.begin(), out.end());
    return out;
}

void TileStore::write_all(const std::filesystem::path& folder) {
    refresh_latest();
    for (const auto& item : entries_) {
        const Entry& entry = item.second;
        const std::filesystem::path target = folder / tile_file_name(item.first);
        if (entry.tile) {
            write_tile_file(target, config_.resolution, item.first, *entry.tile, layer_names_);
            continue;
        }
        std::error_code error;
        if (std::filesystem::exists(target) && std::filesystem::equivalent(entry.file, target, error)) continue;
        std::filesystem::copy_file(entry.file, target, std::filesystem::copy_options::overwrite_existing, error);
        if (error) {
            throw std::runtime_error("tile file '" + entry.file.string() + "' could not be copied to '" +
                                     target.string() + "': " + error.message());
        }
    }
}

}  // namespace hybridtrav
