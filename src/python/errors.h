#pragma once

// The translation of the library's errors into Python's, registered by every extension module of
// the package (each holds its own copy of the library, hence of its exception types).

#include <pybind11/pybind11.h>

namespace trigrasp::python {

// OptionError -> ValueError "OPTION: why"; InputError -> ValueError "why".
void RegisterErrors();

}  // namespace trigrasp::python
