// trigrasp.plan, trigrasp.plan_jaw and trigrasp.sample: the commands' episodes
// (app/mesh_episodes.h), their options given as keywords of the commands' tables.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "app/mesh_episodes.h"
#include "app/planning_options.h"
#include "app/records.h"
#include "batch.h"
#include "bindings.h"
#include "convert.h"
#include "keywords.h"
#include "record_result.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

// The result of one episode: the command's record, and what a Python caller reads of it, its
// arrays built once.
struct Result {
  nlohmann::json record;
  double q = 0.0;
  bool force_closure = false;
  long evaluations = 0;
  double seconds = 0.0;
  std::uint64_t seed = 0;
  std::string planner, termination;
  py::object faces, bary, points, normals;  // (n,), (n, 2), (n, 3), (n, 3)
  py::object curve = py::none();            // (E,) or None
  py::object min_mu = py::none();           // float or None
  // plan_jaw: the opening, the approach (3,) and the gripper frame (4, 4); None when no pair.
  py::object width = py::none(), approach = py::none(), pose = py::none();
};

// The Result of an episode on `mesh`. Call with the GIL held.
Result MakeResult(app::Episode episode, const TriangleMesh& mesh) {
  Result r;
  const nlohmann::json& j = episode.record;
  r.q = j["q"].is_null() ? -std::numeric_limits<double>::infinity() : j["q"].get<double>();
  r.force_closure = j["force_closure"].get<bool>();
  r.evaluations = j["evaluations"].get<long>();
  r.seconds = j["seconds"].get<double>();
  r.seed = j["seed"].get<std::uint64_t>();
  r.planner = j["planner"].get<std::string>();
  r.termination = j["termination"].get<std::string>();
  const auto n = static_cast<py::ssize_t>(episode.contacts.size());
  std::vector<std::int64_t> faces;
  std::vector<double> bary, points, normals;
  for (const SurfacePoint& p : episode.contacts) {
    faces.push_back(p.face);
    bary.insert(bary.end(), {p.alpha1, p.alpha2});
    const Eigen::Vector3d x = p.Position(mesh);
    const Eigen::Vector3d normal = mesh.face_normals().row(p.face).transpose();
    points.insert(points.end(), {x.x(), x.y(), x.z()});
    normals.insert(normals.end(), {normal.x(), normal.y(), normal.z()});
  }
  // Read-only: each property is one array, built here once.
  r.faces = ReadOnly(NewIndexArray(faces, {n}));
  r.bary = ReadOnly(NewArray(bary, {n, 2}));
  r.points = ReadOnly(NewArray(points, {n, 3}));
  r.normals = ReadOnly(NewArray(normals, {n, 3}));
  if (j.contains("curve")) {
    std::vector<double> curve;
    for (const auto& q : j["curve"])
      curve.push_back(q.is_number() ? q.get<double>() : std::nan(""));
    r.curve = ReadOnly(NewArray(curve, {static_cast<py::ssize_t>(curve.size())}));
  }
  if (j.contains("min_mu")) {
    r.min_mu = py::float_(j["min_mu"].is_null() ? std::numeric_limits<double>::infinity()
                                                : j["min_mu"].get<double>());
  }
  if (j.contains("width") && j["width"].is_number()) r.width = py::float_(j["width"].get<double>());
  if (j.contains("approach") && j["approach"].is_array()) {
    r.approach = ReadOnly(NewArray(j["approach"].get<std::vector<double>>(), {3}));
  }
  if (j.contains("pose") && j["pose"].is_array()) {
    std::vector<double> pose;
    for (const auto& row : j["pose"]) {
      for (const auto& x : row) pose.push_back(x.get<double>());
    }
    r.pose = ReadOnly(NewArray(pose, {4, 4}));
  }
  r.record = std::move(episode.record);
  return r;
}

// Episodes seed .. seed + episodes - 1 (the episodes keyword), or the one episode `seed`, of
// Episodes (PlanEpisodes, SampleEpisodes) on the mesh. What the library refuses where it is called
// (a torque scale out of range for this mesh) names its keyword (OptionError).
template <typename Episodes, typename Setup>
py::object RunOnMesh(const Mesh& mesh, const Setup& setup) {
  const std::uint64_t seed = setup.planner.seed;
  const int threads = setup.planner.threads;
  if (setup.output.episodes > 0) {
    const long count = setup.output.episodes;
    std::vector<app::Episode> episodes(count);
    {
      std::unique_ptr<const Episodes> runner;
      {
        py::gil_scoped_release release;
        runner = std::make_unique<const Episodes>(*mesh.input, setup);
      }
      // As `--episodes`: the episodes spread over the threads, each planned on one.
      RunInterruptible(count, threads, 1, [&](long i) {
        episodes[i] = runner->Run(seed + static_cast<std::uint64_t>(i), 1);
      });
    }
    py::list list;
    for (app::Episode& e : episodes) list.append(py::cast(MakeResult(std::move(e), mesh.mesh())));
    return std::move(list);
  }
  app::Episode episode;
  {
    py::gil_scoped_release release;
    const Episodes runner(*mesh.input, setup);
    episode = runner.Run(seed, threads);
  }
  return py::cast(MakeResult(std::move(episode), mesh.mesh()));
}

const Parameter kMeshParameter = {"mesh", "Mesh", "a Mesh (trigrasp.load or trigrasp.Mesh)", ""};

const Signature& PlanSignature() {
  static const Signature signature = [] {
    app::PlanSetup setup;
    return Signature("plan", {kMeshParameter}, app::PlanTable(&setup), "Result | list[Result]");
  }();
  return signature;
}

const Signature& SampleSignature() {
  static const Signature signature = [] {
    app::SampleSetup setup;
    return Signature("sample", {kMeshParameter, {"evaluations", "int", "", ""}},
                     app::SampleTable(&setup), "Result | list[Result]");
  }();
  return signature;
}

const Signature& JawSignature() {
  static const Signature signature = [] {
    app::JawSetup setup;
    return Signature("plan_jaw", {kMeshParameter}, app::JawTable(&setup), "Result | list[Result]");
  }();
  return signature;
}

py::object PlanJaw(const py::args& args, const py::kwargs& kwargs) {
  const Call call = JawSignature().Bind(args, kwargs);
  const Mesh& mesh = MeshArgument(call, "mesh", "plan_jaw");
  app::JawSetup setup;
  app::OptionTable table = app::JawTable(&setup);
  Signature::Apply(call, &table);
  return RunOnMesh<app::JawEpisodes>(mesh, setup);
}

py::object Plan(const py::args& args, const py::kwargs& kwargs) {
  const Call call = PlanSignature().Bind(args, kwargs);
  const Mesh& mesh = MeshArgument(call, "mesh", "plan");
  app::PlanSetup setup;
  app::OptionTable table = app::PlanTable(&setup);
  Signature::Apply(call, &table);
  return RunOnMesh<app::PlanEpisodes>(mesh, setup);
}

py::object Sample(const py::args& args, const py::kwargs& kwargs) {
  const Call call = SampleSignature().Bind(args, kwargs);
  const Mesh& mesh = MeshArgument(call, "mesh", "sample");
  app::SampleSetup setup;
  app::OptionTable table = app::SampleTable(&setup);
  Signature::Apply(call, &table);
  return RunOnMesh<app::SampleEpisodes>(mesh, setup);
}

constexpr const char* kPlanIntro =
    R"(Plans an n-finger force-closure grasp with the triangle-walking planner.

The same planner, defaults and result as `trigrasp plan MESH`: every option of the command is a
keyword, in the sections of `trigrasp plan --help`, its name the flag's without the dashes and
with '_' for '-' (--cone-edges is cone_edges, --no-prune is prune=False, --curve is curve=True);
--out and --force belong to the command's result files and have no keyword. For the same mesh and
seed, q and the contacts are bit for bit the command's, on any number of threads. The Result holds
q, force_closure, evaluations, seconds, the contacts as faces (n,), bary (n, 2), points (n, 3)
and normals (n, 3), and to_dict(), the command's record; with episodes=N a list of N Results.
Lengths are in metres (trigrasp.load scales a mesh to metres: units=).)";

constexpr const char* kJawIntro =
    R"(Plans a parallel-jaw grasp: two soft contacts on the line the jaw closes along.

The same planner, defaults and result as `trigrasp plan-jaw MESH --max-width W`: the triangle
walker on antipodal pairs, a pair taken only when the jaw admits it (its opening in
[min_width, max_width], the fingers' paths and boxes clear of the mesh for one of the approach
directions). Every option of the command is a keyword, in the sections of `trigrasp plan-jaw
--help`, its name the flag's without the dashes and with '_' for '-'; --out and --force have no
keyword. The Result holds plan()'s fields and width, approach (3,) and pose (4, 4), the gripper
frame (None when no pair was admitted: termination "no_admissible_grasp", contacts empty);
with episodes=N a list of N Results. Lengths are in mesh units.)";

constexpr const char* kRaises =
    R"(Raises ValueError with the command's message, naming the keyword ("fingers: fingers must be
at least 2, got 1"), and TypeError for a keyword the function does not take (naming the nearest
one) or a value of the wrong type. The GIL is released while planning.)";

constexpr const char* kSampleIntro =
    R"(The random-sampling baseline: the best of `evaluations` random grasps.

As `trigrasp sample MESH --evaluations N`: uniform random grasps of the surface, each evaluated,
the best kept; its first K grasps are plan's K-phase grasps for the same seed. The keywords are
the command's, in the sections of `trigrasp sample --help`, with plan()'s meanings and defaults;
with episodes=N a list of N Results.)";

}  // namespace

void BindPlan(py::module_& m) {
  py::class_<Result>(m, "Result", R"(One planning episode: the command's JSON record and its arrays.

    q              Ferrari-Canny quality of the grasp found (-inf when none: no contacts)
    force_closure  q > 0
    evaluations    Q evaluations the paper would count
    seconds        wall time of planning
    seed           the episode's seed
    planner        "plan", "plan-jaw" or "sample"
    termination    how it ended ("completed", "safeguard_reached", "evaluation_limit",
                   "time_limit", "no_admissible_grasp", "evaluations_spent")
    faces          (n,) int64: the face of each contact
    bary           (n, 2) float64: its barycentric coordinates (alpha1, alpha2)
    points         (n, 3) float64: its position
    normals        (n, 3) float64: the outward unit normal there
    width, approach, pose  plan_jaw's opening, (3,) approach and (4, 4) gripper frame, else None
    curve          (E,) float64 best-so-far Q after every evaluation (curve=True), else None
    to_dict()      the record exactly as the command writes it (json.loads of its output))")
      .def_readonly("q", &Result::q,
                    "Ferrari-Canny quality of the grasp found (float; -inf when none was found)")
      .def_readonly("force_closure", &Result::force_closure, "q > 0 (bool)")
      .def_readonly("evaluations", &Result::evaluations,
                    "Q evaluations the paper would count (int)")
      .def_readonly("seconds", &Result::seconds, "wall time of planning (float)")
      .def_readonly("seed", &Result::seed, "the episode's seed (int)")
      .def_readonly("planner", &Result::planner, "\"plan\", \"plan-jaw\" or \"sample\"")
      .def_readonly("termination", &Result::termination,
                    "how it ended: \"completed\", \"safeguard_reached\", \"evaluations_spent\" or\n"
                    "\"no_admissible_grasp\"")
      .def_readonly("faces", &Result::faces, "(n,) int64: the face of each contact")
      .def_readonly("bary", &Result::bary,
                    "(n, 2) float64: barycentric coordinates (alpha1, alpha2) of each contact")
      .def_readonly("points", &Result::points, "(n, 3) float64: the contacts' positions")
      .def_readonly("normals", &Result::normals,
                    "(n, 3) float64: the outward unit normals at the contacts")
      .def_readonly("curve", &Result::curve,
                    "(E,) float64: best-so-far Q after every evaluation (curve=True), else None")
      .def_readonly("min_mu", &Result::min_mu,
                    "min_mu=True: the smallest mu at which the grasp is in force closure (inf when "
                    "no mu up to 10 is); else None")
      .def_readonly("width", &Result::width,
                    "plan_jaw: the jaw's opening |b - a| (float; None when no pair); else None")
      .def_readonly("approach", &Result::approach,
                    "plan_jaw: (3,) float64, the approach direction (unit); else None")
      .def_readonly("pose", &Result::pose,
                    "plan_jaw: (4, 4) float64, the gripper frame (origin midway between the "
                    "contacts, columns x the closing axis, y, z the approach); else None")
      .def(
          "to_dict", [](const Result& r) { return ToPython(r.record); },
          "to_dict() -> dict: the record exactly as the command writes it")
      .def("__repr__",
           [](const Result& r) { return "<trigrasp.Result " + app::Summary(r.record) + ">"; });

  m.def("plan", &Plan, PlanSignature().Doc(kPlanIntro, kRaises).c_str());
  m.def("plan_jaw", &PlanJaw, JawSignature().Doc(kJawIntro, kRaises).c_str());
  m.def("sample", &Sample, SampleSignature().Doc(kSampleIntro, kRaises).c_str());
}

}  // namespace trigrasp::python
