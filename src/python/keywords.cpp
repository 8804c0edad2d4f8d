#include "keywords.h"

#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::python {

void Argv::Add(const std::string& flag, const std::string& value) {
  items.push_back(flag);
  items.push_back(value);
}

void Argv::Add(const std::string& flag, double value) { Add(flag, FormatFull(value)); }

void Argv::Add(const std::string& flag, long long value) { Add(flag, std::to_string(value)); }

void Argv::Switch(const std::string& flag, bool on) {
  if (on) items.push_back(flag);
}

std::string KeywordMessage(const std::string& message) {
  const std::size_t colon = message.find(": ");
  if (message.rfind("--", 0) != 0 || colon == std::string::npos) return message;
  std::string name = message.substr(2, colon - 2);
  for (char& c : name) c = c == '-' ? '_' : c;
  return name + message.substr(colon);
}

std::string TorqueScaleText(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if ((py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) &&
      !py::isinstance<py::bool_>(value)) {
    // As a Python user writes the number (the record keeps the scale as it was spelt).
    return py::repr(value).cast<std::string>();
  }
  throw InputError("torque_scale: expected max_radius, mean_radius, unit or a number, got " +
                   py::repr(value).cast<std::string>());
}

std::string TorsionText(const py::handle& value) {
  if (value.is_none()) return "";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if ((py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) &&
      !py::isinstance<py::bool_>(value)) {
    return py::repr(value).cast<std::string>();
  }
  throw InputError("torsion: expected None, a length or a multiple of rho like \"0.05rho\", got " +
                   py::repr(value).cast<std::string>());
}

std::string FingerOrderText(const py::handle& value) {
  const std::string expected =
      "finger_order: expected \"random\" or 1-based fingers like [4] or [4, 1, 2, 3], got " +
      py::repr(value).cast<std::string>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (!py::isinstance<py::sequence>(value)) throw InputError(expected);
  std::string text;
  for (const py::handle item : value.cast<py::sequence>()) {
    if (!py::isinstance<py::int_>(item) || py::isinstance<py::bool_>(item)) {
      throw InputError(expected);
    }
    text += (text.empty() ? "" : ",") + std::to_string(item.cast<long long>());
  }
  return text;
}

}  // namespace trigrasp::python
