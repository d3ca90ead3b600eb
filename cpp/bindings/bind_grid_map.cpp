// Python binding of GridMap: numpy views of the layers, Pythonic names and errors.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <utility>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "hybridtrav/footprint.hpp"
#include "hybridtrav/grid_map.hpp"

namespace hybridtrav::bindings {
namespace {

constexpr const char* kGridMapDoc = R"doc(A robot-centric 2D grid with named float32 layers; NaN means unknown.

GridMap(length=(lx, ly), resolution=r, center=(x, y)) covers lx by ly metres at r metres per
cell. Each length must be a positive multiple of the resolution. Cell centres lie on the world
lattice {k * r}, so the centre is snapped to the nearest position where that holds (see .center).

Index convention: m[name] is a (rows, cols) array; col grows with x, row grows with y, and
m[name][0, 0] is the cell with the smallest x and y (nav2 OccupancyGrid order; show it with
imshow(origin="lower")). A cell covers [centre - r/2, centre + r/2) on each axis.

m[name] is a writable view of the layer. move_to() shifts the map without copying the cells that
stay inside, so a view taken before a move no longer shows the map: take it again after moving.)doc";

void require_layer(const GridMap& map, const std::string& name) {
    if (!map.has_layer(name)) {
        std::string known;
        for (const auto& layer : map.layer_names()) {
            known += (known.empty() ? "'" : ", '") + layer + "'";
        }
        throw py::key_error("GridMap has no layer '" + name + "'; layers are [" + known + "]");
    }
}

CellIndex checked_cell(const GridMap& map, int row, int col) {
    if (!map.geometry().contains({row, col})) {
        throw py::index_error("cell (" + std::to_string(row) + ", " + std::to_string(col) +
                              ") is outside the map of shape (" + std::to_string(map.rows()) + ", " +
                              std::to_string(map.cols()) + ")");
    }
    return {row, col};
}

py::array_t<int> cells_to_array(const std::vector<CellIndex>& cells) {
    py::array_t<int> out({static_cast<py::ssize_t>(cells.size()), py::ssize_t{2}});
    auto view = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < cells.size(); ++i) {
        view(static_cast<py::ssize_t>(i), 0) = cells[i].row;
        view(static_cast<py::ssize_t>(i), 1) = cells[i].col;
    }
    return out;
}

py::array layer_view(GridMap& map, const std::string& name, py::handle owner) {
    require_layer(map, name);
    LayerMatrix& layer = map.layer(name);
    // A view into the layer's memory; `owner` keeps the map alive as long as the array lives.
    return py::array_t<float>({static_cast<py::ssize_t>(layer.rows()), static_cast<py::ssize_t>(layer.cols())},
                              layer.data(), owner);
}

}  // namespace

void bind_grid_map(py::module_& m) {
    py::class_<GridMap>(m, "GridMap", kGridMapDoc)
        .def(py::init([](std::pair<double, double> length, double resolution, std::pair<double, double> center) {
                 return GridMap({length.first, length.second}, resolution, {center.first, center.second});
             }),
             py::arg("length"), py::arg("resolution"), py::arg("center") = std::make_pair(0.0, 0.0))
        .def_property_readonly("resolution", &GridMap::resolution, "Metres per cell.")
        .def_property_readonly("shape", [](const GridMap& g) { return std::make_pair(g.rows(), g.cols()); },
                               "(rows, cols): cells along y and along x.")
        .def_property_readonly("length", [](const GridMap& g) { return std::make_pair(g.length().x(), g.length().y()); },
                               "(lx, ly) in metres.")
        .def_property_readonly("center", [](const GridMap& g) { return std::make_pair(g.center().x(), g.center().y()); },
                               "(x, y) of the map centre in the map frame.")
        .def_property_readonly("origin_index", [](const GridMap& g) {
                                   return std::make_pair(g.geometry().origin.x, g.geometry().origin.y);
                               },
                               "World lattice index (kx, ky) of cell (0, 0): its centre is (kx * r, ky * r).")
        .def_property_readonly("layers", &GridMap::layer_names, "Layer names in the order they were added.")
        .def("add_layer", &GridMap::add_layer, py::arg("name"), py::arg("fill") = std::numeric_limits<float>::quiet_NaN(),
             "Add a layer filled with `fill` (NaN: unknown). ValueError if it exists already.")
        .def("remove_layer", [](GridMap& g, const std::string& name) { require_layer(g, name); g.remove_layer(name); },
             py::arg("name"))
        .def("__contains__", &GridMap::has_layer)
        .def("__getitem__", [](py::object self, const std::string& name) {
            return layer_view(self.cast<GridMap&>(), name, self);
        })
        .def("__setitem__", [](GridMap& g, const std::string& name, py::object value) {
            require_layer(g, name);
            if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) {
                g.fill(name, value.cast<float>());
                return;
            }
            auto array = require_array<float>(value, ("layer '" + name + "'").c_str(), {g.rows(), g.cols()});
            LayerMatrix& layer = g.layer(name);
            std::copy(array.data(), array.data() + layer.size(), layer.data());
        })
        .def("position_of", [](const GridMap& g, int row, int col) {
            const Eigen::Vector2d p = position_of(g.geometry(), checked_cell(g, row, col));
            return std::make_pair(p.x(), p.y());
        }, py::arg("row"), py::arg("col"), "Centre (x, y) of cell (row, col); IndexError outside the map.")
        .def("index_of", [](const GridMap& g, double x, double y) {
            auto index = index_of(g.geometry(), {x, y});
            if (!index) {
                const auto c = g.center();
                const auto l = g.length();
                throw py::value_error("position (" + std::to_string(x) + ", " + std::to_string(y) +
                                      ") is outside the map: x in [" + std::to_string(c.x() - l.x() / 2) + ", " +
                                      std::to_string(c.x() + l.x() / 2) + "), y in [" +
                                      std::to_string(c.y() - l.y() / 2) + ", " + std::to_string(c.y() + l.y() / 2) + ")");
            }
            return std::make_pair(index->row, index->col);
        }, py::arg("x"), py::arg("y"), "Cell (row, col) containing (x, y); ValueError outside the map.")
        .def("contains_position", [](const GridMap& g, double x, double y) {
            return index_of(g.geometry(), {x, y}).has_value();
        }, py::arg("x"), py::arg("y"))
        .def("move_to", [](GridMap& g, double x, double y) {
            const CellIndex shift = g.move_to({x, y});
            return std::make_pair(shift.row, shift.col);
        }, py::arg("x"), py::arg("y"),
           "Move the centre as close as the lattice allows to (x, y); returns the (row, col) shift in cells.")
        .def("cells_in_circle", [](const GridMap& g, std::pair<double, double> center, double radius) {
            return cells_to_array(cells_in_circle(g.geometry(), {center.first, center.second}, radius));
        }, py::arg("center"), py::arg("radius"), "(N, 2) int array of (row, col) cells whose centres lie in the circle.")
        .def("cells_in_polygon", [](const GridMap& g, const Eigen::Matrix<double, Eigen::Dynamic, 2>& vertices) {
            Polygon polygon;
            for (Eigen::Index i = 0; i < vertices.rows(); ++i) polygon.emplace_back(vertices(i, 0), vertices(i, 1));
            return cells_to_array(cells_in_polygon(g.geometry(), polygon));
        }, py::arg("vertices"), "(N, 2) int array of (row, col) cells whose centres lie inside the polygon (M, 2).")
        .def("__repr__", [](const GridMap& g) {
            return "GridMap(length=(" + std::to_string(g.length().x()) + ", " + std::to_string(g.length().y()) +
                   "), resolution=" + std::to_string(g.resolution()) + ", center=(" + std::to_string(g.center().x()) +
                   ", " + std::to_string(g.center().y()) + "), layers=" + std::to_string(g.layer_names().size()) + ")";
        });

    m.def("rectangle_footprint", [](std::pair<double, double> center, double yaw, double length, double width) {
        const Polygon p = rectangle_footprint({center.first, center.second}, yaw, length, width);
        Eigen::Matrix<double, 4, 2, Eigen::RowMajor> out;
        for (int i = 0; i < 4; ++i) out.row(i) = p[static_cast<std::size_t>(i)].transpose();
        return out;
    }, py::arg("center"), py::arg("yaw"), py::arg("length"), py::arg("width"),
       "(4, 2) corners of a length x width rectangle at `center`, its length along heading `yaw`.");
}

}  // namespace hybridtrav::bindings
