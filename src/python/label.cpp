// trigrasp._label: trigrasp.label, grasp labels for a data set (HDF5), an extension module of its
// own so that `import trigrasp` does not load libhdf5 (trigrasp/__init__.py imports it when label
// is first used). A thin face of app/label.h: the same files as `trigrasp label`.
#include <pybind11/pybind11.h>

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/label.h"
#include "app/label_store.h"
#include "app/label_view.h"
#include "app/view.h"
#include "convert.h"
#include "errors.h"
#include "keywords.h"
#include "record_result.h"
#include "trigrasp/check.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

// label's options of every planner, `out` not required (merge= needs none), nor what only a
// planner requires: those are checked once the planner is known.
const Signature& LabelSignature() {
  static const Signature signature = [] {
    std::vector<app::LabelSetup> setups(app::LabelPlanners().size());
    std::vector<app::OptionTable> tables;
    for (std::size_t i = 0; i < setups.size(); ++i) {
      tables.push_back(app::LabelTable(app::LabelPlanners()[i], &setups[i]));
      for (const app::Option& o : tables.back().options()) {
        if (o.required) tables.back()[o.name].required = false;
      }
    }
    // A keyword only some planners take says which, as label's --help does.
    std::map<std::string, std::vector<std::string>> planners_of;
    for (std::size_t i = 0; i < tables.size(); ++i) {
      for (const app::Option& o : tables[i].options()) {
        if (o.in_python()) planners_of[o.name].push_back("'" + app::LabelPlanners()[i] + "'");
      }
    }
    for (app::OptionTable& t : tables) {
      for (const app::Option& o : t.options()) {
        const std::vector<std::string>& planners = planners_of[o.name];
        if (!o.in_python() || planners.size() == app::LabelPlanners().size()) continue;
        t[o.name].doc =
            (o.doc.empty() ? o.help : o.doc) + " (with planner=" + app::OneOf(planners) + ")";
      }
    }
    std::vector<const app::OptionTable*> pointers;
    for (const app::OptionTable& t : tables) pointers.push_back(&t);
    return Signature("label",
                     {{"input", "str | list",
                       "a folder (every .off, .obj, .stl and .ply below it), a manifest file, or a "
                       "list of meshes (paths, trigrasp.Mesh loaded from files, or (path, scale) "
                       "pairs); None with merge",
                       "", "None"}},
                     pointers, "list[dict]");
  }();
  return signature;
}

// The manifest line of one entry of a list: its absolute path, and its scale when given.
std::string ManifestLine(const py::handle& entry) {
  std::string scale;
  py::object path = py::reinterpret_borrow<py::object>(entry);
  if (py::isinstance<py::tuple>(entry) || py::isinstance<py::list>(entry)) {
    const py::sequence pair = py::reinterpret_borrow<py::sequence>(entry);
    if (pair.size() != 2) {
      throw InputError("input: a list entry is a mesh or a (path, scale) pair, got " +
                       py::repr(entry).cast<std::string>());
    }
    path = pair[0];
    scale = " " + py::repr(py::float_(pair[1])).cast<std::string>();
  }
  const std::string file = FileArgument(path, "input", "label");
  if (file.find_first_of("# \t\n") != std::string::npos) {
    throw InputError("input: " + file + ": a path in a list cannot hold '#' or white space");
  }
  char* absolute = realpath(file.c_str(), nullptr);
  const std::string resolved = absolute ? absolute : file;
  free(absolute);
  return resolved + scale + "\n";
}

// A list of meshes as a manifest in a temporary folder, removed when it goes.
class ListManifest {
 public:
  explicit ListManifest(const py::sequence& meshes) {
    std::string text;
    for (const py::handle entry : meshes) text += ManifestLine(entry);
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/trigrasp-label-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) {
      throw InputError("input: cannot make a temporary folder for the list's manifest");
    }
    folder_ = pattern;
    path_ = folder_ + "/meshes.txt";
    std::ofstream(path_) << text;
  }
  ~ListManifest() {
    unlink(path_.c_str());
    rmdir(folder_.c_str());
  }
  const std::string& path() const { return path_; }

 private:
  std::string folder_, path_;
};

// The records of DIR/index.jsonl.
py::list ReadIndex(const std::string& dir) {
  py::list lines;
  std::ifstream in(dir + "/index.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.append(ToPython(nlohmann::json::parse(line)));
  }
  return lines;
}

// Runs work() on a thread of its own with the GIL released; the calling thread checks for signals
// every few milliseconds and, when a handler raises (Ctrl-C), sets *stop, waits for work to end
// and raises the Python error. Rethrows what work threw.
template <typename Work>
auto RunStoppable(std::atomic<bool>* stop, Work work) {
  decltype(work()) result{};
  std::exception_ptr error;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::atomic<bool> done{false};
    std::thread worker([&] {
      try {
        result = work();
      } catch (...) {
        error = std::current_exception();
      }
      done = true;
    });
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!interrupted) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          interrupted = true;
          stop->store(true);
        }
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
  return result;
}

py::object Label(const py::args& args, const py::kwargs& kwargs) {
  const Call call = LabelSignature().Bind(args, kwargs);
  std::string planner = "plan";
  if (const auto it = call.options.find("planner"); it != call.options.end()) {
    planner = std::get<std::string>(it->second);
  }
  app::LabelSetup setup;
  app::OptionTable table;
  try {
    table = app::LabelTable(planner, &setup);
  } catch (const OptionError& e) {
    throw InputError("planner: " + std::string(e.what()));
  }
  // What the planner requires, unless the call merges (which needs none).
  if (call.options.count("merge") == 0) {
    for (const app::Option& o : table.options()) {
      if (o.required && o.in_python() && call.options.count(o.name) == 0) {
        throw py::type_error("label() missing required argument: '" + o.name + "'" +
                             (o.name == "out" ? "" : " (required with planner='" + planner + "')"));
      }
    }
  }
  Signature::Apply(call, &table);
  const auto input = call.parameters.find("input");
  const bool has_input = input != call.parameters.end() && !input->second.is_none();
  if (!setup.data.merge.empty()) {
    if (has_input) throw InputError("merge: takes no input");
    std::atomic<bool> stop{false};
    const std::string dir = setup.data.merge;
    RunStoppable(&stop, [&] { return app::MergeShards(dir); });
    return ReadIndex(dir);
  }
  if (!has_input) throw py::type_error("label() missing required argument: 'input'");
  std::unique_ptr<ListManifest> manifest;
  std::string path;
  const py::object& value = input->second;
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    manifest = std::make_unique<ListManifest>(py::reinterpret_borrow<py::sequence>(value));
    path = manifest->path();
  } else {
    path = FileArgument(value, "input", "label");
  }
  const int requested =
      table.Value("threads") ? static_cast<int>(std::get<long long>(*table.Value("threads"))) : 0;
  const int threads = ResolveThreads(requested);
  std::atomic<bool> stop{false};
  int code = 0;
  try {
    code = RunStoppable(&stop, [&] { return app::LabelDataSet(path, setup, threads, stop); });
  } catch (const InputError& e) {
    if (!manifest) throw;
    // The list's temporary manifest is no name the caller knows.
    std::string what = e.what();
    for (std::size_t at = what.find(path); at != std::string::npos; at = what.find(path)) {
      what.replace(at, path.size(), "input");
    }
    throw InputError(what);
  }
  // A stopped run (130) raised KeyboardInterrupt above; a finished one merged its shard or has
  // none to merge.
  TRIGRASP_CHECK(code == 0, "label: a run that was not stopped ends with 0");
  const app::Shard shard = app::ShardOfRun(setup.data);
  if (shard.n == 1) return ReadIndex(setup.data.out);
  return py::none();
}

constexpr const char* kLabelIntro =
    R"(Labels a data set: for each object its info and N grasps, one HDF5 file per object.

The same files as `trigrasp label INPUT --out DIR`: DIR/objects/NAME.h5 per object,
DIR/shards/index-K-of-N.jsonl and run-K-of-N.json, and with one shard DIR/index.jsonl; resumable
(a rerun keeps the objects finished with the same settings and mesh) and sharded (shard='K/N', or
Slurm's array variables). A list of meshes is labelled as a manifest listing their absolute paths
(and scales) would be. The planner's keywords are those of its function (plan, plan_jaw, sample)
that apply to a data set; a planner refuses the keywords of the others (ValueError). merge=DIR
checks DIR's shards and writes DIR/index.jsonl. Returns the records of DIR/index.jsonl (one per
object: object, status, grasps, force_closure, triangles, seconds, error), or None for one shard
of several. Progress goes to stderr.)";

constexpr const char* kRaises =
    R"(Raises ValueError with the command's message, naming the keyword, and TypeError for a
keyword the function does not take (naming the nearest one) or a value of the wrong type. The GIL
is released while labelling; Ctrl-C discards the object under way (as SIGINT does to the command)
and raises KeyboardInterrupt.)";

// trigrasp.view of a labels file (app/label_view.h), which trigrasp.view calls: the page, as
// `trigrasp view [MESH] LABELS` writes it.
std::string ViewLabels(const std::string& labels_path, const std::string& mesh_path,
                       const py::object& top, bool negatives, const std::string& asset) {
  app::ViewOptions view;
  if (!top.is_none()) view.top = top.cast<long>();
  view.negatives = negatives;
  py::gil_scoped_release release;
  const app::LabelFile labels = app::ReadLabelFile(labels_path);
  const app::MeshInput input = app::LoadLabelMesh(labels, labels_path, mesh_path);
  return app::ViewPage(app::LabelPageData(labels, input, labels_path, view),
                       app::ReadFileText(asset, "the viewer asset"));
}

}  // namespace
}  // namespace trigrasp::python

PYBIND11_MODULE(_label, m) {
  namespace py = pybind11;
  using namespace trigrasp::python;
  py::options options;
  options.disable_function_signatures();
  m.doc() = "trigrasp.label (HDF5); imported by the trigrasp package when first used.";
  RegisterErrors();
  m.def("label", &Label, LabelSignature().Doc(kLabelIntro, kRaises).c_str());
  m.def("_view_labels", &ViewLabels, "trigrasp.view of a labels file (internal).");
}
