#pragma once
// One function per bound concept; module.cpp calls them all. Each lives in its own bind_*.cpp.
#include <pybind11/pybind11.h>

namespace hybridtrav::bindings {

void bind_grid_map(pybind11::module_& m);
void bind_camera(pybind11::module_& m);
void bind_semantic_projector(pybind11::module_& m);
void bind_elevation_mapper(pybind11::module_& m);
void bind_geometry(pybind11::module_& m);
void bind_global_map(pybind11::module_& m);
void bind_planner(pybind11::module_& m);
void bind_risk(pybind11::module_& m);

}  // namespace hybridtrav::bindings
