#pragma once

// The pieces of the `trigrasp` Python module (module.cpp puts them together).

#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "app/mesh_input.h"
#include "keywords.h"

namespace trigrasp::python {

namespace py = pybind11;

// trigrasp.Mesh: a repaired triangle mesh, immutable, shared by the results planned on it.
struct Mesh {
  std::shared_ptr<const app::MeshInput> input;  // its path is "" for a mesh built from arrays

  const TriangleMesh& mesh() const { return input->mesh; }
};

// The Mesh a call gave as `name`; TypeError "FUNCTION(): NAME must be a trigrasp.Mesh, got T"
// otherwise.
const Mesh& MeshArgument(const Call& call, const std::string& name, const std::string& function);

void BindMesh(py::module_& m);     // Mesh, load
void BindPlan(py::module_& m);     // plan, plan_jaw, sample, Result
void BindQuality(py::module_& m);  // quality, min_mu, quality_of_wrenches
void BindView(py::module_& m);     // view
// load_labels, to_graspnet, from_graspnet, to_acronym, from_acronym
void BindLabels(py::module_& m);
void BindSimulate(py::module_& m);  // simulate (its run in the module trigrasp_simulate)

// trigrasp.simulate's signature, from simulate's option table.
const Signature& SimulateSignature();

}  // namespace trigrasp::python
