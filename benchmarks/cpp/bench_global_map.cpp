// The whole-drive map: absorb of a 400 x 400 window (0.1 m, the mapper's 6 layers, every cell
// known: the worst case) per frame, and a synthetic 2 km drive (a 40 m window moved 1 m at a time
// along a curving path, absorbed after every move) with the tiles' RAM bounded (spill to disk) and
// unbounded. Reports time per absorb, peak RSS, the tiles' bytes, spill traffic, save time and size.
// Set HYBRIDTRAV_BENCH_DRIVE_M to shorten the drive (default 2000 m).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "bench_common.hpp"
#include "hybridtrav/global_map.hpp"

using namespace hybridtrav;

namespace {

const std::vector<std::string> kLayers{"elevation", "variance", "horizontal_variance_x", "horizontal_variance_y",
                                       "horizontal_variance_xy", "time"};

/// Peak resident set size of this process so far, in MiB (VmHWM).
double peak_rss_mib() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return NAN;
}

/// Make every unknown cell of the window known (what a mapper that sees everything would do).
void fill_unknown(GridMap& window, float stamp) {
    for (std::size_t k = 0; k < kLayers.size(); ++k) {
        float* data = window.raw_data(kLayers[k]);
        const std::size_t n = window.geometry().cell_count();
        for (std::size_t i = 0; i < n; ++i) {
            if (std::isnan(data[i])) data[i] = stamp + 0.01f * static_cast<float>(k) + 1e-5f * static_cast<float>(i % 997);
        }
    }
}

GridMap make_window() {
    GridMap window({40.0, 40.0}, 0.1, {0.0, 0.0});
    for (const auto& name : kLayers) window.add_layer(name);
    return window;
}

Eigen::Vector2d path_point(double s) { return {s, 60.0 * std::sin(s / 250.0)}; }

struct DriveFigures {
    double absorb_ms = 0.0;
    std::size_t tiles = 0;
    std::size_t ram_bytes = 0;
    std::size_t spill_writes = 0;
    std::size_t tile_bytes = 0;
};

DriveFigures drive(GlobalMap& map, int metres) {
    GridMap window = make_window();
    DriveFigures figures;
    double total_ms = 0.0;
    for (int s = 0; s <= metres; ++s) {
        window.move_to(path_point(s));
        fill_unknown(window, static_cast<float>(s));
        const auto t0 = std::chrono::steady_clock::now();
        map.absorb(window, kLayers);
        total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    figures.absorb_ms = total_ms / (metres + 1);
    figures.tiles = map.store().tile_count();
    figures.ram_bytes = map.store().ram_bytes();
    figures.spill_writes = map.store().spill_writes();
    figures.tile_bytes = Tile(map.tile_size()).bytes() + kLayers.size() * (sizeof(std::vector<float>) +
                                                                          sizeof(float) * map.tile_size() * map.tile_size());
    return figures;
}

std::uintmax_t folder_bytes(const std::filesystem::path& folder) {
    std::uintmax_t total = 0;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) total += entry.file_size();
    return total;
}


/// Reset the peak RSS counter (Linux: writing 5 to clear_refs), so each drive reports its own peak.
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

void drive_with_budget(std::size_t max_ram_bytes, const std::string& label, int metres, bool save) {
    const double mib = 1024.0 * 1024.0;
    const std::string name = std::to_string(metres) + " m drive, " + label;
    reset_peak_rss();
    GlobalMapConfig config;
    config.max_ram_bytes = max_ram_bytes;
    std::optional<GlobalMap> map(std::in_place, config);
    const DriveFigures f = drive(*map, metres);
    bench::row(name + ": peak RSS", peak_rss_mib(), "MiB", "<= 1024 MiB",
               "40 m window at 0.1 m, 6 layers all known, absorbed every 1 m; tiles 128 x 128");
    bench::row(name + ": tiles stored", static_cast<double>(f.tiles), "tiles");
    bench::row(name + ": whole-drive tile bytes", static_cast<double>(f.tiles * f.tile_bytes) / mib, "MiB", "",
               "all tiles, in RAM or spilled");
    bench::row(name + ": tile bytes in RAM at the end", static_cast<double>(f.ram_bytes) / mib, "MiB");
    bench::row(name + ": spill writes", static_cast<double>(f.spill_writes), "tiles");
    bench::row(name + ": mean absorb per 1 m", f.absorb_ms, "ms", "", "includes any spill writes");
    if (!save) return;
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / ("hybridtrav_bench_global_map_" + std::to_string(std::rand()));
    const auto t0 = std::chrono::steady_clock::now();
    map->save(folder);
    const double save_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    bench::row(name + ": save of the whole map", save_s, "s", "", "spilled tiles are copied, the others written");
    bench::row(name + ": saved folder size", static_cast<double>(folder_bytes(folder)) / mib, "MiB");
    map.reset();  // the drive's map goes: the figures below are the loaded map's alone
    reset_peak_rss();
    GlobalMap loaded = GlobalMap::load(folder, max_ram_bytes);
    const auto t1 = std::chrono::steady_clock::now();
    const GridMap everything = loaded.extract_known({"elevation"});
    const double extract_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    bench::row(name + ": load + extract_known of elevation", extract_s, "s", "",
               std::to_string(everything.cols()) + " x " + std::to_string(everything.rows()) + " cells");
    bench::row(name + ": peak RSS of load + extract_known", peak_rss_mib(), "MiB", "<= 1024 MiB");
    std::filesystem::remove_all(folder);
}

}  // namespace

int main() {
    const char* override_m = std::getenv("HYBRIDTRAV_BENCH_DRIVE_M");
    const int metres = override_m ? std::atoi(override_m) : 2000;

    {  // One absorb of a full 400 x 400 window, the window moving 1 m along x between frames.
        GlobalMapConfig config;
        GlobalMap map(config);
        GridMap window = make_window();
        int step = 0;
        const double ms = bench::median_ms(30, [&] {
            window.move_to({1.0 * ++step, 0.0});
            fill_unknown(window, static_cast<float>(step));
            map.absorb(window, kLayers);
        });
        GridMap same = make_window();
        fill_unknown(same, 0.0f);
        const double fill_ms = bench::median_ms(30, [&] { same.move_to({1.0 * ++step, 0.0}); fill_unknown(same, 1.0f); });
        bench::row("global map absorb, 400x400 window, 6 layers, all known", ms - fill_ms, "ms", "",
                   "median of 30 frames, window moved 1 m per frame; the window fill is measured apart and subtracted");
        const double extract_ms = bench::median_ms(30, [&] { map.extract({20.0, 0.0}, {40.0, 40.0}); });
        bench::row("global map extract, 400x400 region, 6 layers", extract_ms, "ms");
    }

    const std::string drive_name = std::to_string(metres) + " m drive";
    bench::row(drive_name + ": RSS before the drives", peak_rss_mib(), "MiB", "", "the process with one 400x400 window");
    drive_with_budget(std::size_t{64} << 20, "tiles RAM-bounded at 64 MiB", metres, true);
    drive_with_budget(std::size_t{16} << 30, "all tiles in RAM (no spill)", metres, false);
    return 0;
}
