// Uses hybridtrav from C++: build a map, write a cell, move the map, read the cell back.
#include <hybridtrav/grid_map.hpp>

#include <cmath>
#include <cstdio>

int main() {
    hybridtrav::GridMap map({10.0, 10.0}, 0.5, {0.0, 0.0});
    map.add_layer("elevation");
    const auto cell = hybridtrav::index_of(map.geometry(), {1.0, 2.0});
    if (!cell) return 1;
    map.set("elevation", *cell, 0.42f);
    map.move_to({2.0, 0.0});  // 4 cells along x: the cell at (1, 2) is now 4 columns to the left
    const auto moved = hybridtrav::index_of(map.geometry(), {1.0, 2.0});
    if (!moved || moved->col != cell->col - 4 || map.at("elevation", *moved) != 0.42f) {
        std::printf("cpp_consumer: FAILED\n");
        return 1;
    }
    std::printf("cpp_consumer: ok, cell (%d, %d) kept its height %.2f after the move\n", moved->row, moved->col,
                map.at("elevation", *moved));
    return 0;
}
