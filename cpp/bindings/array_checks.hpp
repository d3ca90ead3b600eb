#pragma once
// Checks shared by all bindings: arrays arrive with the dtype, shape and layout the core expects, or
// the caller gets a ValueError/TypeError naming the argument and what was wrong.
//
// What is accepted (docs/bindings.md has the table):
// - the dtype is compared by *equivalence*, never by object identity: an array that went through
//   pickle (a process pool, Ray, a DataLoader worker) carries a dtype object equal to numpy.float32
//   but not the same object, and it is accepted;
// - read-only (numpy.frombuffer), memory-mapped (numpy.memmap, numpy.load(mmap_mode="r")) and
//   non-contiguous (strided slice, Fortran order) arrays of the right dtype are accepted; the last
//   two are copied into a C-contiguous array first (the only copy made);
// - the right kind and size in the non-native byte order (">f4" on a little-endian machine) is
//   converted to native order: the values are the same, only the bytes are swapped;
// - any other dtype (float64 for float32 points, an integer type, float16...) is refused with a
//   TypeError that names the conversion to make: converting float64 to float32 would round silently.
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

/// True when `dtype` holds the same values as T, possibly in the other byte order (so that a
/// byte-swapping conversion gives T exactly).
template <typename T>
bool same_values_as(const py::dtype& dtype) {
    const py::dtype wanted = py::dtype::of<T>();
    return dtype.equal(wanted) || (!dtype.has_fields() && dtype.kind() == wanted.kind() &&
                                   dtype.itemsize() == wanted.itemsize());
}

/// Require `object` to be a numpy array whose dtype holds T's values, with the given shape (-1 = any
/// extent). Returns a C-contiguous, native-order array: `object` itself when it is one already (also
/// read-only or memory-mapped), else a converted copy (see the header comment).
template <typename T>
using NativeArray = py::array_t<T, py::array::c_style | py::array::forcecast>;

template <typename T>
NativeArray<T> require_array(const py::handle& object, const char* name,
                                                 const std::vector<py::ssize_t>& shape) {
    if (!py::isinstance<py::array>(object)) {
        throw py::type_error(std::string(name) + " must be a numpy array, got " +
                             std::string(py::str(py::type::handle_of(object).attr("__name__"))));
    }
    auto array = py::reinterpret_borrow<py::array>(object);
    if (!same_values_as<T>(array.dtype())) {
        const std::string wanted(py::str(py::dtype::of<T>()));
        throw py::type_error(std::string(name) + " must have dtype " + wanted + ", got " +
                             std::string(py::str(array.dtype())) + " (convert it with .astype(numpy." + wanted +
                             ") if that is what you mean)");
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
    // forcecast only lets the byte-order conversion through: the dtype was checked above.
    auto converted = NativeArray<T>::ensure(array);
    if (!converted) {
        throw py::error_already_set();
    }
    return converted;
}

}  // namespace hybridtrav::bindings
