#include "hybridtrav/global_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "hybridtrav/tile_file.hpp"

namespace hybridtrav {
namespace {

TileStoreConfig store_config(const GlobalMapConfig& config) {
    TileStoreConfig out;
    out.resolution = config.resolution;
    out.tile_size = config.tile_size;
    out.max_ram_bytes = config.max_ram_bytes;
    out.spill_dir = config.spill_dir;
    return out;
}

std::string quoted_list(const std::vector<std::string>& names) {
    std::string out = "[";
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", '" : "'") + names[i] + "'";
    return out + "]";
}

void grow(std::optional<LatticeBox>& box, const LatticeBox& other) {
    if (!box) {
        box = other;
        return;
    }
    box->min.x = std::min(box->min.x, other.min.x);
    box->min.y = std::min(box->min.y, other.min.y);
    box->max.x = std::max(box->max.x, other.max.x);
    box->max.y = std::max(box->max.y, other.max.y);
}

/// The cells of a window that fall in one tile: [c0, c1) x [r0, r1) of the window.
struct Overlap {
    int c0, c1, r0, r1;
};

Overlap overlap(const GridGeometry& g, const LatticeIndex& tile, int tile_size) {
    return {static_cast<int>(std::max<std::int64_t>(0, tile.x - g.origin.x)),
            static_cast<int>(std::min<std::int64_t>(g.cols, tile.x + tile_size - g.origin.x)),
            static_cast<int>(std::max<std::int64_t>(0, tile.y - g.origin.y)),
            static_cast<int>(std::min<std::int64_t>(g.rows, tile.y + tile_size - g.origin.y))};
}

}  // namespace

GlobalMap::GlobalMap(const GlobalMapConfig& config) : store_(store_config(config)) {}

GlobalMap::GlobalMap(const GlobalMapConfig& config, const GlobalMapManifest& manifest,
                     const std::filesystem::path& folder)
    : store_(store_config(config)), known_cells_(manifest.known_cells) {
    for (const auto& name : manifest.layer_names) store_.layer_index(name);
    for (const auto& key : manifest.tiles) {
        const std::filesystem::path file = folder / tile_file_name(key);
        const TileFileHeader header = read_tile_header(file);
        if (header.key != key || header.tile_size != config.tile_size || header.resolution != config.resolution) {
            std::ostringstream message;
            message << "tile file '" << file.string() << "' holds tile (" << header.key.x << ", " << header.key.y
                    << ") of " << header.tile_size << " cells at " << header.resolution
                    << " m, but the manifest says tile (" << key.x << ", " << key.y << ") of " << config.tile_size
                    << " cells at " << config.resolution << " m";
            throw std::invalid_argument(message.str());
        }
        store_.adopt_file(key, file);
    }
}

GlobalMap GlobalMap::load(const std::filesystem::path& folder, std::size_t max_ram_bytes,
                          const std::filesystem::path& spill_dir) {
    const GlobalMapManifest manifest = read_global_map_manifest(folder);
    GlobalMapConfig config;
    config.resolution = manifest.resolution;
    config.tile_size = manifest.tile_size;
    config.max_ram_bytes = max_ram_bytes;
    config.spill_dir = spill_dir;
    return GlobalMap(config, manifest, folder);
}

void GlobalMap::absorb(const GridMap& window, const std::vector<std::string>& layers) {
    if (std::abs(window.resolution() - resolution()) > 1e-9 * resolution()) {
        std::ostringstream message;
        message << "GlobalMap::absorb needs a window at the map's resolution " << resolution() << " m, got "
                << window.resolution() << " m";
        throw std::invalid_argument(message.str());
    }
    const std::vector<std::string>& names = layers.empty() ? window.layer_names() : layers;
    for (const auto& name : names) {
        if (!window.has_layer(name)) {
            throw std::invalid_argument("GlobalMap::absorb: the window has no layer '" + name + "'; its layers are " +
                                        quoted_list(window.layer_names()));
        }
    }
    std::vector<int> indices;
    for (const auto& name : names) indices.push_back(store_.layer_index(name));

    const GridGeometry& g = window.geometry();
    // The window's buffers may be rotated by moves: logical (r, c) lives at ((r + r0) % rows, (c + c0) % cols).
    const std::size_t start = window.storage_offset({0, 0});
    const int start_row = static_cast<int>(start / static_cast<std::size_t>(g.cols));
    const int start_col = static_cast<int>(start % static_cast<std::size_t>(g.cols));
    const int size = tile_size();
    const TileKey first = tile_key_of(g.origin, size);
    const TileKey last = tile_key_of({g.origin.x + g.cols - 1, g.origin.y + g.rows - 1}, size);
    std::optional<LatticeBox> written;
    for (std::int64_t ky = first.y; ky <= last.y; ++ky) {
        for (std::int64_t kx = first.x; kx <= last.x; ++kx) {
            const TileKey key{kx, ky};
            const LatticeIndex to = tile_origin(key, size);
            const Overlap o = overlap(g, to, size);
            for (std::size_t li = 0; li < names.size(); ++li) {
                const float* source = window.raw_data(names[li]);
                float* target = nullptr;  // the tile is made only when a known cell goes into it
                for (int r = o.r0; r < o.r1; ++r) {
                    int storage_row = r + start_row;
                    storage_row -= storage_row >= g.rows ? g.rows : 0;
                    const float* row = source + static_cast<std::size_t>(storage_row) * static_cast<std::size_t>(g.cols);
                    const auto tile_row = static_cast<std::size_t>(g.origin.y + r - to.y) * static_cast<std::size_t>(size);
                    int first_known = -1;
                    int last_known = -1;
                    for (int c = o.c0; c < o.c1; ++c) {
                        int storage_col = c + start_col;
                        storage_col -= storage_col >= g.cols ? g.cols : 0;
                        const float value = row[storage_col];
                        if (std::isnan(value)) continue;  // unknown never overwrites
                        if (target == nullptr) target = store_.get_or_create(key).layer(indices[li]);
                        target[tile_row + static_cast<std::size_t>(g.origin.x + c - to.x)] = value;
                        if (first_known < 0) first_known = c;
                        last_known = c;
                    }
                    if (first_known >= 0) {
                        grow(written, {{g.origin.x + first_known, g.origin.y + r}, {g.origin.x + last_known, g.origin.y + r}});
                    }
                }
            }
        }
    }
    if (written) grow(known_cells_, *written);
}

std::vector<std::pair<std::string, int>> GlobalMap::checked_layers(const std::vector<std::string>& names) const {
    std::vector<std::pair<std::string, int>> out;
    for (const auto& name : names.empty() ? store_.layer_names() : names) {
        const auto index = store_.find_layer(name);
        if (!index) {
            throw std::invalid_argument("GlobalMap has no layer '" + name + "'; layers are " +
                                        quoted_list(store_.layer_names()));
        }
        out.emplace_back(name, *index);
    }
    return out;
}

GridMap GlobalMap::extract(const Eigen::Vector2d& center, const Eigen::Vector2d& length,
                           const std::vector<std::string>& layers) {
    const auto checked = checked_layers(layers);
    GridMap out(length, resolution(), center);
    for (const auto& layer : checked) out.add_layer(layer.first);
    const GridGeometry& g = out.geometry();
    const int size = tile_size();
    const TileKey first = tile_key_of(g.origin, size);
    const TileKey last = tile_key_of({g.origin.x + g.cols - 1, g.origin.y + g.rows - 1}, size);
    for (std::int64_t ky = first.y; ky <= last.y; ++ky) {
        for (std::int64_t kx = first.x; kx <= last.x; ++kx) {
            const Tile* tile = store_.find({kx, ky});
            if (tile == nullptr) continue;
            const LatticeIndex to = tile_origin({kx, ky}, size);
            const Overlap o = overlap(g, to, size);
            const auto count = static_cast<std::size_t>(o.c1 - o.c0);
            for (const auto& layer : checked) {
                const float* source = tile->find_layer(layer.second);
                if (source == nullptr) continue;
                float* target = out.layer(layer.first).data();
                for (int r = o.r0; r < o.r1; ++r) {
                    const float* from = source + static_cast<std::size_t>(g.origin.y + r - to.y) * size +
                                        static_cast<std::size_t>(g.origin.x + o.c0 - to.x);
                    std::memcpy(target + static_cast<std::size_t>(r) * g.cols + o.c0, from, count * sizeof(float));
                }
            }
        }
    }
    return out;
}

GridMap GlobalMap::extract_known(const std::vector<std::string>& layers) {
    if (!known_cells_) throw std::invalid_argument("GlobalMap::extract_known: no cell is known yet");
    const LatticeBox& box = *known_cells_;
    const double r = resolution();
    const Eigen::Vector2d length(static_cast<double>(box.max.x - box.min.x + 1) * r,
                                 static_cast<double>(box.max.y - box.min.y + 1) * r);
    // The centre of the box, from integers: (min + max) / 2 cells.
    const Eigen::Vector2d center(0.5 * static_cast<double>(box.min.x + box.max.x) * r,
                                 0.5 * static_cast<double>(box.min.y + box.max.y) * r);
    GridMap out = extract(center, length, layers);
    if (out.geometry().origin.x != box.min.x || out.geometry().origin.y != box.min.y) {
        throw std::logic_error("GlobalMap::extract_known: the lattice snapping moved the box");
    }
    return out;
}

void GlobalMap::save(const std::filesystem::path& folder) {
    std::error_code error;
    std::filesystem::create_directories(folder, error);
    if (error) throw std::runtime_error("global map folder '" + folder.string() + "' cannot be made: " + error.message());
    store_.write_all(folder);
    GlobalMapManifest manifest;
    manifest.resolution = resolution();
    manifest.tile_size = tile_size();
    manifest.layer_names = store_.layer_names();
    manifest.known_cells = known_cells_;
    manifest.tiles = store_.keys();
    write_global_map_manifest(folder, manifest);
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> GlobalMap::bounds() const {
    if (!known_cells_) return std::nullopt;
    const double r = resolution();
    const LatticeBox& box = *known_cells_;
    return std::make_pair(Eigen::Vector2d((static_cast<double>(box.min.x) - 0.5) * r, (static_cast<double>(box.min.y) - 0.5) * r),
                          Eigen::Vector2d((static_cast<double>(box.max.x) + 0.5) * r, (static_cast<double>(box.max.y) + 0.5) * r));
}

}  // namespace hybridtrav
