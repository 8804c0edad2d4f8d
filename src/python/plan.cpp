// trigrasp.plan and trigrasp.sample: the commands' episodes, their options given as keywords.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "batch.h"
#include "bindings.h"
#include "cli/flags.h"
#include "cli/mesh_episode.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "convert.h"
#include "keywords.h"
#include "trigrasp/error.h"

namespace trigrasp::python {
namespace {

// The setup the command builds from these flags, and the flag table that names the flag of a
// library message (which KeywordMessage turns into the keyword).
struct Setup {
  cli::PlanSetup setup;
  cli::FlagTable flags;
  Setup(const Argv& argv, cli::PlanCommand command) : flags(cli::PlanFlags(&setup, command)) {
    try {
      flags.Parse(argv.items);
      cli::ValidatePlanSetup(setup, flags);
    } catch (const InputError& e) {
      throw InputError(KeywordMessage(e.what()));
    }
  }
  Setup(const Setup&) = delete;  // the table's flags point into `setup`
};

// The result of one episode: the command's record, and what a Python caller reads of it.
struct Result {
  nlohmann::json record;

  const nlohmann::json& contacts() const { return record["contacts"]; }
  py::ssize_t n() const { return static_cast<py::ssize_t>(contacts().size()); }

  py::array_t<double> Vectors(const char* key, int size) const {
    std::vector<double> values;
    for (const auto& c : contacts())
      for (int k = 0; k < size; ++k) values.push_back(c[key][k].get<double>());
    return NewArray(values, {n(), size});
  }
};

// Episodes seed .. seed + episodes - 1 (--episodes), or the one episode `seed`. What
// the library refuses where it is called (SampleGrasps' evaluations, a torque scale out of range
// for this mesh) is named as the command names it, with the keyword for the flag.
py::object Run(const Mesh& mesh, const Setup& call, bool sample) {
  const cli::PlanSetup& setup = call.setup;
  try {
    if (setup.episodes > 0) {
      const long count = setup.episodes;
      std::vector<Result> results(count);
      {
        const cli::MeshEpisodes runner(*mesh.input, setup, sample);
        // As `--episodes`: the episodes spread over the threads, each planned on one.
        RunInterruptible(count, setup.options.threads, 1, [&](long i) {
          results[i].record = runner.Run(setup.options.seed + static_cast<std::uint64_t>(i), 1);
        });
      }
      py::list list;
      for (Result& r : results) list.append(py::cast(std::move(r)));
      return std::move(list);
    }
    Result result;
    {
      py::gil_scoped_release release;
      const cli::MeshEpisodes runner(*mesh.input, setup, sample);
      result.record = runner.Run(setup.options.seed, setup.options.threads);
    }
    return py::cast(std::move(result));
  } catch (const InputError& e) {
    throw InputError(KeywordMessage(call.flags.Translate(e.what())));
  }
}

// The keywords both functions share, as flags.
void AddCommon(Argv* argv, int fingers, double mu, int cone_edges, const std::string& metric,
               const std::string& evaluator, bool prune, const py::handle& torque_scale,
               const std::string& torque_origin, const std::string& contact,
               const py::object& torsion, bool min_mu, const py::object& max_span,
               std::uint64_t seed, int threads, bool curve, const py::object& episodes) {
  argv->Add("--fingers", static_cast<long long>(fingers));
  argv->Add("--mu", mu);
  argv->Add("--cone-edges", static_cast<long long>(cone_edges));
  argv->Add("--metric", metric);
  argv->Add("--evaluator", evaluator);
  argv->Switch("--no-prune", !prune);
  argv->Add("--torque-scale", TorqueScaleText(torque_scale));
  argv->Add("--torque-origin", torque_origin);
  argv->Add("--contact", contact);
  if (!torsion.is_none()) argv->Add("--torsion", TorsionText(torsion));
  argv->Switch("--min-mu", min_mu);
  if (!max_span.is_none()) argv->Add("--max-span", max_span.cast<double>());
  argv->Add("--seed", std::to_string(seed));
  argv->Add("--threads", static_cast<long long>(threads));
  argv->Switch("--curve", curve);
  if (!episodes.is_none()) argv->Add("--episodes", episodes.cast<long long>());
}

py::object Plan(const Mesh& mesh, int fingers, double mu, int cone_edges, int K, int restarts,
                const std::string& convergence, double step, double min_step,
                const std::string& step_scope, const std::string& restart_start,
                const py::object& finger_order, const std::string& metric,
                const std::string& evaluator, bool prune, const py::object& torque_scale,
                const std::string& torque_origin, const std::string& contact,
                const py::object& torsion, bool min_mu, const py::object& max_span,
                std::uint64_t seed, int threads, bool polish, const py::object& polish_effort,
                bool curve, bool trace, const py::object& episodes) {
  Argv argv;
  AddCommon(&argv, fingers, mu, cone_edges, metric, evaluator, prune, torque_scale, torque_origin,
            contact, torsion, min_mu, max_span, seed, threads, curve, episodes);
  argv.Add("--K", static_cast<long long>(K));
  argv.Add("--restarts", static_cast<long long>(restarts));
  argv.Add("--convergence", convergence);
  argv.Add("--step", step);
  argv.Add("--min-step", min_step);
  argv.Add("--step-scope", step_scope);
  argv.Add("--restart-start", restart_start);
  argv.Add("--finger-order", FingerOrderText(finger_order));
  argv.Switch("--polish", polish);
  if (!polish_effort.is_none()) {
    if (!py::isinstance<py::str>(polish_effort)) {
      throw InputError("polish_effort: expected fast or thorough, got " +
                       py::repr(polish_effort).cast<std::string>());
    }
    argv.Add("--polish-effort", polish_effort.cast<std::string>());
  }
  argv.Switch("--trace", trace);
  const Setup call(argv, cli::PlanCommand::kPlan);
  return Run(mesh, call, false);
}

py::object Sample(const Mesh& mesh, long evaluations, int fingers, double mu, int cone_edges,
                  const std::string& metric, const std::string& evaluator, bool prune,
                  const py::object& torque_scale, const std::string& torque_origin,
                  const std::string& contact, const py::object& torsion, bool min_mu,
                  const py::object& max_span, std::uint64_t seed, int threads, bool curve,
                  const py::object& episodes) {
  Argv argv;
  argv.Add("--evaluations", static_cast<long long>(evaluations));
  AddCommon(&argv, fingers, mu, cone_edges, metric, evaluator, prune, torque_scale, torque_origin,
            contact, torsion, min_mu, max_span, seed, threads, curve, episodes);
  const Setup call(argv, cli::PlanCommand::kSample);
  return Run(mesh, call, true);
}

constexpr const char* kPlanDoc =
    R"(Plans an n-finger force-closure grasp with the triangle-walking planner.

plan(mesh, *, fingers=4, mu=0.5, ...) -> Result; with episodes=N a list of N Results

The same planner, defaults and result as `trigrasp plan MESH`: every option of the command is a
keyword, in the sections of `trigrasp plan --help`, its name the flag's without the dashes and
with '_' for '-' (--cone-edges is cone_edges, --no-prune is prune=False, --curve is curve=True);
--out and --force belong to the command's result files and have no keyword. For the same mesh and
seed, q and the contacts are bit for bit the command's, on any number of threads. The Result holds
q, force_closure, evaluations, seconds, the contacts as faces (n,), bary (n, 2), points (n, 3)
and normals (n, 3), and to_dict(), the command's record. Lengths are in mesh units (the units of
the mesh's coordinates).

    mesh           a Mesh (trigrasp.load or trigrasp.Mesh)

The grasp model
    mu             friction coefficient in [0, 100] (default 0.5)
    cone_edges     edges of each polyhedral friction cone, 3 to 256 (default 8)
    metric         "l1" (the paper's, default) or "linf" (Minkowski sum of the cones)
    torque_scale   rho of the torques (p - c) x f / rho: "max_radius" (default) or
                   "mean_radius" (the largest or mean vertex distance from the centre of mass),
                   "unit" (1) or a number; within 1e-6 to 1e6 times max_radius
    torque_origin  c: "com" (default, the centre of mass), "mesh-origin", "bbox-min" or
                   "bbox-centre"
    contact        "hard" (default: point contacts, the paper's) or "soft" (also a torsion
                   about the normal of up to gamma times the normal force)
    torsion        soft: gamma, a length or a multiple of rho such as "0.02rho", > 0 and at
                   most 1e6 rho; None: "0.05rho"

The planner
    fingers        contacts n, at least 2 (default 4)
    K              random grasps that set the threshold Thr, at least 1 (default 100)
    restarts       restarts R, at least 1 (default 10)
    step           initial (and largest) step S in (0, 1], barycentric (default 0.5)
    min_step       a restart ends when the step falls below this, in [0, step] (default 0.01)
    seed           seed of the episode (the first of a batch), a non-negative integer
                   (default 1)
    threads        0 (default): all cores; the result does not depend on it
    evaluator      "fast" (exact, default) or "qhull" (the reference)
    prune          False evaluates every candidate fully (the same result, slower)
    max_span       a hand's reach: every pair of contacts at most this far apart, > 0; None
                   (default): no bound. When no random draw finds a grasp within it the Result
                   has no contacts, q is -inf, termination "no_admissible_grasp"
    polish         after the walks, move all contacts together to a local optimum of Q
                   (polish_effort "fast"; default False: the paper's walk alone)
    polish_effort  the polish (implied when given): "fast" (the default of polish=True)
                   screens every restart's polish for 7 steps and polishes the best 3 on,
                   with one hop; "thorough" polishes every restart, with up to 3 hops (about
                   twice the time, a higher Q)

The paper's readings
    These switches exist to reproduce the paper's alternatives, which the fidelity study
    compares: each default is the planner's reading of the text. Planning needs none of them.
    convergence    "rounds" (default) or "literal" (Algorithm 1 as printed)
    step_scope     "restart" (default: S and Best afresh in every restart) or "episode" (set
                   once, as printed)
    restart_start  "fresh" (default: each restart draws its own start) or "continue" (from the
                   previous restart's optimum, line 12 as printed)
    finger_order   "random" (default), or 1-based fingers first: [4] (as the text says) or
                   [4, 1, 2, 3] (a fixed order; also "4,1,2,3")

Episodes and output
    episodes       None (default): one episode; N: seeds seed .. seed+N-1 in parallel, one
                   thread each (Ctrl-C raises KeyboardInterrupt once the episodes under way
                   are done)
    min_mu         add the smallest mu at which the grasp found is in force closure
                   (Result.min_mu; inf when no mu up to 10 is)
    curve          record the best-so-far Q after every evaluation (Result.curve)
    trace          record every location each finger held (to_dict()["paths"])

Raises ValueError with the command's message, naming the keyword ("fingers: fingers must be at
least 2, got 1"). The GIL is released while planning.)";

constexpr const char* kSampleDoc =
    R"(The random-sampling baseline: the best of `evaluations` random grasps.

sample(mesh, evaluations, *, fingers=4, ...) -> Result; with episodes=N a list of N Results

As `trigrasp sample MESH --evaluations N`: uniform random grasps of the surface, each evaluated,
the best kept; its first K grasps are plan's K-phase grasps for the same seed. The keywords are
the command's, in the sections of `trigrasp sample --help`, with plan()'s meanings and defaults.

    mesh           a Mesh (trigrasp.load or trigrasp.Mesh)

The grasp model
    mu, cone_edges, metric, torque_scale, torque_origin, contact, torsion
                   as in plan()

The planner
    evaluations    random grasps to draw, at least 1 (required)
    fingers, seed, threads, evaluator, prune, max_span
                   as in plan()

Episodes and output
    episodes, min_mu, curve
                   as in plan()

Raises ValueError with the command's message.)";

}  // namespace

void BindPlan(py::module_& m) {
  py::class_<Result>(m, "Result", R"(One planning episode: the command's JSON record and its arrays.

    q              Ferrari-Canny quality of the grasp found (-inf when none: no contacts)
    force_closure  q > 0
    evaluations    Q evaluations the paper would count
    seconds        wall time of planning
    seed           the episode's seed
    planner        "plan" or "sample"
    termination    how it ended ("completed", "safeguard_reached", "evaluations_spent")
    faces          (n,) int64: the face of each contact
    bary           (n, 2) float64: its barycentric coordinates (alpha1, alpha2)
    points         (n, 3) float64: its position
    normals        (n, 3) float64: the outward unit normal there
    curve          (E,) float64 best-so-far Q after every evaluation (curve=True), else None
    to_dict()      the record exactly as the command writes it (json.loads of its output))")
      .def_property_readonly(
          "q",
          [](const Result& r) {
            const auto& q = r.record["q"];
            return q.is_null() ? -std::numeric_limits<double>::infinity() : q.get<double>();
          },
          "Ferrari-Canny quality of the grasp found (float; -inf when none was found)")
      .def_property_readonly(
          "force_closure", [](const Result& r) { return r.record["force_closure"].get<bool>(); },
          "q > 0 (bool)")
      .def_property_readonly(
          "evaluations", [](const Result& r) { return r.record["evaluations"].get<long>(); },
          "Q evaluations the paper would count (int)")
      .def_property_readonly(
          "seconds", [](const Result& r) { return r.record["seconds"].get<double>(); },
          "wall time of planning (float)")
      .def_property_readonly(
          "seed", [](const Result& r) { return r.record["seed"].get<std::uint64_t>(); },
          "the episode's seed (int)")
      .def_property_readonly(
          "planner", [](const Result& r) { return r.record["planner"].get<std::string>(); },
          "\"plan\" or \"sample\"")
      .def_property_readonly(
          "termination", [](const Result& r) { return r.record["termination"].get<std::string>(); },
          "how it ended: \"completed\", \"safeguard_reached\", \"evaluations_spent\" or\n"
          "\"no_admissible_grasp\"")
      .def_property_readonly(
          "faces",
          [](const Result& r) {
            std::vector<std::int64_t> faces;
            for (const auto& c : r.contacts()) faces.push_back(c["face"].get<std::int64_t>());
            return NewIndexArray(faces, {r.n()});
          },
          "(n,) int64: the face of each contact")
      .def_property_readonly(
          "bary", [](const Result& r) { return r.Vectors("bary", 2); },
          "(n, 2) float64: barycentric coordinates (alpha1, alpha2) of each contact")
      .def_property_readonly(
          "points", [](const Result& r) { return r.Vectors("p", 3); },
          "(n, 3) float64: the contacts' positions")
      .def_property_readonly(
          "normals", [](const Result& r) { return r.Vectors("n", 3); },
          "(n, 3) float64: the outward unit normals at the contacts")
      .def_property_readonly(
          "curve",
          [](const Result& r) -> py::object {
            if (!r.record.contains("curve")) return py::none();
            std::vector<double> curve;
            for (const auto& q : r.record["curve"])
              curve.push_back(q.is_number() ? q.get<double>() : std::nan(""));
            return NewArray(curve, {static_cast<py::ssize_t>(curve.size())});
          },
          "(E,) float64: best-so-far Q after every evaluation (curve=True), else None")
      .def_property_readonly(
          "min_mu",
          [](const Result& r) -> py::object {
            if (!r.record.contains("min_mu")) return py::none();
            const auto& mu = r.record["min_mu"];
            return py::float_(mu.is_null() ? std::numeric_limits<double>::infinity()
                                           : mu.get<double>());
          },
          "min_mu=True: the smallest mu at which the grasp is in force closure (inf when no mu "
          "up to 10 is); else None")
      .def(
          "to_dict", [](const Result& r) { return ToPython(r.record); },
          "to_dict() -> dict: the record exactly as the command writes it")
      .def("__repr__",
           [](const Result& r) { return "<trigrasp.Result " + cli::Summary(r.record) + ">"; });

  const cli::PlanSetup d;  // the command's defaults, so that the two cannot drift apart
  const PlannerOptions& o = d.options;
  m.def("plan", &Plan, kPlanDoc, py::arg("mesh"), py::kw_only(), py::arg("fingers") = o.fingers,
        py::arg("mu") = d.mu, py::arg("cone_edges") = d.cone_edges, py::arg("K") = o.K,
        py::arg("restarts") = o.restarts,
        py::arg("convergence") = std::string(ConvergenceName(o.paper.convergence)),
        py::arg("step") = o.initial_step, py::arg("min_step") = o.min_step,
        py::arg("step_scope") = std::string(StepScopeName(o.paper.step_scope)),
        py::arg("restart_start") = std::string(RestartStartName(o.paper.restart_start)),
        py::arg("finger_order") = "random", py::arg("metric") = std::string(MetricName(o.metric)),
        py::arg("evaluator") = std::string(EvaluatorName(o.evaluator)), py::arg("prune") = o.prune,
        py::arg("torque_scale") = d.torque_scale,
        py::arg("torque_origin") = std::string(TorqueOriginName(d.torque_origin)),
        py::arg("contact") = std::string(ContactTypeName(d.contact)),
        py::arg("torsion") = py::none(), py::arg("min_mu") = d.min_mu,
        py::arg("max_span") = py::none(), py::arg("seed") = o.seed, py::arg("threads") = o.threads,
        py::arg("polish") = o.polish, py::arg("polish_effort") = py::none(),
        py::arg("curve") = o.record_curve, py::arg("trace") = d.trace,
        py::arg("episodes") = py::none());
  m.def("sample", &Sample, kSampleDoc, py::arg("mesh"), py::arg("evaluations"), py::kw_only(),
        py::arg("fingers") = o.fingers, py::arg("mu") = d.mu, py::arg("cone_edges") = d.cone_edges,
        py::arg("metric") = std::string(MetricName(o.metric)),
        py::arg("evaluator") = std::string(EvaluatorName(o.evaluator)), py::arg("prune") = o.prune,
        py::arg("torque_scale") = d.torque_scale,
        py::arg("torque_origin") = std::string(TorqueOriginName(d.torque_origin)),
        py::arg("contact") = std::string(ContactTypeName(d.contact)),
        py::arg("torsion") = py::none(), py::arg("min_mu") = d.min_mu,
        py::arg("max_span") = py::none(), py::arg("seed") = o.seed, py::arg("threads") = o.threads,
        py::arg("curve") = o.record_curve, py::arg("episodes") = py::none());
}

}  // namespace trigrasp::python
