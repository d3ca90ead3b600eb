// hybridtrav._core: the compiled core. Kept thin: argument checking and conversion only; the
// behaviour lives in the C++ library.
#include "bindings.hpp"

PYBIND11_MODULE(_core, m) {
    m.doc() = "hybridtrav compiled core (C++): grid maps, elevation mapping, geometry, projection";
    hybridtrav::bindings::bind_grid_map(m);
    hybridtrav::bindings::bind_camera(m);
    hybridtrav::bindings::bind_semantic_projector(m);
    hybridtrav::bindings::bind_elevation_mapper(m);
    hybridtrav::bindings::bind_geometry(m);
    hybridtrav::bindings::bind_global_map(m);
    hybridtrav::bindings::bind_planner(m);
    hybridtrav::bindings::bind_risk(m);
}
