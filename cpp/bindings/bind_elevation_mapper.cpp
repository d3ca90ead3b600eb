// Python binding of ElevationMapper and its config structs: argument checks, conversion, and the GIL
// released around every call that touches the map (integration, motion update, move, snapshot).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <tuple>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "hybridtrav/elevation_mapper.hpp"

namespace hybridtrav::bindings {
namespace {

Eigen::Matrix4d to_pose(const py::handle& object) {
    auto array = require_array<double>(object, "T_map_sensor", {4, 4});
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) T(r, c) = array.at(r, c);
    }
    return T;
}

Matrix6d to_covariance(const py::handle& object) {
    auto array = require_array<double>(object, "pose_covariance", {6, 6});
    Matrix6d C;
    for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) C(r, c) = array.at(r, c);
    }
    return C;
}

py::dict stats_dict(const IntegrationStats& s) {
    py::dict d;
    d["input_points"] = s.input_points;
    d["nonfinite_points"] = s.nonfinite_points;
    d["range_rejected"] = s.range_rejected;
    d["height_rejected"] = s.height_rejected;
    d["outside_map"] = s.outside_map;
    d["accepted_points"] = s.accepted_points;
    d["initialized_cells"] = s.initialized_cells;
    d["fused_cells"] = s.fused_cells;
    d["disagreeing_cells"] = s.disagreeing_cells;
    d["cleared_cells"] = s.cleared_cells;
    d["rays_cast"] = s.rays_cast;
    return d;
}

void bind_configs(py::module_& m) {
    py::class_<SensorNoiseConfig>(m, "SensorNoiseConfig", "Sensor noise model parameters (see docs/elevation_mapping.md).")
        .def(py::init<>())
        .def_property("type", [](const SensorNoiseConfig& c) { return to_string(c.type); },
                      [](SensorNoiseConfig& c, const std::string& name) { c.type = parse_sensor_noise_type(name); })
        .def_readwrite("range_sigma", &SensorNoiseConfig::range_sigma)
        .def_readwrite("range_sigma_per_metre", &SensorNoiseConfig::range_sigma_per_metre)
        .def_readwrite("beam_constant", &SensorNoiseConfig::beam_constant)
        .def_readwrite("beam_angle", &SensorNoiseConfig::beam_angle)
        .def_readwrite("normal_a", &SensorNoiseConfig::normal_a)
        .def_readwrite("normal_b", &SensorNoiseConfig::normal_b)
        .def_readwrite("normal_c", &SensorNoiseConfig::normal_c)
        .def_readwrite("lateral_factor", &SensorNoiseConfig::lateral_factor)
        .def_readwrite("focal_length_px", &SensorNoiseConfig::focal_length_px)
        .def_readwrite("baseline", &SensorNoiseConfig::baseline)
        .def_readwrite("disparity_sigma_px", &SensorNoiseConfig::disparity_sigma_px);
    py::class_<PreprocessingConfig>(m, "PreprocessingConfig")
        .def(py::init<>())
        .def_readwrite("min_range", &PreprocessingConfig::min_range)
        .def_readwrite("max_range", &PreprocessingConfig::max_range)
        .def_readwrite("min_height", &PreprocessingConfig::min_height)
        .def_readwrite("max_height", &PreprocessingConfig::max_height)
        .def_readwrite("voxel_size", &PreprocessingConfig::voxel_size)
        .def_readwrite("drop_nonfinite", &PreprocessingConfig::drop_nonfinite);
    py::class_<FusionConfig>(m, "FusionConfig")
        .def(py::init<>())
        .def_readwrite("slope_prior", &FusionConfig::slope_prior)
        .def_readwrite("min_variance", &FusionConfig::min_variance)
        .def_readwrite("max_variance", &FusionConfig::max_variance)
        .def_readwrite("mahalanobis_threshold", &FusionConfig::mahalanobis_threshold)
        .def_readwrite("multi_height_noise", &FusionConfig::multi_height_noise)
        .def_readwrite("multi_height_scans", &FusionConfig::multi_height_scans)
        .def_readwrite("min_horizontal_variance", &FusionConfig::min_horizontal_variance)
        .def_readwrite("max_horizontal_variance", &FusionConfig::max_horizontal_variance);
    py::class_<MotionConfig>(m, "MotionConfig")
        .def(py::init<>())
        .def_readwrite("covariance_scale", &MotionConfig::covariance_scale);
    py::class_<CleanupConfig>(m, "CleanupConfig")
        .def(py::init<>())
        .def_readwrite("enabled", &CleanupConfig::enabled)
        .def_readwrite("ray_stride", &CleanupConfig::ray_stride)
        .def_readwrite("sigma_factor", &CleanupConfig::sigma_factor)
        .def_readwrite("height_margin", &CleanupConfig::height_margin)
        .def_readwrite("end_margin_cells", &CleanupConfig::end_margin_cells)
        .def_readwrite("block_cells", &CleanupConfig::block_cells);
    py::class_<BoundsConfig>(m, "BoundsConfig")
        .def(py::init<>())
        .def_readwrite("sigma_factor", &BoundsConfig::sigma_factor)
        .def_readwrite("max_radius_cells", &BoundsConfig::max_radius_cells);
    py::class_<MapperConfig>(m, "MapperConfig", "C++ elevation mapper config; build it from Python with "
                                                "hybridtrav.elevation_mapper.ElevationMapperConfig.")
        .def(py::init<>())
        .def_readwrite("length_x", &MapperConfig::length_x)
        .def_readwrite("length_y", &MapperConfig::length_y)
        .def_readwrite("resolution", &MapperConfig::resolution)
        .def_readwrite("sensor", &MapperConfig::sensor)
        .def_readwrite("preprocessing", &MapperConfig::preprocessing)
        .def_readwrite("fusion", &MapperConfig::fusion)
        .def_readwrite("motion", &MapperConfig::motion)
        .def_readwrite("cleanup", &MapperConfig::cleanup)
        .def_readwrite("bounds", &MapperConfig::bounds)
        .def("validate", &MapperConfig::validate, "ValueError naming the first invalid field.");
}

}  // namespace

void bind_elevation_mapper(py::module_& m) {
    bind_configs(m);
    py::class_<ElevationMapper>(m, "ElevationMapper",
                                "Compiled elevation mapper; use hybridtrav.ElevationMapper (Python wrapper).")
        .def(py::init([](const MapperConfig& config, std::pair<double, double> center) {
                 return std::make_unique<ElevationMapper>(config, Eigen::Vector2d(center.first, center.second));
             }),
             py::arg("config"), py::arg("center") = std::make_pair(0.0, 0.0))
        .def("integrate",
             [](ElevationMapper& self, const py::handle& points, const py::handle& T, const py::object& covariance,
                double stamp) {
                 auto xyz = require_array<float>(points, "points", {-1, 3});
                 const Eigen::Matrix4d pose = to_pose(T);
                 std::optional<Matrix6d> cov;
                 if (!covariance.is_none()) cov = to_covariance(covariance);
                 IntegrationStats stats;
                 {
                     py::gil_scoped_release release;
                     stats = self.integrate(xyz.data(), static_cast<std::size_t>(xyz.shape(0)), pose,
                                            cov ? &*cov : nullptr, stamp);
                 }
                 return stats_dict(stats);
             },
             py::arg("points"), py::arg("T_map_sensor"), py::arg("pose_covariance") = py::none(),
             py::arg("stamp") = 0.0)
        .def("predict",
             [](ElevationMapper& self, const py::handle& covariance, double stamp) {
                 const Matrix6d cov = to_covariance(covariance);
                 py::gil_scoped_release release;
                 self.predict(cov, stamp);
             },
             py::arg("pose_covariance"), py::arg("stamp"))
        .def("move_to",
             [](ElevationMapper& self, double x, double y) {
                 py::gil_scoped_release release;
                 self.move_to({x, y});
             },
             py::arg("x"), py::arg("y"))
        .def("snapshot",
             [](const ElevationMapper& self, std::optional<std::tuple<int, int, int, int>> region) {
                 std::optional<CellRegion> cells;
                 if (region) {
                     const auto [row, col, rows, cols] = *region;
                     if (rows < 0 || cols < 0) throw py::value_error("region (row, col, rows, cols) needs rows, cols >= 0");
                     cells = CellRegion{row, col, rows, cols};
                 }
                 py::gil_scoped_release release;
                 return self.snapshot(cells);
             },
             py::arg("region") = py::none())
        .def_property_readonly("scan_count", &ElevationMapper::scan_count)
        .def_property_readonly("config", &ElevationMapper::config)
        .def_property_readonly_static("layer_names", [](py::object) { return ElevationMapper::layer_names(); });
}

}  // namespace hybridtrav::bindings
