// trigrasp._smooth: trigrasp.smooth, the smooth-surface baseline (Ipopt), an extension module of
// its own so that `import trigrasp` does not load Ipopt (trigrasp/__init__.py imports it when
// smooth is first used).
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "app/smooth.h"
#include "errors.h"
#include "keywords.h"
#include "record_result.h"

namespace trigrasp::python {
namespace {

const Signature& SmoothSignature() {
  static const Signature signature = [] {
    app::SmoothSetup setup;
    return Signature("smooth",
                     {{"mesh", "str | Mesh",
                       "the mesh file, or a Mesh loaded from one (the command reads the file with "
                       "the Mesh's load_options; its patches are NAME.patches.json beside it "
                       "unless patches= says)",
                       ""}},
                     app::SmoothTable(&setup), "SmoothResult | list[SmoothResult]");
  }();
  return signature;
}

RecordResult MakeSmoothResult(nlohmann::json record) {
  RecordResult r;
  for (const char* key : {"q", "q_mesh", "force_closure", "evaluations", "seconds", "seed",
                          "planner", "best_restart"}) {
    r.fields[key] = FieldOf(record, key);
  }
  const nlohmann::json& contacts = record["contacts"];
  r.fields["points"] = ContactPoints(contacts, "p");
  r.fields["normals"] = ContactPoints(contacts, "n");
  r.fields["patches"] = ContactIndices(contacts, "patch");
  r.fields["initial_patches"] = ContactIndices(contacts, "initial_patch");
  r.fields["uv"] = ContactPairs(contacts, "uv");
  r.fields["faces"] = ContactIndices(contacts, "face");
  r.fields["bary"] = ContactPairs(contacts, "bary");
  r.record = std::move(record);
  return r;
}

py::object Smooth(const py::args& args, const py::kwargs& kwargs) {
  const Call call = SmoothSignature().Bind(args, kwargs);
  app::SmoothSetup setup;
  const std::string mesh = MeshFileArgument(call, "mesh", "smooth", &setup.mesh);
  app::OptionTable table = app::SmoothTable(&setup);
  Signature::Apply(call, &table);
  std::unique_ptr<const app::SmoothEpisodes> episodes;
  {
    py::gil_scoped_release release;
    episodes = std::make_unique<const app::SmoothEpisodes>(mesh, setup);
  }
  return RunRecords(
      setup.output.episodes, setup.episode.planner.seed, setup.episode.planner.threads,
      [&](std::uint64_t seed, int threads) { return episodes->Run(seed, threads); },
      MakeSmoothResult);
}

constexpr const char* kSmoothIntro =
    R"(The smooth-surface baseline: contacts on analytic patches, Q maximised by Ipopt.

The same baseline, defaults and record as `trigrasp smooth MESH`: each contact stays on one
patch (plane polygon, cylinder, sphere, Bezier patch) and Ipopt maximises Q over the patch
parameters, restart r starting from the walker's restart start (or, with assign, from random
points of the given patches). Every option of the command is a keyword, in the sections of
`trigrasp smooth --help`, its name the flag's without the dashes and with '_' for '-'; --out and
--force belong to the command's result files and have no keyword. Returns a SmoothResult (with
episodes=N a list of N), whose to_dict() is the command's record.)";

constexpr const char* kRaises =
    R"(Raises ValueError with the command's message, naming the keyword, and TypeError for a
keyword the function does not take (naming the nearest one) or a value of the wrong type. The GIL
is released while planning; with episodes=N, Ctrl-C stops at the next episode.)";

}  // namespace
}  // namespace trigrasp::python

PYBIND11_MODULE(_smooth, m) {
  namespace py = pybind11;
  using namespace trigrasp::python;
  py::options options;
  options.disable_function_signatures();
  m.doc() = "trigrasp.smooth (Ipopt); imported by the trigrasp package when first used.";
  RegisterErrors();
  BindRecordResult(m, "SmoothResult",
                   R"(One episode of trigrasp.smooth: the command's JSON record and its arrays.

    q, q_mesh, force_closure, evaluations, seconds, seed, planner, best_restart
    points (n, 3), normals (n, 3), patches (n,), initial_patches (n,), uv (n, 2),
    faces (n,) and bary (n, 2) of the nearest mesh point (-1 and nan when none)
    to_dict()   the record exactly as the command writes it)",
                   {{"q", "Ferrari-Canny quality of the grasp on its patches (float)"},
                    {"q_mesh", "Q of the same contacts on the mesh (float, or None)"},
                    {"force_closure", "q > 0 (bool)"},
                    {"evaluations", "Q evaluations (int)"},
                    {"seconds", "wall time (float)"},
                    {"seed", "the episode's seed (int)"},
                    {"planner", "\"smooth\""},
                    {"best_restart", "the restart whose grasp was kept (int)"},
                    {"points", "(n, 3) float64: the contacts' positions"},
                    {"normals", "(n, 3) float64: the outward unit normals there"},
                    {"patches", "(n,) int64: the patch of each contact"},
                    {"initial_patches", "(n,) int64: the patch each contact started on"},
                    {"uv", "(n, 2) float64: each contact's patch parameters"},
                    {"faces", "(n,) int64: the face of the nearest mesh point (-1: none)"},
                    {"bary", "(n, 2) float64: its barycentric coordinates (nan: none)"}});
  m.def("smooth", &Smooth, SmoothSignature().Doc(kSmoothIntro, kRaises).c_str());
}
