#include "hybridtrav/tile_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <utility>

namespace hybridtrav {
namespace {

constexpr char kMagic[8] = {'H', 'T', 'R', 'V', 'T', 'I', 'L', 'E'};
constexpr std::size_t kMaxLayers = 1024;
constexpr std::size_t kMaxNameLength = 255;

bool host_is_little_endian() {
    const std::uint16_t probe = 1;
    unsigned char first = 0;
    std::memcpy(&first, &probe, 1);
    return first == 1;
}

std::uint64_t fnv1a(const unsigned char* data, std::size_t size) {
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (std::size_t i = 0; i < size; ++i) {
        hash ^= data[i];
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

void put(std::vector<unsigned char>& out, std::uint64_t value, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<unsigned char>(value >> (8 * i)));
}

void put_floats(std::vector<unsigned char>& out, const float* values, std::size_t count) {
    const std::size_t start = out.size();
    out.resize(start + count * 4);
    std::memcpy(out.data() + start, values, count * 4);
    if (!host_is_little_endian()) {
        for (std::size_t i = start; i < out.size(); i += 4) {
            std::swap(out[i], out[i + 3]);
            std::swap(out[i + 1], out[i + 2]);
        }
    }
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
    throw std::invalid_argument("tile file '" + path.string() + "': " + what);
}

/// Reads fields in order from a file's bytes; any read past the end is "truncated".
class Reader {
public:
    Reader(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) : path_(path), bytes_(bytes) {}

    std::uint64_t integer(int size) {
        need(static_cast<std::size_t>(size));
        std::uint64_t value = 0;
        for (int i = 0; i < size; ++i) value |= static_cast<std::uint64_t>(bytes_[at_ + i]) << (8 * i);
        at_ += static_cast<std::size_t>(size);
        return value;
    }
    std::string text(std::size_t size) {
        need(size);
        std::string out(reinterpret_cast<const char*>(bytes_.data() + at_), size);
        at_ += size;
        return out;
    }
    std::vector<float> floats(std::size_t count) {
        need(count * 4);
        std::vector<float> out(count);
        std::memcpy(out.data(), bytes_.data() + at_, count * 4);
        if (!host_is_little_endian()) {
            auto* raw = reinterpret_cast<unsigned char*>(out.data());
            for (std::size_t i = 0; i < count * 4; i += 4) {
                std::swap(raw[i], raw[i + 3]);
                std::swap(raw[i + 1], raw[i + 2]);
            }
        }
        at_ += count * 4;
        return out;
    }
    std::size_t position() const { return at_; }

private:
    void need(std::size_t size) const {
        if (bytes_.size() - at_ < size) {
            fail(path_, "truncated (" + std::to_string(bytes_.size()) + " bytes; the header and cells need more)");
        }
    }
    const std::filesystem::path& path_;
    const std::vector<unsigned char>& bytes_;
    std::size_t at_ = 0;
};

std::vector<unsigned char> read_bytes(const std::filesystem::path& path, std::size_t limit) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "cannot be opened (missing or unreadable)");
    std::vector<unsigned char> bytes(limit);
    in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(limit));
    bytes.resize(static_cast<std::size_t>(in.gcount()));
    return bytes;
}

TileFileHeader parse_header(const std::filesystem::path& path, Reader& reader) {
    if (reader.text(sizeof(kMagic)) != std::string(kMagic, sizeof(kMagic))) {
        fail(path, "not a hybridtrav tile file (wrong magic bytes)");
    }
    TileFileHeader header;
    header.version = static_cast<std::uint32_t>(reader.integer(4));
    if (header.version != kTileFileVersion) {
        fail(path, "format version " + std::to_string(header.version) + ", this build reads version " +
                       std::to_string(kTileFileVersion));
    }
    const auto tile_size = reader.integer(4);
    if (tile_size < 1 || tile_size > static_cast<std::uint64_t>(kMaxTileSize)) {
        fail(path, "tile size " + std::to_string(tile_size) + " is outside 1.." + std::to_string(kMaxTileSize));
    }
    header.tile_size = static_cast<int>(tile_size);
    const std::uint64_t resolution_bits = reader.integer(8);
    std::memcpy(&header.resolution, &resolution_bits, 8);
    if (!std::isfinite(header.resolution) || header.resolution <= 0.0) {
        fail(path, "resolution is not a positive finite number");
    }
    header.key.x = static_cast<std::int64_t>(reader.integer(8));
    header.key.y = static_cast<std::int64_t>(reader.integer(8));
    const auto layer_count = reader.integer(4);
    if (layer_count > kMaxLayers) fail(path, "layer count " + std::to_string(layer_count) + " is implausible");
    for (std::uint64_t i = 0; i < layer_count; ++i) {
        const auto length = reader.integer(4);
        if (length < 1 || length > kMaxNameLength) fail(path, "layer name " + std::to_string(i) + " has a bad length");
        header.layer_names.push_back(reader.text(static_cast<std::size_t>(length)));
    }
    return header;
}

std::size_t expected_size(std::size_t header_bytes, const TileFileHeader& header) {
    const auto cells = static_cast<std::size_t>(header.tile_size) * static_cast<std::size_t>(header.tile_size);
    return header_bytes + header.layer_names.size() * cells * 4 + 8;
}

}  // namespace

std::string tile_file_name(const TileKey& key) {
    return "tile_" + std::to_string(key.x) + "_" + std::to_string(key.y) + ".htt";
}

void write_tile_file(const std::filesystem::path& path, double resolution, const TileKey& key, const Tile& tile,
                     const std::vector<std::string>& layer_names) {
    const std::vector<int> layers = tile.allocated_layers();
    std::vector<unsigned char> out;
    out.reserve(64 + layers.size() * (tile.cell_count() * 4 + 32));
    out.insert(out.end(), kMagic, kMagic + sizeof(kMagic));
    put(out, kTileFileVersion, 4);
    put(out, static_cast<std::uint64_t>(tile.tile_size()), 4);
    std::uint64_t resolution_bits = 0;
    std::memcpy(&resolution_bits, &resolution, 8);
    put(out, resolution_bits, 8);
    put(out, static_cast<std::uint64_t>(key.x), 8);
    put(out, static_cast<std::uint64_t>(key.y), 8);
    put(out, layers.size(), 4);
    for (int layer : layers) {
        const std::string& name = layer_names.at(static_cast<std::size_t>(layer));
        put(out, name.size(), 4);
        out.insert(out.end(), name.begin(), name.end());
    }
    for (int layer : layers) put_floats(out, tile.find_layer(layer), tile.cell_count());
    put(out, fnv1a(out.data(), out.size()), 8);

    std::filesystem::path temporary = path;
    temporary += ".tmp";
    {
        std::ofstream file(temporary, std::ios::binary | std::ios::trunc);
        file.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
        if (!file) throw std::runtime_error("tile file '" + path.string() + "' could not be written");
    }
    std::error_code error;
    std::filesystem::rename(temporary, path, error);
    if (error) throw std::runtime_error("tile file '" + path.string() + "' could not be written: " + error.message());
}

TileFileContents read_tile_file(const std::filesystem::path& path) {
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) fail(path, "cannot be read: " + error.message());
    const std::vector<unsigned char> bytes = read_bytes(path, static_cast<std::size_t>(size));
    Reader reader(path, bytes);
    TileFileContents contents;
    contents.header = parse_header(path, reader);
    const std::size_t expected = expected_size(reader.position(), contents.header);
    if (bytes.size() < expected) fail(path, "truncated (" + std::to_string(bytes.size()) + " of " +
                                                std::to_string(expected) + " bytes)");
    if (bytes.size() > expected) fail(path, "has " + std::to_string(bytes.size() - expected) + " stray bytes at the end");
    const auto cells = static_cast<std::size_t>(contents.header.tile_size) * contents.header.tile_size;
    for (std::size_t i = 0; i < contents.header.layer_names.size(); ++i) contents.layers.push_back(reader.floats(cells));
    const std::uint64_t stored_hash = reader.integer(8);
    if (stored_hash != fnv1a(bytes.data(), bytes.size() - 8)) fail(path, "corrupt (its checksum does not match)");
    return contents;
}

TileFileHeader read_tile_header(const std::filesystem::path& path) {
    std::error_code error;
    const auto size = std::filesystem::file_size(path, error);
    if (error) fail(path, "cannot be read: " + error.message());
    // The header is at most 44 + kMaxLayers * (4 + kMaxNameLength) bytes.
    const std::size_t limit = 44 + kMaxLayers * (4 + kMaxNameLength);
    const std::vector<unsigned char> bytes = read_bytes(path, std::min<std::size_t>(limit, size));
    Reader reader(path, bytes);
    TileFileHeader header = parse_header(path, reader);
    const std::size_t expected = expected_size(reader.position(), header);
    if (size != expected) {
        fail(path, size < expected ? "truncated (" + std::to_string(size) + " of " + std::to_string(expected) + " bytes)"
                                   : "has " + std::to_string(size - expected) + " stray bytes at the end");
    }
    return header;
}

}  // namespace hybridtrav
