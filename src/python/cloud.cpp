// trigrasp._cloud: trigrasp.plan_cloud, Algorithm 1 on a point cloud (PCL), an extension module
// of its own so that `import trigrasp` does not load PCL (trigrasp/__init__.py imports it when
// plan_cloud is first used).
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "app/cloud.h"
#include "errors.h"
#include "keywords.h"
#include "record_result.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

const Signature& CloudSignature() {
  static const Signature signature = [] {
    app::CloudSetup setup;
    return Signature(
        "plan_cloud",
        {{"cloud", "str | None", "a PCD or PLY file (x, y, z); None with from_mesh", "", "None"}},
        app::CloudTable(&setup), "CloudResult | list[CloudResult]");
  }();
  return signature;
}

RecordResult MakeCloudResult(nlohmann::json record) {
  RecordResult r;
  for (const char* key : {"q", "q_belief", "q_true", "force_closure", "force_closure_true",
                          "evaluations", "seconds", "seed", "planner", "termination"}) {
    r.fields[key] = FieldOf(record, key);
  }
  const nlohmann::json& contacts = record["contacts"];
  r.fields["points"] = ContactPoints(contacts, "p");
  r.fields["normals"] = ContactPoints(contacts, "n");
  r.fields["point_indices"] = ContactIndices(contacts, "point");
  if (!contacts.empty() && contacts[0].contains("true")) {
    auto truth = [](const nlohmann::json& c) -> const nlohmann::json* {
      return c.contains("true") ? &c["true"] : nullptr;
    };
    r.fields["true_points"] = ContactPoints(contacts, "p", truth);
    r.fields["true_normals"] = ContactPoints(contacts, "n", truth);
    r.fields["true_faces"] = ContactIndices(contacts, "face", truth);
    r.fields["true_bary"] = ContactPairs(contacts, "bary", truth);
  }
  r.record = std::move(record);
  return r;
}

bool Given(const Call& call, const std::string& name) { return call.options.count(name) > 0; }

py::object PlanCloud(const py::args& args, const py::kwargs& kwargs) {
  const Call call = CloudSignature().Bind(args, kwargs);
  const auto cloud_arg = call.parameters.find("cloud");
  const bool has_cloud = cloud_arg != call.parameters.end() && !cloud_arg->second.is_none();
  // The command line's checks of where the cloud comes from, in the keywords' names.
  const bool from_mesh = Given(call, "from_mesh");
  if (from_mesh == has_cloud) {
    throw InputError("expected a cloud file or from_mesh (one of them)");
  }
  if (from_mesh && Given(call, "mesh")) {
    throw InputError("mesh: only for a cloud file; from_mesh already gives the mesh");
  }
  if (!from_mesh) {
    for (const char* name : {"points", "noise"}) {
      if (Given(call, name)) throw InputError(std::string(name) + ": only with from_mesh");
    }
  }
  if (Given(call, "k") && Given(call, "radius")) {
    throw InputError("k and radius: give one neighbourhood, not both");
  }
  const std::string cloud = has_cloud ? FileArgument(cloud_arg->second, "cloud", "plan_cloud") : "";
  app::CloudSetup setup;
  app::OptionTable table = app::CloudTable(&setup);
  Signature::Apply(call, &table);
  std::unique_ptr<const app::CloudEpisodes> episodes;
  {
    py::gil_scoped_release release;
    episodes = std::make_unique<const app::CloudEpisodes>(setup, cloud);
  }
  return RunRecords(
      setup.output.episodes, setup.planner.seed, setup.planner.threads,
      [&](std::uint64_t seed, int threads) { return episodes->Run(seed, threads); },
      MakeCloudResult);
}

constexpr const char* kCloudIntro =
    R"(Plans an n-finger grasp on a point cloud with estimated normals (PCL).

The same planner, defaults and record as `trigrasp plan-cloud`: Algorithm 1 with contacts at
cloud points, normals estimated with PCL and oriented outward. Give a cloud file, or from_mesh to
sample one cloud per episode from a mesh (drawn from the episode's seed); when a mesh is known
(from_mesh, or mesh= for a cloud file) each contact is also judged on the true surface (q_true).
Every option of the command is a keyword, in the sections of `trigrasp plan-cloud --help`, its
name the flag's without the dashes and with '_' for '-'; --out and --force belong to the
command's result files and have no keyword. Returns a CloudResult (with episodes=N a list of N),
whose to_dict() is the command's record.)";

constexpr const char* kRaises =
    R"(Raises ValueError with the command's message, naming the keyword, and TypeError for a
keyword the function does not take (naming the nearest one) or a value of the wrong type. The GIL
is released while planning; with episodes=N, Ctrl-C stops at the next episode.)";

}  // namespace
}  // namespace trigrasp::python

PYBIND11_MODULE(_cloud, m) {
  namespace py = pybind11;
  using namespace trigrasp::python;
  py::options options;
  options.disable_function_signatures();
  m.doc() = "trigrasp.plan_cloud (PCL); imported by the trigrasp package when first used.";
  RegisterErrors();
  BindRecordResult(
      m, "CloudResult",
      R"(One episode of trigrasp.plan_cloud: the command's JSON record and its arrays.

    q, q_belief, q_true, force_closure, force_closure_true, evaluations, seconds, seed, planner,
    termination
    points (n, 3), normals (n, 3) (the estimated ones), point_indices (n,)
    true_points, true_normals (n, 3), true_faces (n,), true_bary (n, 2) when a mesh is known
    to_dict()   the record exactly as the command writes it)",
      {{"q", "Q the planner believes, with the estimated normals (float)"},
       {"q_belief", "the same as q (float)"},
       {"q_true", "Q of the contacts moved to the mesh, with its normals (float, or None)"},
       {"force_closure", "q > 0 (bool)"},
       {"force_closure_true", "q_true > 0 (bool, or None without a mesh)"},
       {"evaluations", "Q evaluations the paper would count (int)"},
       {"seconds", "wall time (float)"},
       {"seed", "the episode's seed (int)"},
       {"planner", "\"plan-cloud\""},
       {"termination", "how it ended (str)"},
       {"points", "(n, 3) float64: the contacts' cloud points"},
       {"normals", "(n, 3) float64: their estimated outward normals"},
       {"point_indices", "(n,) int64: the contacts' indices in the cloud"},
       {"true_points", "(n, 3) float64: the nearest mesh points, or None without a mesh"},
       {"true_normals", "(n, 3) float64: the mesh's normals there, or None"},
       {"true_faces", "(n,) int64: their faces, or None"},
       {"true_bary", "(n, 2) float64: their barycentric coordinates, or None"}});
  m.def("plan_cloud", &PlanCloud, CloudSignature().Doc(kCloudIntro, kRaises).c_str());
}
