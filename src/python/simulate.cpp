// trigrasp.simulate: the signature and docstring from simulate's option table (no MuJoCo
// needed), the run in the extension module trigrasp_simulate, imported on the first call, so
// that `import trigrasp` works on a build without MuJoCo.
#include <string>

#include "app/simulate.h"
#include "bindings.h"

namespace trigrasp::python {

const Signature& SimulateSignature() {
  static const Signature signature = [] {
    app::SimulateSetup setup;
    return Signature(
        "simulate",
        {{"mesh", "str", "the mesh file, in metres (a closed mesh)", ""},
         {"result", "str | dict | Result | list",
          "the grasps: a result file (a record of plan, plan-jaw, sample, smooth or plan-cloud, or "
          "JSON Lines of them), a record (dict or Result) or a list of them",
          ""}},
        app::SimulateTable(&setup), "dict | list[dict]");
  }();
  return signature;
}

namespace {

constexpr const char* kSimulateIntro =
    R"(Checks grasps in physics (MuJoCo): held, the disturbances they resist, q_sim.

As `trigrasp simulate MESH RESULT`: the object a free body with the closed mesh's mass and
inertia, one thin prism per triangle as its collision shape, each contact a fingertip sphere on
a spring along -n; the settle, gravity along +-x, +-y, +-z and the wrench test (see `trigrasp
simulate --help`). Returns the command's record per grasp: a dict for one record, a list for
several. The keywords are the command's, in metres, kilograms, newtons and seconds.)";

constexpr const char* kSimulateOutro =
    R"(Raises ValueError with the command's message and TypeError for a keyword the function does
not take; RuntimeError when this trigrasp was built without MuJoCo (apt-get install
libmujoco-dev, then build again). The GIL is released while simulating.)";

py::object Simulate(const py::args& args, const py::kwargs& kwargs) {
  SimulateSignature().Bind(args, kwargs);  // the keywords' errors, with or without MuJoCo
  py::module_ physics;
  try {
    physics = py::module_::import("trigrasp_simulate");
  } catch (const py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    throw std::runtime_error(
        "trigrasp.simulate: this trigrasp was built without MuJoCo (apt-get install "
        "libmujoco-dev, then build again)");
  }
  return physics.attr("run")(*args, **kwargs);
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("simulate", &Simulate, SimulateSignature().Doc(kSimulateIntro, kSimulateOutro).c_str());
}

}  // namespace trigrasp::python
