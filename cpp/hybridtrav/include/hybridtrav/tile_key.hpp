#pragma once
// Which tile of the world lattice a cell belongs to.
//
// The global map cuts the cell lattice of grid_math.hpp (cell centres at integer multiples of the
// resolution) into square tiles of `tile_size` x `tile_size` cells. Tile (kx, ky) holds the cells
// with lattice indices x in [kx * tile_size, (kx + 1) * tile_size) and likewise for y. Everything is
// integer arithmetic on lattice indices, so a tile 10 km from the origin has exactly the same cell
// boundaries as one at the origin: no floating-point position ever decides which tile a cell is in.
#include <cstddef>
#include <cstdint>
#include <functional>

#include "hybridtrav/grid_math.hpp"

namespace hybridtrav {

/// Integer index of a tile on the world lattice.
struct TileKey {
    std::int64_t x = 0;
    std::int64_t y = 0;
    bool operator==(const TileKey& other) const { return x == other.x && y == other.y; }
    bool operator!=(const TileKey& other) const { return !(*this == other); }
    bool operator<(const TileKey& other) const { return y != other.y ? y < other.y : x < other.x; }
};

struct TileKeyHash {
    std::size_t operator()(const TileKey& key) const {
        // Mix the two halves so that neighbouring tiles do not collide in the low bits.
        const auto hx = static_cast<std::uint64_t>(key.x) * 0x9E3779B97F4A7C15ULL;
        const auto hy = static_cast<std::uint64_t>(key.y) * 0xC2B2AE3D27D4EB4FULL;
        return static_cast<std::size_t>(hx ^ (hy >> 29) ^ (hy << 35));
    }
};

/// floor(value / divisor) for a positive divisor (C++ division truncates towards zero).
inline std::int64_t floor_div(std::int64_t value, std::int64_t divisor) {
    const std::int64_t quotient = value / divisor;
    return (value % divisor != 0 && value < 0) ? quotient - 1 : quotient;
}

/// The tile holding the cell with lattice index `cell`.
inline TileKey tile_key_of(const LatticeIndex& cell, int tile_size) {
    return {floor_div(cell.x, tile_size), floor_div(cell.y, tile_size)};
}

/// Lattice index of the tile's first cell (smallest x and y).
inline LatticeIndex tile_origin(const TileKey& key, int tile_size) {
    return {key.x * tile_size, key.y * tile_size};
}

}  // namespace hybridtrav
