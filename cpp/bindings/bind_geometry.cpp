// Python binding of the geometric traversability: t_g layers, Bellone's functions, UPD, footprint check.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "hybridtrav/bellone_traversability.hpp"
#include "hybridtrav/footprint_check.hpp"
#include "hybridtrav/geometric_traversability.hpp"
#include "hybridtrav/upd.hpp"

namespace hybridtrav::bindings {
namespace {

void require_map_layer(const GridMap& map, const std::string& name, const char* why) {
    if (map.has_layer(name)) return;
    std::string known;
    for (const auto& layer : map.layer_names()) known += (known.empty() ? "'" : ", '") + layer + "'";
    throw py::key_error("GridMap has no layer '" + name + "' (" + why + "); layers are [" + known + "]");
}

const char* policy_name(UnknownPolicy p) {
    return p == UnknownPolicy::lethal ? "lethal" : p == UnknownPolicy::ignore ? "ignore" : "fixed_cost";
}

void bind_configs(py::module_& m) {
    py::class_<GeometricConfig>(m, "GeometricConfig",
                                "C++ parameters of the geometric cost t_g (SI units; see GeometricTraversabilityConfig).")
        .def(py::init<>())
        .def_readwrite("critical_slope", &GeometricConfig::critical_slope)
        .def_readwrite("critical_roughness", &GeometricConfig::critical_roughness)
        .def_readwrite("critical_step", &GeometricConfig::critical_step)
        .def_readwrite("weight_slope", &GeometricConfig::weight_slope)
        .def_readwrite("weight_roughness", &GeometricConfig::weight_roughness)
        .def_readwrite("weight_step", &GeometricConfig::weight_step)
        .def_readwrite("plane_fit_radius", &GeometricConfig::plane_fit_radius)
        .def_readwrite("step_first_radius", &GeometricConfig::step_first_radius)
        .def_readwrite("step_second_radius", &GeometricConfig::step_second_radius)
        .def_readwrite("step_critical_cells", &GeometricConfig::step_critical_cells)
        .def_readwrite("step_count_ratio", &GeometricConfig::step_count_ratio)
        .def_readwrite("min_valid_fraction", &GeometricConfig::min_valid_fraction)
        .def("validate", &GeometricConfig::validate, "ValueError naming the first bad field.");
    py::class_<BelloneConfig>(m, "BelloneConfig", "C++ parameters of Bellone's traversability functions.")
        .def(py::init<>())
        .def_readwrite("z_max", &BelloneConfig::z_max)
        .def_readwrite("reference_height", &BelloneConfig::reference_height)
        .def_readwrite("b_max", &BelloneConfig::b_max)
        .def_readwrite("footprint_length", &BelloneConfig::footprint_length)
        .def_readwrite("footprint_width", &BelloneConfig::footprint_width)
        .def_readwrite("min_valid_fraction", &BelloneConfig::min_valid_fraction)
        .def_readwrite("zeta_min", &BelloneConfig::zeta_min)
        .def_readwrite("theta_max", &BelloneConfig::theta_max)
        .def("validate", &BelloneConfig::validate);
    py::class_<UpdConfig>(m, "UpdConfig", "C++ parameters of the unevenness point descriptor.")
        .def(py::init<>())
        .def_readwrite("voxel_size", &UpdConfig::voxel_size)
        .def_readwrite("normal_radius", &UpdConfig::normal_radius)
        .def_readwrite("descriptor_radius", &UpdConfig::descriptor_radius)
        .def_readwrite("orient_to_viewpoint", &UpdConfig::orient_to_viewpoint)
        .def_property("viewpoint", [](const UpdConfig& c) { return Eigen::Vector3d(c.viewpoint.cast<double>()); },
                      [](UpdConfig& c, const Eigen::Vector3d& v) { c.viewpoint = v.cast<float>(); })
        .def("validate", &UpdConfig::validate);
    py::class_<FootprintCheckConfig>(m, "FootprintCheckConfig", "Unknown-cell policy of the footprint check.")
        .def(py::init<>())
        .def_property("unknown_policy", [](const FootprintCheckConfig& c) { return policy_name(c.unknown_policy); },
                      [](FootprintCheckConfig& c, const std::string& name) {
                          c.unknown_policy = unknown_policy_from_name(name);
                      })
        .def_readwrite("unknown_cost", &FootprintCheckConfig::unknown_cost)
        .def_readwrite("max_unknown_fraction", &FootprintCheckConfig::max_unknown_fraction)
        .def_readwrite("lethal_cost", &FootprintCheckConfig::lethal_cost)
        .def("validate", &FootprintCheckConfig::validate);
}

void bind_upd_and_footprints(py::module_& m) {
    py::class_<UpdResult>(m, "UpdResult", "Per-point UPD: points (after downsampling), normals, zeta, theta, neighbours.")
        .def_readonly("points", &UpdResult::points)
        .def_readonly("normals", &UpdResult::normals)
        .def_readonly("zeta", &UpdResult::zeta)
        .def_readonly("theta", &UpdResult::theta)
        .def_readonly("neighbours", &UpdResult::neighbours)
        .def("__len__", [](const UpdResult& r) { return r.points.rows(); });
    m.def("compute_upd", [](py::handle points, const UpdConfig& config) {
        auto array = require_array<float>(points, "points", {-1, 3});
        const Eigen::Map<const PointMatrix> map(array.data(), array.shape(0), 3);
        py::gil_scoped_release release;
        return compute_upd(map, config);
    }, py::arg("points"), py::arg("config"),
       "UPD (Bellone eqs. 15-16) of an (N, 3) float32 C-contiguous cloud; ValueError for NaN points.");
    m.def("rasterize_upd", [](GridMap& map, const UpdResult& upd, const BelloneConfig& config) {
        py::gil_scoped_release release;
        rasterize_upd(map, upd, config);
    }, py::arg("grid_map"), py::arg("upd"), py::arg("config"),
       "Per-cell mean zeta and theta into layers upd_zeta, upd_theta, then upd_cost.");

    py::class_<Footprint>(m, "Footprint", "A robot footprint in the body frame (x forward, y left).")
        .def_static("rectangle", &Footprint::rectangle, py::arg("length"), py::arg("width"))
        .def_static("circle", &Footprint::circle, py::arg("radius"))
        .def_static("polygon", [](const Eigen::Matrix<double, Eigen::Dynamic, 2>& vertices) {
            Polygon polygon;
            for (Eigen::Index i = 0; i < vertices.rows(); ++i) polygon.emplace_back(vertices(i, 0), vertices(i, 1));
            return Footprint::polygon(polygon);
        }, py::arg("vertices"));
    py::class_<FootprintCheckResult>(m, "FootprintCheckResult")
        .def_readonly("lethal", &FootprintCheckResult::lethal)
        .def_readonly("mean_cost", &FootprintCheckResult::mean_cost)
        .def_readonly("max_cost", &FootprintCheckResult::max_cost)
        .def_readonly("cells", &FootprintCheckResult::cells)
        .def_readonly("unknown_cells", &FootprintCheckResult::unknown_cells)
        .def_readonly("unknown_fraction", &FootprintCheckResult::unknown_fraction)
        .def_readonly("reason", &FootprintCheckResult::reason)
        .def("__repr__", [](const FootprintCheckResult& r) {
            return "FootprintCheckResult(lethal=" + std::string(r.lethal ? "True" : "False") +
                   ", mean_cost=" + std::to_string(r.mean_cost) + ", max_cost=" + std::to_string(r.max_cost) +
                   ", cells=" + std::to_string(r.cells) + ", unknown_cells=" + std::to_string(r.unknown_cells) + ")";
        });
    m.def("check_footprint", [](const GridMap& map, const std::string& cost_layer, std::tuple<double, double, double> pose,
                                const Footprint& footprint, const FootprintCheckConfig& config) {
        require_map_layer(map, cost_layer, "the cost layer to check");
        return check_footprint(map, cost_layer, {std::get<0>(pose), std::get<1>(pose), std::get<2>(pose)}, footprint,
                               config);
    }, py::arg("grid_map"), py::arg("cost_layer"), py::arg("pose"), py::arg("footprint"), py::arg("config"),
       "Lethal if a cell under the footprint at pose (x, y, yaw) is lethal, else its mean and max cost.");
}

}  // namespace

void bind_geometry(py::module_& m) {
    bind_configs(m);
    m.def("compute_geometric_traversability", [](GridMap& map, const GeometricConfig& config,
                                                 const std::string& elevation_layer) {
        require_map_layer(map, elevation_layer, "the elevation the geometric traversability is computed from");
        GeometricLayers layers;
        layers.elevation = elevation_layer;
        py::gil_scoped_release release;
        compute_geometric_traversability(map, config, layers);
    }, py::arg("grid_map"), py::arg("config"), py::arg("elevation_layer") = "elevation",
       "Add layers slope (rad), roughness (m), step_height (m) and geometric_cost in [0, 1].");
    m.def("compute_bellone_cost", [](GridMap& map, const std::string& method, const BelloneConfig& config,
                                     const std::string& elevation_layer) {
        const BelloneMethod parsed = bellone_method_from_name(method);
        if (parsed == BelloneMethod::upd) {
            require_map_layer(map, "upd_zeta", "rasterise a UPD result first");
        } else {
            require_map_layer(map, elevation_layer, "the elevation Bellone's functions read");
        }
        py::gil_scoped_release release;
        compute_bellone_cost(map, parsed, config, elevation_layer);
    }, py::arg("grid_map"), py::arg("method"), py::arg("config"), py::arg("elevation_layer") = "elevation",
       "Write <method>_cost for method 'binary', 'elevation', 'roughness_index' (and layer roughness_index) or 'upd'.");
    m.def("cost_from_traversability", py::vectorize(cost_from_traversability), py::arg("traversability"),
          "The one conversion of a traversability score T (1 = traversable) to a cost: 1 - T clipped, NaN kept.");
    m.def("roughness_index", [](const GridMap& map, const Eigen::Matrix<int, Eigen::Dynamic, 2>& cells,
                                const std::string& elevation_layer) {
        require_map_layer(map, elevation_layer, "the elevation of the roughness index");
        std::vector<CellIndex> list;
        for (Eigen::Index i = 0; i < cells.rows(); ++i) {
            if (!map.geometry().contains({cells(i, 0), cells(i, 1)})) {
                throw py::index_error("cells[" + std::to_string(i) + "] is outside the map");
            }
            list.push_back({cells(i, 0), cells(i, 1)});
        }
        return roughness_index(map, elevation_layer, list);
    }, py::arg("grid_map"), py::arg("cells"), py::arg("elevation_layer") = "elevation",
       "Bellone eq. 13: population std of the valid elevations of the (N, 2) (row, col) cells.");
    bind_upd_and_footprints(m);
}

}  // namespace hybridtrav::bindings
