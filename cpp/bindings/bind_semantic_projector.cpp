// Python binding of the C++ SemanticProjector (hybridtrav._core.SemanticProjectorCore). The public
// hybridtrav.SemanticProjector (python/hybridtrav/semantic_projector.py) builds its lookup tables
// from the ontology and the cost table and converts colour masks; this layer checks arrays only.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <string>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "hybridtrav/semantic_projector.hpp"

namespace hybridtrav::bindings {
namespace {

Eigen::Isometry3d rigid_transform(const py::handle& object, const char* name) {
    py::array array = py::array::ensure(object);
    if (!array || (array.dtype().kind() != 'f')) {
        throw py::type_error(std::string(name) + " must be a (4, 4) float array");
    }
    auto matrix = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
    if (matrix.ndim() != 2 || matrix.shape(0) != 4 || matrix.shape(1) != 4) {
        throw py::value_error(std::string(name) + " must have shape (4, 4), got " + shape_string(matrix));
    }
    const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> T(matrix.data());
    if (!T.allFinite()) throw py::value_error(std::string(name) + " must be finite");
    if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
        throw py::value_error(std::string(name) + " must have last row (0, 0, 0, 1)");
    }
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    if (!(R.transpose() * R).isIdentity(1e-5) || R.determinant() < 0.0) {
        throw py::value_error(std::string(name) + " must be a rigid transform: its 3x3 block is not a rotation");
    }
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = R;
    out.translation() = T.topRightCorner<3, 1>();
    return out;
}

}  // namespace

void bind_semantic_projector(py::module_& m) {
    py::class_<ProjectionStats>(m, "ProjectionStats", "What one SemanticProjector.update did (cell counts).")
        .def_readonly("known_cells", &ProjectionStats::known_cells, "cells with a finite elevation")
        .def_readonly("in_view", &ProjectionStats::in_view, "known cells in front of the camera and inside the image")
        .def_readonly("occluded", &ProjectionStats::occluded, "in-view cells hidden behind another part of the map")
        .def_readonly("no_update", &ProjectionStats::no_update, "visible cells whose pixel shows sky/void")
        .def_readonly("updated", &ProjectionStats::updated, "visible cells whose class evidence was updated")
        .def("__repr__", [](const ProjectionStats& s) {
            return "ProjectionStats(known_cells=" + std::to_string(s.known_cells) + ", in_view=" +
                   std::to_string(s.in_view) + ", occluded=" + std::to_string(s.occluded) + ", no_update=" +
                   std::to_string(s.no_update) + ", updated=" + std::to_string(s.updated) + ")";
        });

    py::class_<SemanticProjector>(m, "SemanticProjectorCore",
                                  "C++ cells-to-pixels projector; use hybridtrav.SemanticProjector instead.")
        .def(py::init([](const PinholeCamera& camera, const py::object& cost_by_class, const py::object& no_update,
                         const std::string& elevation_layer, double min_depth, bool occlusion, double depth_margin,
                         double min_grazing_sine, double evidence_decay, bool class_counts) {
                 auto costs = require_array<float>(cost_by_class, "cost_by_class", {256});
                 auto skip = require_array<bool>(no_update, "no_update", {256});
                 std::array<float, 256> cost_table{};
                 std::array<bool, 256> skip_table{};
                 std::copy(costs.data(), costs.data() + 256, cost_table.begin());
                 std::copy(skip.data(), skip.data() + 256, skip_table.begin());
                 SemanticProjectorConfig config;
                 config.elevation_layer = elevation_layer;
                 config.min_depth = min_depth;
                 config.occlusion = occlusion;
                 config.depth_margin = depth_margin;
                 config.min_grazing_sine = min_grazing_sine;
                 config.evidence_decay = evidence_decay;
                 config.class_counts = class_counts;
                 return SemanticProjector(camera, cost_table, skip_table, config);
             }),
             py::arg("camera"), py::arg("cost_by_class"), py::arg("no_update"), py::kw_only(),
             py::arg("elevation_layer") = "elevation", py::arg("min_depth") = 0.3, py::arg("occlusion") = true,
             py::arg("depth_margin") = 0.1, py::arg("min_grazing_sine") = 0.05, py::arg("evidence_decay") = 0.9,
             py::arg("class_counts") = false)
        .def("update", [](SemanticProjector& p, GridMap& map, const py::object& class_mask, const py::object& T_camera_map) {
            auto mask = require_array<std::uint8_t>(class_mask, "class_mask", {-1, -1});
            const Eigen::Isometry3d T = rigid_transform(T_camera_map, "T_camera_map");
            py::gil_scoped_release release;
            return p.update(map, mask.data(), static_cast<int>(mask.shape(1)), static_cast<int>(mask.shape(0)), T);
        }, py::arg("grid_map"), py::arg("class_mask"), py::arg("T_camera_map"))
        .def("update_probabilities", [](SemanticProjector& p, GridMap& map, const py::object& probabilities,
                                        const std::vector<int>& channel_ids, const py::object& T_camera_map) {
            auto probs = require_array<float>(probabilities, "probabilities", {-1, -1, static_cast<py::ssize_t>(channel_ids.size())});
            const Eigen::Isometry3d T = rigid_transform(T_camera_map, "T_camera_map");
            py::gil_scoped_release release;
            return p.update_probabilities(map, probs.data(), static_cast<int>(probs.shape(1)),
                                          static_cast<int>(probs.shape(0)), channel_ids, T);
        }, py::arg("grid_map"), py::arg("probabilities"), py::arg("channel_ids"), py::arg("T_camera_map"),
           "(H, W, K) float32 class probabilities, channel j = raw id channel_ids[j]; see semantic_projector.hpp.")
        .def_property_readonly("counted_classes", &SemanticProjector::counted_classes)
        .def_property_readonly("count_layers", &SemanticProjector::count_layers)
        .def_property_readonly("camera", &SemanticProjector::camera)
        .def_property_readonly("depth_buffer", [](const SemanticProjector& p) {
            const DepthBuffer& d = p.depth_buffer();
            py::array_t<float> out({d.height(), d.width()});
            std::copy(d.data().begin(), d.data().end(), out.mutable_data());
            return out;
        }, "(H, W) float32 copy of the last update's z-buffer (camera z in metres, inf where nothing was drawn).")
        .def_property_readonly_static("output_layers", [](const py::object&) { return SemanticProjector::output_layers(); });
}

}  // namespace hybridtrav::bindings
