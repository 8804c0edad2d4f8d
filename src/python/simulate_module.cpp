// The extension module trigrasp_simulate: trigrasp.simulate's run, linked with MuJoCo, imported by
// the trigrasp module on the first call of trigrasp.simulate (simulate.cpp).
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "app/simulate.h"
#include "bindings.h"
#include "convert.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

// The records a `result` argument gives: a path's (RunSimulate), or dicts and Results.
std::vector<nlohmann::json> Records(const py::object& result, bool* single) {
  py::module_ json = py::module_::import("json");
  auto one = [&](const py::handle& item) {
    py::object record = py::reinterpret_borrow<py::object>(item);
    if (py::hasattr(record, "to_dict")) record = record.attr("to_dict")();
    if (!py::isinstance<py::dict>(record)) {
      throw py::type_error("simulate(): result must be a path, a dict, a Result or a list of them");
    }
    return nlohmann::json::parse(py::str(json.attr("dumps")(record)).cast<std::string>());
  };
  if (py::isinstance<py::list>(result) || py::isinstance<py::tuple>(result)) {
    *single = false;
    std::vector<nlohmann::json> records;
    for (const py::handle& item : result) records.push_back(one(item));
    return records;
  }
  *single = true;
  return {one(result)};
}

py::object Run(const py::args& args, const py::kwargs& kwargs) {
  const Call call = SimulateSignature().Bind(args, kwargs);
  app::SimulateSetup setup;
  app::OptionTable table = app::SimulateTable(&setup);
  Signature::Apply(call, &table);
  const py::object mesh = call.parameters.at("mesh");
  if (!py::isinstance<py::str>(mesh)) throw py::type_error("simulate(): mesh must be a path (str)");
  const std::string mesh_path = mesh.cast<std::string>();
  const py::object result = call.parameters.at("result");
  std::vector<nlohmann::json> out;
  bool single = true;
  if (py::isinstance<py::str>(result)) {
    const std::string path = result.cast<std::string>();
    py::gil_scoped_release release;
    app::SimulateOutput o = app::RunSimulate(mesh_path, path, setup);
    out = std::move(o.records);
    single = o.single;
  } else {
    const std::vector<nlohmann::json> records = Records(result, &single);
    py::gil_scoped_release release;
    out = app::SimulateRecords(mesh_path, records, "result", single, setup);
  }
  if (single) return ToPython(out.front());
  py::list list;
  for (const nlohmann::json& r : out) list.append(ToPython(r));
  return std::move(list);
}

}  // namespace
}  // namespace trigrasp::python

PYBIND11_MODULE(trigrasp_simulate, m) {
  namespace py = pybind11;
  m.doc() = "trigrasp.simulate's run (MuJoCo); call trigrasp.simulate, not this module.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const trigrasp::OptionError& e) {
      PyErr_SetString(PyExc_ValueError, (e.option() + ": " + e.what()).c_str());
    } catch (const trigrasp::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("run", &trigrasp::python::Run);
}
