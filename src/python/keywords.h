#pragma once

// Keywords as command-line flags: the module hands its keywords to the commands' flag tables, so
// that parsing, defaults, checks and messages are the commands' own.

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace trigrasp::python {

namespace py = pybind11;

// An argument vector built from keywords.
struct Argv {
  std::vector<std::string> items;
  void Add(const std::string& flag, const std::string& value);
  // In 17 significant digits, so that the flag reads back to the same double.
  void Add(const std::string& flag, double value);
  void Add(const std::string& flag, long long value);
  void Switch(const std::string& flag, bool on);  // the switch when on
};

// "--cone-edges: cone_edges must be ..." -> "cone_edges: cone_edges must be ...": the command's
// message, naming the keyword instead of the flag.
std::string KeywordMessage(const std::string& message);

// torque_scale as the flag spells it: a name, or a number (not a bool) as Python's repr spells it
// (the record keeps the text: 0.7 is "0.7"). Throws InputError otherwise.
std::string TorqueScaleText(const py::handle& value);

// torsion as the flag spells it: None (the default, ""), a length (a number, as repr spells it)
// or a multiple of rho ("0.05rho"). Throws InputError otherwise.
std::string TorsionText(const py::handle& value);

// finger_order as the flag spells it: "random", "4,1,2,3", or a sequence of 1-based fingers.
// Throws InputError otherwise.
std::string FingerOrderText(const py::handle& value);

}  // namespace trigrasp::python
