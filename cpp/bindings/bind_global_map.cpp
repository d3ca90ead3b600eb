// Python binding of GlobalMap (the whole drive in tiles): argument conversion, and the GIL released
// around every call that copies cells or touches files (absorb, extract, save, load).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "hybridtrav/global_map.hpp"

namespace hybridtrav::bindings {
namespace {

namespace py = pybind11;

constexpr const char* kGlobalMapDoc = R"doc(The whole drive: every cell a robot-centric GridMap ever knew, kept in tiles.

GlobalMap(resolution, tile_size_cells=128, max_ram_bytes=512 MiB, spill_dir=None). Tiles of
tile_size_cells x tile_size_cells cells lie on the same world lattice as GridMap (cell centres at
integer multiples of the resolution), so far from the origin they are as exact as at it. Tiles are
kept in RAM up to max_ram_bytes (plus one tile); the least recently used ones beyond that are
spilled to a folder made under spill_dir (the system temporary folder when None), deleted with
the map.

absorb(grid, layers=None) copies the grid's known cells (all its layers when None) into the tiles:
a known value (not NaN) replaces the stored one (the latest wins); NaN never overwrites. Call it
every frame or before each move of the window. extract(center, length, layers=None) returns a
GridMap over any region (cells never absorbed are NaN); extract_known() the smallest one holding
every known cell. save(folder) writes global_map.txt and one .htt file per tile; GlobalMap.load
reads them lazily. Not thread-safe: use one map from one thread at a time.)doc";

std::vector<std::string> names_or_all(const std::optional<std::vector<std::string>>& layers) {
    return layers ? *layers : std::vector<std::string>{};
}

py::object box_or_none(const std::optional<LatticeBox>& box) {
    if (!box) return py::none();
    return py::make_tuple(py::make_tuple(box->min.x, box->min.y), py::make_tuple(box->max.x, box->max.y));
}

}  // namespace

void bind_global_map(py::module_& m) {
    py::class_<GlobalMap>(m, "GlobalMap", kGlobalMapDoc)
        .def(py::init([](double resolution, int tile_size_cells, std::size_t max_ram_bytes,
                         const std::optional<std::filesystem::path>& spill_dir) {
                 GlobalMapConfig config;
                 config.resolution = resolution;
                 config.tile_size = tile_size_cells;
                 config.max_ram_bytes = max_ram_bytes;
                 if (spill_dir) config.spill_dir = *spill_dir;
                 return GlobalMap(config);
             }),
             py::arg("resolution"), py::arg("tile_size_cells") = 128, py::arg("max_ram_bytes") = std::size_t{512} << 20,
             py::arg("spill_dir") = py::none())
        .def_static("load",
                    [](const std::filesystem::path& folder, std::size_t max_ram_bytes,
                       const std::optional<std::filesystem::path>& spill_dir) {
                        py::gil_scoped_release release;
                        return GlobalMap::load(folder, max_ram_bytes, spill_dir.value_or(std::filesystem::path()));
                    },
                    py::arg("folder"), py::arg("max_ram_bytes") = std::size_t{512} << 20,
                    py::arg("spill_dir") = py::none(),
                    "Open a folder written by save(); tiles are read when first used. ValueError naming a "
                    "missing or corrupt file.")
        .def("absorb",
             [](GlobalMap& self, const GridMap& grid, const std::optional<std::vector<std::string>>& layers) {
                 const std::vector<std::string> names = names_or_all(layers);
                 py::gil_scoped_release release;
                 self.absorb(grid, names);
             },
             py::arg("grid"), py::arg("layers") = py::none(),
             "Copy the grid's known cells into the tiles (latest known wins, NaN never overwrites). ValueError "
             "for another resolution or a layer the grid lacks.")
        .def("extract",
             [](GlobalMap& self, std::pair<double, double> center, std::pair<double, double> length,
                const std::optional<std::vector<std::string>>& layers) {
                 const std::vector<std::string> names = names_or_all(layers);
                 py::gil_scoped_release release;
                 return self.extract({center.first, center.second}, {length.first, length.second}, names);
             },
             py::arg("center"), py::arg("length"), py::arg("layers") = py::none(),
             "A GridMap of length (lx, ly) metres centred at (x, y) with the stored values; NaN where nothing "
             "was absorbed.")
        .def("extract_known",
             [](GlobalMap& self, const std::optional<std::vector<std::string>>& layers) {
                 const std::vector<std::string> names = names_or_all(layers);
                 py::gil_scoped_release release;
                 return self.extract_known(names);
             },
             py::arg("layers") = py::none(), "The smallest GridMap holding every known cell; ValueError when none is.")
        .def("save",
             [](GlobalMap& self, const std::filesystem::path& folder) {
                 py::gil_scoped_release release;
                 self.save(folder);
             },
             py::arg("folder"), "Write global_map.txt and one tile_<kx>_<ky>.htt per tile into folder (made if missing).")
        .def_property_readonly("resolution", &GlobalMap::resolution, "Metres per cell.")
        .def_property_readonly("tile_size", &GlobalMap::tile_size, "Cells per tile side.")
        .def_property_readonly("layers", &GlobalMap::layer_names, "Layer names, in the order first absorbed.")
        .def_property_readonly("bounds", [](const GlobalMap& self) -> py::object {
            const auto b = self.bounds();
            if (!b) return py::none();
            return py::make_tuple(py::make_tuple(b->first.x(), b->first.y()), py::make_tuple(b->second.x(), b->second.y()));
        }, "((min_x, min_y), (max_x, max_y)) in metres: outer cell edges of every known cell; None when none is.")
        .def_property_readonly("known_cells", [](const GlobalMap& self) { return box_or_none(self.known_cells()); },
                               "((kx_min, ky_min), (kx_max, ky_max)): lattice indices of the known cells' box, or None.")
        .def_property_readonly("tiles", [](const GlobalMap& self) {
            std::vector<std::pair<std::int64_t, std::int64_t>> out;
            for (const auto& key : self.store().keys()) out.emplace_back(key.x, key.y);
            return out;
        }, "Indices (kx, ky) of the stored tiles, sorted by ky then kx.")
        .def_property_readonly("tile_count", [](const GlobalMap& self) { return self.store().tile_count(); })
        .def_property_readonly("ram_tile_count", [](const GlobalMap& self) { return self.store().ram_tile_count(); })
        .def_property_readonly("ram_bytes", [](const GlobalMap& self) { return self.store().ram_bytes(); },
                               "Bytes of the tiles now in RAM.")
        .def_property_readonly("max_ram_bytes", [](const GlobalMap& self) { return self.store().config().max_ram_bytes; })
        .def_property_readonly("spill_writes", [](const GlobalMap& self) { return self.store().spill_writes(); })
        .def_property_readonly("disk_reads", [](const GlobalMap& self) { return self.store().disk_reads(); })
        .def_property_readonly("spill_folder", [](const GlobalMap& self) -> py::object {
            const auto& folder = self.store().spill_folder();
            if (folder.empty()) return py::none();
            return py::str(folder.string());
        }, "The folder tiles are spilled to (None until the first spill).")
        .def("__repr__", [](const GlobalMap& self) {
            return "GlobalMap(resolution=" + std::to_string(self.resolution()) + ", tile_size_cells=" +
                   std::to_string(self.tile_size()) + ", tiles=" + std::to_string(self.store().tile_count()) +
                   ", in_ram=" + std::to_string(self.store().ram_tile_count()) + ", layers=" +
                   std::to_string(self.layer_names().size()) + ")";
        });
}

}  // namespace hybridtrav::bindings
