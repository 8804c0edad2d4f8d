#include "errors.h"

#include <exception>
#include <string>

#include "trigrasp/error.h"

namespace trigrasp::python {

void RegisterErrors() {
  // Global: it also serves a module that registers none (trigrasp_simulate).
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const OptionError& e) {
      // What the library finds where it is called (a torque scale out of range for the mesh),
      // named by its option: the keyword.
      PyErr_SetString(PyExc_ValueError, (e.option() + ": " + e.what()).c_str());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace trigrasp::python
