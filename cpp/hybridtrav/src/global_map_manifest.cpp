#include "hybridtrav/global_map_manifest.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hybridtrav {
namespace {

[[noreturn]] void fail(const std::filesystem::path& file, int line, const std::string& what) {
    throw std::invalid_argument("global map manifest '" + file.string() + "'" +
                                (line > 0 ? " line " + std::to_string(line) : std::string()) + ": " + what);
}

std::int64_t parse_integer(std::istringstream& in, const std::filesystem::path& file, int line) {
    long long value = 0;
    if (!(in >> value)) fail(file, line, "expected an integer");
    return static_cast<std::int64_t>(value);
}

}  // namespace

void write_global_map_manifest(const std::filesystem::path& folder, const GlobalMapManifest& manifest) {
    const std::filesystem::path file = folder / kGlobalMapManifestName;
    std::filesystem::path temporary = file;
    temporary += ".tmp";
    {
        std::ofstream out(temporary, std::ios::trunc);
        char resolution[64];
        std::snprintf(resolution, sizeof(resolution), "%.17g", manifest.resolution);
        out << "hybridtrav-global-map " << kGlobalMapManifestVersion << "\n"
            << "resolution " << resolution << "\n"
            << "tile_size " << manifest.tile_size << "\n";
        for (const auto& name : manifest.layer_names) out << "layer " << name << "\n";
        if (manifest.known_cells) {
            out << "known_min " << manifest.known_cells->min.x << " " << manifest.known_cells->min.y << "\n"
                << "known_max " << manifest.known_cells->max.x << " " << manifest.known_cells->max.y << "\n";
        }
        for (const auto& key : manifest.tiles) out << "tile " << key.x << " " << key.y << "\n";
        if (!out) throw std::runtime_error("global map manifest '" + file.string() + "' could not be written");
    }
    std::error_code error;
    std::filesystem::rename(temporary, file, error);
    if (error) throw std::runtime_error("global map manifest '" + file.string() + "' could not be written: " + error.message());
}

GlobalMapManifest read_global_map_manifest(const std::filesystem::path& folder) {
    const std::filesystem::path file = folder / kGlobalMapManifestName;
    if (!std::filesystem::is_directory(folder)) {
        throw std::invalid_argument("global map folder '" + folder.string() + "' does not exist");
    }
    std::ifstream in(file);
    if (!in) fail(file, 0, "missing or unreadable (is this folder a saved global map?)");
    GlobalMapManifest manifest;
    std::string text;
    int line = 0;
    bool have_known_min = false;
    bool have_known_max = false;
    LatticeBox known;
    while (std::getline(in, text)) {
        ++line;
        if (text.empty()) continue;
        const auto space = text.find(' ');
        const std::string field = text.substr(0, space);
        const std::string rest = space == std::string::npos ? std::string() : text.substr(space + 1);
        std::istringstream values(rest);
        if (line == 1) {
            if (field != "hybridtrav-global-map") fail(file, line, "not a hybridtrav global map manifest");
            const auto version = parse_integer(values, file, line);
            if (version != kGlobalMapManifestVersion) {
                fail(file, line, "format version " + std::to_string(version) + ", this build reads version " +
                                     std::to_string(kGlobalMapManifestVersion));
            }
        } else if (field == "resolution") {
            char* end = nullptr;
            manifest.resolution = std::strtod(rest.c_str(), &end);
            if (end == rest.c_str() || !std::isfinite(manifest.resolution) || manifest.resolution <= 0.0) {
                fail(file, line, "resolution must be a positive number, got '" + rest + "'");
            }
        } else if (field == "tile_size") {
            manifest.tile_size = static_cast<int>(parse_integer(values, file, line));
        } else if (field == "layer") {
            if (rest.empty()) fail(file, line, "empty layer name");
            manifest.layer_names.push_back(rest);
        } else if (field == "known_min" || field == "known_max") {
            LatticeIndex& corner = field == "known_min" ? known.min : known.max;
            corner.x = parse_integer(values, file, line);
            corner.y = parse_integer(values, file, line);
            (field == "known_min" ? have_known_min : have_known_max) = true;
        } else if (field == "tile") {
            TileKey key;
            key.x = parse_integer(values, file, line);
            key.y = parse_integer(values, file, line);
            manifest.tiles.push_back(key);
        } else {
            fail(file, line, "unknown field '" + field + "'");
        }
    }
    if (line == 0) fail(file, 0, "empty file");
    if (manifest.resolution <= 0.0 || manifest.tile_size <= 0) fail(file, 0, "resolution or tile_size missing");
    if (have_known_min != have_known_max) fail(file, 0, "known_min and known_max must come together");
    if (have_known_min) {
        if (known.min.x > known.max.x || known.min.y > known.max.y) fail(file, 0, "known_min exceeds known_max");
        manifest.known_cells = known;
    }
    return manifest;
}

}  // namespace hybridtrav
