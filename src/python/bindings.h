#pragma once

// The pieces of the `trigrasp` Python module (module.cpp puts them together).

#include <pybind11/pybind11.h>

#include <memory>

#include "cli/mesh_input.h"

namespace trigrasp::python {

namespace py = pybind11;

// trigrasp.Mesh: a repaired triangle mesh, immutable, shared by the results planned on it.
struct Mesh {
  std::shared_ptr<const cli::MeshInput> input;  // its path is "" for a mesh built from arrays

  const TriangleMesh& mesh() const { return input->mesh; }
};

void BindMesh(py::module_& m);     // Mesh, load
void BindPlan(py::module_& m);     // plan, sample, PlanResult, SampleResult
void BindQuality(py::module_& m);  // quality, quality_of_wrenches

}  // namespace trigrasp::python
