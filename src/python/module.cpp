// trigrasp._core, the `trigrasp` package's core: the library and the application layer on numpy
// arrays (README, "Quick start: Python"; docs/python.md).
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "errors.h"

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  // Each function's docstring starts with its signature, written from its option table
  // (keywords.h): the functions take *args and **kwargs, so that an unknown keyword is refused in
  // words, naming the nearest one.
  py::options options;
  options.disable_function_signatures();
  m.doc() = R"(Global grasp planning on triangle meshes.

    mesh = trigrasp.load("part.stl")              # or trigrasp.Mesh(V, F)
    r = trigrasp.plan(mesh, fingers=4, mu=0.5, seed=1)
    r.q, r.force_closure, r.faces, r.bary, r.points, r.normals, r.to_dict()
    q = trigrasp.quality(mesh, faces, bary)       # (B, n), (B, n, 2) -> (B,)
    q = trigrasp.quality_of_wrenches(W)           # (6, k) -> float, (B, 6, k) -> (B,)

The same planner, defaults and results as the `trigrasp` command line; a bad value raises
ValueError with the command's message, its keyword first, and a keyword a function does not take
raises TypeError naming the nearest one.)";
  m.attr("__version__") = TRIGRASP_VERSION;
  trigrasp::python::RegisterErrors();
  trigrasp::python::BindMesh(m);
  trigrasp::python::BindPlan(m);
  trigrasp::python::BindQuality(m);
  trigrasp::python::BindView(m);
  trigrasp::python::BindLabels(m);
  trigrasp::python::BindSimulate(m);
}
