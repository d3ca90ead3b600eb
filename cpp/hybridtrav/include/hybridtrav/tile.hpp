#pragma once
// One tile of the global map: tile_size x tile_size cells of float32 per layer; NaN means unknown.
//
// Layers are addressed by their index in the owning store's layer list (TileStore::layer_index),
// not by name, so that the per-cell loops do no string look-ups. A layer is allocated the first
// time it is written; a tile that never saw a layer costs no memory for it and reads as unknown.
// Cell (row, col) of the tile is the lattice cell tile_origin + (col, row): row along y, col along
// x, row-major like a GridMap layer.
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

namespace hybridtrav {

class Tile {
public:
    explicit Tile(int tile_size) : tile_size_(tile_size) {}

    int tile_size() const { return tile_size_; }
    std::size_t cell_count() const {
        return static_cast<std::size_t>(tile_size_) * static_cast<std::size_t>(tile_size_);
    }

    /// The layer's cells, or nullptr when this tile never held that layer (all unknown).
    const float* find_layer(int layer) const {
        const auto i = static_cast<std::size_t>(layer);
        return i < layers_.size() && !layers_[i].empty() ? layers_[i].data() : nullptr;
    }

    /// The layer's cells for writing, allocated (all NaN) on first use.
    float* layer(int layer) {
        const auto i = static_cast<std::size_t>(layer);
        if (i >= layers_.size()) layers_.resize(i + 1);
        if (layers_[i].empty()) layers_[i].assign(cell_count(), std::numeric_limits<float>::quiet_NaN());
        return layers_[i].data();
    }

    /// Replace a layer's cells (used when reading a tile file); `cells` must hold cell_count() values.
    void set_layer(int layer, std::vector<float> cells) {
        const auto i = static_cast<std::size_t>(layer);
        if (i >= layers_.size()) layers_.resize(i + 1);
        layers_[i] = std::move(cells);
    }

    /// Indices of the allocated layers, in increasing order.
    std::vector<int> allocated_layers() const {
        std::vector<int> out;
        for (std::size_t i = 0; i < layers_.size(); ++i) {
            if (!layers_[i].empty()) out.push_back(static_cast<int>(i));
        }
        return out;
    }

    /// Heap bytes held by the cells (what the store's RAM budget counts) plus the object itself.
    std::size_t bytes() const {
        std::size_t total = sizeof(Tile) + layers_.capacity() * sizeof(std::vector<float>);
        for (const auto& cells : layers_) total += cells.capacity() * sizeof(float);
        return total;
    }

private:
    int tile_size_;
    std::vector<std::vector<float>> layers_;
};

}  // namespace hybridtrav
