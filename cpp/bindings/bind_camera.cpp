// Python binding of PinholeCamera: numpy in and out, ValueError/TypeError naming the argument.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "array_checks.hpp"
#include "bindings.hpp"
#include "hybridtrav/camera.hpp"

namespace hybridtrav::bindings {
namespace {

constexpr const char* kCameraDoc = R"doc(A pinhole camera with OpenCV's plumb-bob distortion.

PinholeCamera(K, width, height, distortion=None): K is the 3x3 matrix [[fx, 0, cx], [0, fy, cy],
[0, 0, 1]] in pixels for a width x height image; distortion is None or (k1, k2, p1, p2[, k3]) in
OpenCV's order. Points are in the camera's optical frame (x right, y down, z forward, metres).

Pixel convention (OpenCV's): (0, 0) is the centre of the top-left pixel; pixel (i, j) covers
u in [i - 0.5, i + 0.5), v in [j - 0.5, j + 0.5). Points beyond the radius where the distortion
polynomial folds back (see max_radius_squared) are not projectable.)doc";

/// A numeric array-like converted to float64 with the given shape, or a clear error.
py::array_t<double, py::array::c_style> as_double_array(const py::handle& object, const char* name,
                                                         const std::vector<py::ssize_t>& shape) {
    py::array array = py::array::ensure(object);
    if (!array) throw py::type_error(std::string(name) + " must be array-like of numbers");
    const char kind = array.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u') {
        throw py::type_error(std::string(name) + " must hold numbers, got dtype " + std::string(py::str(array.dtype())));
    }
    py::array_t<double, py::array::c_style> converted = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
    bool ok = converted.ndim() == static_cast<py::ssize_t>(shape.size());
    for (std::size_t i = 0; ok && i < shape.size(); ++i) ok = shape[i] < 0 || converted.shape(static_cast<py::ssize_t>(i)) == shape[i];
    if (!ok) {
        std::string expected = "(";
        for (std::size_t i = 0; i < shape.size(); ++i) expected += (i ? ", " : "") + (shape[i] < 0 ? std::string("N") : std::to_string(shape[i]));
        throw py::value_error(std::string(name) + " must have shape " + expected + (shape.size() == 1 ? ",)" : ")") +
                              ", got " + shape_string(converted));
    }
    return converted;
}

Distortion distortion_from(const py::object& object) {
    Distortion d;
    if (object.is_none()) return d;
    auto coefficients = as_double_array(object, "distortion", {-1});
    const auto n = coefficients.shape(0);
    if (n != 4 && n != 5) {
        throw py::value_error("distortion must hold the plumb-bob coefficients (k1, k2, p1, p2) or (k1, k2, p1, p2, k3); "
                              "got " + std::to_string(n) + " values (OpenCV's rational and thin-prism models are not supported)");
    }
    const double* c = coefficients.data();
    d.k1 = c[0];
    d.k2 = c[1];
    d.p1 = c[2];
    d.p2 = c[3];
    d.k3 = n == 5 ? c[4] : 0.0;
    return d;
}

template <typename T>
py::tuple project_points(const PinholeCamera& camera, const py::array& points) {
    auto input = require_array<T>(points, "points_camera", {-1, 3});
    const auto n = input.shape(0);
    py::array_t<float> uv({n, py::ssize_t{2}});
    py::array_t<bool> valid(n);
    const T* in = input.data();
    float* out = uv.mutable_data();
    bool* ok = valid.mutable_data();
    {
        py::gil_scoped_release release;
        for (py::ssize_t i = 0; i < n; ++i) {
            const Eigen::Vector3d p(in[3 * i], in[3 * i + 1], in[3 * i + 2]);
            Eigen::Vector2d q;
            const bool on_plane = p.allFinite() && camera.project_to_plane(p, q);
            out[2 * i] = on_plane ? static_cast<float>(q.x()) : std::numeric_limits<float>::quiet_NaN();
            out[2 * i + 1] = on_plane ? static_cast<float>(q.y()) : std::numeric_limits<float>::quiet_NaN();
            ok[i] = on_plane && camera.in_image(q);
        }
    }
    return py::make_tuple(uv, valid);
}

}  // namespace

void bind_camera(py::module_& m) {
    py::class_<PinholeCamera>(m, "PinholeCamera", kCameraDoc)
        .def(py::init([](const py::object& K, int width, int height, const py::object& distortion) {
                 auto k = as_double_array(K, "K", {3, 3});
                 const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> matrix(k.data());
                 return PinholeCamera(matrix, width, height, distortion_from(distortion));
             }),
             py::arg("K"), py::arg("width"), py::arg("height"), py::arg("distortion") = py::none())
        .def_property_readonly("K", &PinholeCamera::K, "3x3 camera matrix (float64).")
        .def_property_readonly("width", &PinholeCamera::width)
        .def_property_readonly("height", &PinholeCamera::height)
        .def_property_readonly("fx", &PinholeCamera::fx)
        .def_property_readonly("fy", &PinholeCamera::fy)
        .def_property_readonly("cx", &PinholeCamera::cx)
        .def_property_readonly("cy", &PinholeCamera::cy)
        .def_property_readonly("distortion", [](const PinholeCamera& c) {
            const Distortion& d = c.distortion();
            return Eigen::Matrix<double, 5, 1>(d.k1, d.k2, d.p1, d.p2, d.k3);
        }, "(k1, k2, p1, p2, k3) as a float64 array.")
        .def_property_readonly("max_radius_squared", &PinholeCamera::max_radius_squared,
                               "Largest (x/z)^2 + (y/z)^2 at which the distortion is one-to-one (inf if never folds).")
        .def("project", [](const PinholeCamera& c, const py::object& object) {
            // Sequences (lists) become float64 arrays; arrays must already be float32 or float64.
            const py::array points = py::isinstance<py::array>(object)
                                         ? py::reinterpret_borrow<py::array>(object)
                                         : py::array(as_double_array(object, "points_camera", {-1, 3}));
            // By equivalence, not identity (pickled arrays); other byte orders are converted.
            if (same_values_as<float>(points.dtype())) return project_points<float>(c, points);
            if (same_values_as<double>(points.dtype())) return project_points<double>(c, points);
            throw py::type_error("points_camera must have dtype float32 or float64, got " + std::string(py::str(points.dtype())));
        }, py::arg("points_camera"),
           "Project (N, 3) camera-frame points: returns (uv (N, 2) float32, valid (N,) bool). valid: in front of the\n"
           "camera (z > 1e-6) and inside the image. uv is given for every projectable point, also outside the image;\n"
           "NaN behind the camera or beyond the fold radius.")
        .def("scaled", &PinholeCamera::scaled, py::arg("width"), py::arg("height"),
             "The camera for the image resized to width x height: fx' = fx * sx, cx' = (cx + 0.5) * sx - 0.5.")
        .def("__repr__", [](const PinholeCamera& c) {
            return "PinholeCamera(fx=" + std::to_string(c.fx()) + ", fy=" + std::to_string(c.fy()) + ", cx=" +
                   std::to_string(c.cx()) + ", cy=" + std::to_string(c.cy()) + ", width=" + std::to_string(c.width()) +
                   ", height=" + std::to_string(c.height()) + (c.distortion().is_zero() ? "" : ", distorted") + ")";
        });
}

}  // namespace hybridtrav::bindings
