// trigrasp.view: a result on its mesh as one self-contained HTML page (app/view.h), as
// `trigrasp view` writes it.
#include <pybind11/pybind11.h>

#include <filesystem>
#include <string>

#include "app/view.h"
#include "bindings.h"
#include "keywords.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

namespace fs = std::filesystem;

const Signature& ViewSignature() {
  static const Signature signature = [] {
    app::ViewOptions view;
    app::OptionTable table = app::ViewTable(&view);
    table["out"].none_default = true;
    table["out"].doc = "the page's file; None: the page is returned as a str";
    return Signature(
        "view",
        {{"mesh", "Mesh | str",
          "the mesh (a Mesh, or a mesh file); alone, a labels file (trigrasp label's "
          "OUT/objects/NAME.h5) whose object is its mesh",
          ""},
         {"result", "Result | dict | str | None",
          "a result of plan, plan_jaw, sample, smooth or plan_cloud, its record (to_dict()), a "
          "result file of the commands (JSON, or JSON Lines with episode), or a labels file (the "
          "mesh then the file's object, which it must be)",
          "", "None"}},
        table, "str");
  }();
  return signature;
}

// The viewer's script beside the package: PREFIX/share/trigrasp/viewer.js for the installed
// package (PREFIX/lib/python3/dist-packages/trigrasp), BUILD/share/trigrasp/viewer.js in the build
// tree (BUILD/python/trigrasp): the first folder above the package that holds it.
std::string ViewerAsset() {
  const std::string module_file =
      py::module_::import("trigrasp._core").attr("__file__").cast<std::string>();
  for (fs::path dir = fs::path(module_file).parent_path(); dir.has_relative_path();
       dir = dir.parent_path()) {
    const fs::path asset = dir / "share" / "trigrasp" / "viewer.js";
    std::error_code error;
    if (fs::exists(asset, error)) return asset.string();
  }
  throw InputError(
      "the viewer asset share/trigrasp/viewer.js is missing beside the trigrasp package: it is "
      "built from three.js when Node.js and npm are installed (apt-get install nodejs npm), then "
      "cmake --build again");
}

// A str of a str or an os.PathLike, else None.
py::object PathOf(const py::object& x) {
  py::object path = x;
  if (!py::isinstance<py::str>(path) && py::hasattr(path, "__fspath__")) {
    path = py::module_::import("os").attr("fspath")(path);
  }
  return py::isinstance<py::str>(path) ? path : py::none();
}

py::object View(const py::args& args, const py::kwargs& kwargs) {
  const Call call = ViewSignature().Bind(args, kwargs);
  app::ViewOptions view;
  app::OptionTable table = app::ViewTable(&view);
  Signature::Apply(call, &table);
  const bool to_file = call.options.count("out") > 0;
  if (to_file && view.out.empty()) throw InputError("out: expected a file, got ''");

  // A labels file: drawn by the _label module (libhdf5), the mesh found from the file or given.
  const py::object& first = call.parameters.at("mesh");
  const auto given = call.parameters.find("result");
  const py::object second = given == call.parameters.end() ? py::none() : given->second;
  const py::object labels = PathOf(second.is_none() ? first : second);
  if (!labels.is_none() && app::LooksLikeHdf5(labels.cast<std::string>())) {
    if (view.episode) throw InputError("episode: only for a result file of JSON Lines");
    std::string mesh_path;
    if (!second.is_none()) {
      if (py::isinstance<Mesh>(first)) {
        mesh_path = first.cast<const Mesh&>().input->path;
      } else if (!PathOf(first).is_none()) {
        mesh_path = PathOf(first).cast<std::string>();
      } else {
        throw py::type_error(
            "view(): mesh must be a trigrasp.Mesh or a str, got " +
            py::str(py::type::handle_of(first).attr("__name__")).cast<std::string>());
      }
    }
    const py::object top = view.top ? py::object(py::int_(*view.top)) : py::object(py::none());
    const std::string page =
        py::module_::import("trigrasp._label")
            .attr("_view_labels")(labels, mesh_path, top, view.negatives, ViewerAsset())
            .cast<std::string>();
    if (!to_file) return py::str(page);
    {
      py::gil_scoped_release release;
      app::WriteViewPage(view.out, page);
    }
    return py::str(view.out);
  }
  if (second.is_none()) {
    throw py::type_error("view() missing required argument: 'result'");
  }
  if (view.top) throw InputError("top: only for a labels file (HDF5)");
  if (view.negatives) throw InputError("negatives: only for a labels file (HDF5)");

  // The mesh: a Mesh as it is, or its file loaded as the command loads it (once the record says
  // how its command read it).
  const py::object& mesh_arg = call.parameters.at("mesh");
  std::shared_ptr<const app::MeshInput> input;
  std::string mesh_path;
  if (py::isinstance<Mesh>(mesh_arg)) {
    input = mesh_arg.cast<const Mesh&>().input;
  } else {
    py::object path = mesh_arg;
    if (!py::isinstance<py::str>(path) && py::hasattr(path, "__fspath__")) {
      path = py::module_::import("os").attr("fspath")(path);
    }
    if (!py::isinstance<py::str>(path)) {
      throw py::type_error(
          "view(): mesh must be a trigrasp.Mesh or a str, got " +
          py::str(py::type::handle_of(mesh_arg).attr("__name__")).cast<std::string>());
    }
    mesh_path = path.cast<std::string>();
  }

  // The record: a result file read as the command reads it, or a result's record.
  const py::object& result = second;
  nlohmann::json record;
  std::string result_path;
  py::object file = result;
  if (!py::isinstance<py::str>(file) && py::hasattr(file, "__fspath__")) {
    file = py::module_::import("os").attr("fspath")(file);
  }
  if (py::isinstance<py::str>(file)) {
    result_path = file.cast<std::string>();
    record = app::ReadResultRecord(result_path, view.episode);
  } else {
    if (view.episode) throw InputError("episode: only for a result file of JSON Lines");
    py::object dict = py::hasattr(result, "to_dict") ? result.attr("to_dict")() : result;
    if (!py::isinstance<py::dict>(dict)) {
      throw py::type_error(
          "view(): result must be a result, its to_dict() or a result file's path, got " +
          py::str(py::type::handle_of(result).attr("__name__")).cast<std::string>());
    }
    const std::string text = py::module_::import("json").attr("dumps")(dict).cast<std::string>();
    record = nlohmann::json::parse(text);
    result_path = "result";
  }
  const std::string asset = ViewerAsset();
  std::string page;
  {
    py::gil_scoped_release release;
    if (!input) {
      input = std::make_shared<const app::MeshInput>(
          app::LoadMeshInput(mesh_path, "", app::RecordMeshOptions(record, result_path)));
    }
    app::CheckSameMesh(record, *input, result_path);
    const nlohmann::json data = app::PageData(record, *input, result_path);
    page = app::ViewPage(data, app::ReadFileText(asset, "the viewer asset"));
    if (to_file) app::WriteViewPage(view.out, page);
  }
  if (to_file) return py::str(view.out);
  return py::str(page);
}

constexpr const char* kViewIntro =
    R"(A result on its mesh as one self-contained HTML page (three.js inlined, offline).

The page `trigrasp view MESH RESULT` writes, byte for byte: the mesh shaded, each contact with
its normal and friction cone, the paths (trace=True), a jaw's gripper (fingers and palm), and a
panel with q and the settings. Returns the page as a str; with out=FILE writes it there (only a
page of trigrasp view, or nothing, is replaced) and returns FILE. A result made on another mesh
is refused.

view(LABELS) or view(mesh, LABELS), LABELS a labels file of trigrasp.label: the page of
`trigrasp view [MESH] LABELS`, its top best positives (top=10 by default) and with
negatives=True its top best negatives, each jaw grasp as its gripper with the palm, each
n-finger grasp as its contacts (docs/formats.md; needs the trigrasp._label module).)";

constexpr const char* kRaises =
    R"(Raises ValueError with the command's message (a result file that is not a trigrasp result,
a result of another mesh), and TypeError for a keyword the function does not take (naming the
nearest one) or a value of the wrong type.)";

}  // namespace

void BindView(py::module_& m) {
  m.def("view", &View, ViewSignature().Doc(kViewIntro, kRaises).c_str());
}

}  // namespace trigrasp::python
