#include "convert.h"

#include <cmath>
#include <limits>

#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

// numpy's name of a dtype: "float64", "complex128", "object".
std::string DtypeName(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

py::array AsArray(const py::handle& value, const std::string& name) {
  py::array a = py::array::ensure(value);
  if (!a) {
    PyErr_Clear();
    throw InputError(name + ": expected a numpy array (or a nested list of numbers)");
  }
  return a;
}

template <typename Json>
py::object JsonToPython(const Json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.template get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.template get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.template get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      // As the command writes it: JSON has no infinity or NaN, a record's -inf q is null.
      const double x = value.template get<double>();
      if (!std::isfinite(x)) return py::none();
      return py::float_(x);
    }
    case nlohmann::json::value_t::string:
      return py::str(value.template get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list(value.size());
      for (std::size_t i = 0; i < value.size(); ++i) list[i] = JsonToPython(value[i]);
      return std::move(list);
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = value.begin(); it != value.end(); ++it) {
        dict[py::str(it.key())] = JsonToPython(it.value());
      }
      return std::move(dict);
    }
    default:  // binary and discarded values: never in a record
      return py::none();
  }
}

}  // namespace

DoubleArray AsDoubleArray(const py::handle& value, const std::string& name) {
  const py::array a = AsArray(value, name);
  const char kind = a.dtype().kind();
  const bool floating = kind == 'f' && a.dtype().itemsize() <= 8;
  if (!floating && kind != 'i' && kind != 'u') {
    throw InputError(name + ": expected an array of numbers, got dtype " + DtypeName(a));
  }
  return DoubleArray::ensure(a);
}

IndexArray AsIndexArray(const py::handle& value, const std::string& name) {
  const py::array a = AsArray(value, name);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw InputError(name + ": expected an integer array, got dtype " + DtypeName(a));
  }
  if (kind == 'u' && a.dtype().itemsize() == 8) {
    const auto u = py::array_t<std::uint64_t, py::array::c_style>::ensure(a);
    const std::uint64_t* p = u.data();
    for (py::ssize_t i = 0; i < u.size(); ++i) {
      if (p[i] > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
        throw InputError(name + ": " + std::to_string(p[i]) + " is out of range");
      }
    }
  }
  return IndexArray::ensure(a);
}

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    text += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

void RequireShape(bool ok, const py::array& a, const std::string& name, const std::string& want) {
  if (!ok) throw InputError(name + ": expected shape " + want + ", got " + ShapeText(a));
}

py::object ToPython(const nlohmann::json& value) { return JsonToPython(value); }
py::object ToPython(const nlohmann::ordered_json& value) { return JsonToPython(value); }

py::array_t<double> NewArray(const std::vector<double>& values, std::vector<py::ssize_t> shape) {
  py::array_t<double> a(shape);
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

py::array_t<std::int64_t> NewIndexArray(const std::vector<std::int64_t>& values,
                                        std::vector<py::ssize_t> shape) {
  py::array_t<std::int64_t> a(shape);
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

}  // namespace trigrasp::python
