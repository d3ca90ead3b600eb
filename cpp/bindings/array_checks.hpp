#pragma once
// Checks shared by all bindings: arrays arrive with the dtype, shape and layout the core expects, or
// the caller gets a ValueError/TypeError naming the argument and what was wrong.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <sstream>
#include <string>
#include <vector>

namespace hybridtrav::bindings {

namespace py = pybind11;

inline std::string shape_string(const py::array& array) {
    std::ostringstream out;
    out << "(";
    for (py::ssize_t i = 0; i < array.ndim(); ++i) {
        out << (i ? ", " : "") << array.shape(i);
    }
    out << (array.ndim() == 1 ? ",)" : ")");
    return out.str();
}

/// Require `object` to be a numpy array of dtype T with the given shape (-1 = any extent).
/// Non-contiguous arrays are refused rather than silently copied, except when `allow_copy`.
template <typename T>
py::array_t<T, py::array::c_style> require_array(const py::handle& object, const char* name,
                                                 const std::vector<py::ssize_t>& shape, bool allow_copy = false) {
    if (!py::isinstance<py::array>(object)) {
        throw py::type_error(std::string(name) + " must be a numpy array, got " +
                             std::string(py::str(py::type::handle_of(object).attr("__name__"))));
    }
    auto array = py::reinterpret_borrow<py::array>(object);
    if (!array.dtype().is(py::dtype::of<T>())) {
        throw py::type_error(std::string(name) + " must have dtype " + std::string(py::str(py::dtype::of<T>())) +
                             ", got " + std::string(py::str(array.dtype())));
    }
    bool shape_ok = array.ndim() == static_cast<py::ssize_t>(shape.size());
    for (std::size_t i = 0; shape_ok && i < shape.size(); ++i) {
        shape_ok = shape[i] < 0 || array.shape(static_cast<py::ssize_t>(i)) == shape[i];
    }
    if (!shape_ok) {
        std::ostringstream expected;
        expected << "(";
        for (std::size_t i = 0; i < shape.size(); ++i) {
            expected << (i ? ", " : "") << (shape[i] < 0 ? std::string("N") : std::to_string(shape[i]));
        }
        expected << (shape.size() == 1 ? ",)" : ")");
        throw py::value_error(std::string(name) + " must have shape " + expected.str() + ", got " +
                              shape_string(array));
    }
    const bool contiguous = (array.flags() & py::array::c_style) != 0;
    if (!contiguous && !allow_copy) {
        throw py::value_error(std::string(name) +
                              " must be C-contiguous (use numpy.ascontiguousarray); got a strided view");
    }
    return py::array_t<T, py::array::c_style>::ensure(array);
}

}  // namespace hybridtrav::bindings
