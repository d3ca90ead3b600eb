#pragma once
// Helpers of the global map tests: windows whose cells hold a value computed from their lattice
// index (so any misplaced cell shows), exact layer comparison, and scratch folders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>

#include "hybridtrav/grid_map.hpp"

namespace global_map_test {

using hybridtrav::GridMap;
using hybridtrav::LatticeIndex;

/// A value that identifies a cell (within 1000 cells) and a layer; exact in float32 (|value| < 2^20).
inline float cell_value(const LatticeIndex& cell, int layer) {
    return static_cast<float>((cell.x % 1000) * 1024 + (cell.y % 1000)) + 0.25f * static_cast<float>(layer);
}

/// Fill every cell of the named layers with cell_value (layer k of `names` gets k).
inline void fill_by_index(GridMap& map, const std::vector<std::string>& names) {
    for (std::size_t k = 0; k < names.size(); ++k) {
        if (!map.has_layer(names[k])) map.add_layer(names[k]);
        for (int r = 0; r < map.rows(); ++r) {
            for (int c = 0; c < map.cols(); ++c) {
                const LatticeIndex cell{map.geometry().origin.x + c, map.geometry().origin.y + r};
                map.set(names[k], {r, c}, cell_value(cell, static_cast<int>(k)));
            }
        }
    }
}

/// True when both maps cover the same cells and every layer of `names` holds the same bits.
inline ::testing::AssertionResult same_cells(const GridMap& a, const GridMap& b, const std::vector<std::string>& names) {
    if (a.geometry().origin.x != b.geometry().origin.x || a.geometry().origin.y != b.geometry().origin.y ||
        a.rows() != b.rows() || a.cols() != b.cols()) {
        return ::testing::AssertionFailure() << "the maps cover different cells";
    }
    for (const auto& name : names) {
        for (int r = 0; r < a.rows(); ++r) {
            for (int c = 0; c < a.cols(); ++c) {
                const float x = a.at(name, {r, c});
                const float y = b.at(name, {r, c});
                if (std::memcmp(&x, &y, sizeof(float)) != 0) {
                    return ::testing::AssertionFailure() << name << " differs at (" << r << ", " << c << "): " << x
                                                         << " vs " << y;
                }
            }
        }
    }
    return ::testing::AssertionSuccess();
}

/// A fresh folder under the system temp folder, deleted at the end of the test.
class ScratchFolder {
public:
    explicit ScratchFolder(const std::string& name) {
        std::random_device random;
        path_ = std::filesystem::temp_directory_path() / ("hybridtrav_test_" + name + "_" + std::to_string(random()));
        std::filesystem::create_directories(path_);
    }
    ~ScratchFolder() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

/// The message of the std::invalid_argument that `f` throws ("" when it throws none).
template <typename F>
std::string invalid_argument_message(F&& f) {
    try {
        f();
    } catch (const std::invalid_argument& error) {
        return error.what();
    }
    return "";
}

}  // namespace global_map_test
