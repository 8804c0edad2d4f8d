#pragma once

// The module's conversions: numpy arrays in (checked once, here, in the library's words) and
// JSON records out as Python objects.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace trigrasp::python {

namespace py = pybind11;

using DoubleArray = py::array_t<double, py::array::c_style>;
using IndexArray = py::array_t<std::int64_t, py::array::c_style>;

// `value` as a C-contiguous float64 array (one copy when it is another dtype, non-contiguous or
// Fortran-ordered; none otherwise). Accepts floating dtypes up to 64 bits and integer dtypes.
// Throws InputError "NAME: expected an array of numbers, got dtype D" otherwise.
DoubleArray AsDoubleArray(const py::handle& value, const std::string& name);

// `value` as a C-contiguous int64 array. Accepts integer dtypes only (a float array of indices
// is refused rather than truncated). Throws InputError "NAME: expected an integer array, got
// dtype D"; a uint64 value beyond int64 is refused as out of range.
IndexArray AsIndexArray(const py::handle& value, const std::string& name);

// "(5, 2)": an array's shape as numpy prints it.
std::string ShapeText(const py::array& a);

// Throws InputError "NAME: expected shape WANT, got (…)" unless `ok`.
void RequireShape(bool ok, const py::array& a, const std::string& name, const std::string& want);

// A JSON value as the Python object json.loads would give for its text: dict, list, str, int,
// float, bool or None.
py::object ToPython(const nlohmann::json& value);
py::object ToPython(const nlohmann::ordered_json& value);

// A new numpy array holding a copy of `values`, with this shape.
py::array_t<double> NewArray(const std::vector<double>& values, std::vector<py::ssize_t> shape);
py::array_t<std::int64_t> NewIndexArray(const std::vector<std::int64_t>& values,
                                        std::vector<py::ssize_t> shape);

}  // namespace trigrasp::python
