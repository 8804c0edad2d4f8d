#include "cli/plan_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "trigrasp/error.h"

namespace trigrasp::cli {

std::set<std::string> PlanValueFlags() {
  return {"--fingers",       "--mu",         "--cone-edges",    "--K",           "--restarts",
          "--seed",          "--threads",    "--metric",        "--evaluator",   "--convergence",
          "--episodes",      "--out",        "--torque-scale",  "--step",        "--min-step",
          "--torque-origin", "--step-scope", "--restart-start", "--finger-order"};
}

std::set<std::string> PlanSwitches() { return {"--trace", "--curve", "--no-prune"}; }

std::string PlanOptionsHelp(bool sample) {
  std::ostringstream out;
  out << "options:\n";
  if (sample) out << "  --evaluations N      random grasps to draw (required)\n";
  out << "  --fingers N          contacts n (default 4)\n"
         "  --mu X               friction coefficient (default 0.5)\n"
         "  --cone-edges M       edges of each polyhedral friction cone (default 8)\n";
  if (!sample) {
    out << "  --K N                random grasps that set the threshold Thr (default 100)\n"
           "  --restarts R         restarts R (default 10)\n"
           "  --convergence C      rounds (default): until a whole round over the fingers\n"
           "                       improves nothing; literal: Algorithm 1 as printed\n"
           "  --step S             initial (and largest) step S (default 0.5)\n"
           "  --min-step S         a restart ends when the step falls below S (default 1e-2)\n"
           "  --step-scope SCOPE   restart (default): S and Best start afresh in every restart;\n"
           "                       episode: set once before the restarts, as Algorithm 1 prints\n"
           "  --restart-start HOW  fresh (default): each restart draws its own start; continue:\n"
           "                       walk on from the previous restart's optimum (line 12 as "
           "printed)\n"
           "  --finger-order O     random (default): a random permutation per round; or a fixed\n"
           "                       order of the fingers 1..n, e.g. 4,1,2,3\n";
  }
  out << "  --metric l1|linf     Q on all cone edges (l1, the paper's, default) or on the\n"
         "                       Minkowski sum of the cones (linf)\n"
         "  --evaluator NAME     fast (exact, default) or qhull (the reference)\n"
         "  --no-prune           evaluate every candidate fully (same result, slower)\n"
         "  --torque-scale S     torques (p - c) x f / rho with rho = max_radius (default),\n"
         "                       mean_radius (both about the centre of mass), unit (rho = 1,\n"
         "                       mesh units) or a number\n"
         "  --torque-origin C    c: com (default, the centre of mass), mesh-origin (the file's\n"
         "                       (0, 0, 0)), bbox-min or bbox-centre (of the bounding box)\n"
         "  --seed S             seed of the episode (default 1)\n"
         "  --threads T          threads (default: all cores); the result does not depend on it\n"
         "  --episodes N         run N episodes with seeds S..S+N-1 as JSON Lines, in\n"
         "                       parallel; with --out, finished episodes are kept and reused\n"
         "  --curve              add \"curve\": best-so-far Q after every evaluation\n"
         "  --trace              add \"paths\": every location each finger held\n"
         "  --out FILE           write to FILE (atomically) instead of stdout\n"
         "\nBad input: one line 'trigrasp: error: ...' on stderr, exit code 2. A mesh on which\n"
         "no force-closure grasp was found is not an error: force_closure is false, exit 0.\n";
  return out.str();
}

PlanSetup ParsePlanSetup(const Args& args) {
  PlanSetup s;
  PlannerOptions& o = s.options;
  o.fingers = args.Int("--fingers", o.fingers);
  o.K = args.Int("--K", o.K);
  o.restarts = args.Int("--restarts", o.restarts);
  o.seed = args.Seed("--seed", o.seed);
  o.threads = args.Int("--threads", o.threads);
  o.metric = ParseMetric(args.String("--metric", "l1"));
  o.evaluator = ParseEvaluator(args.String("--evaluator", "fast"));
  o.prune = !args.Has("--no-prune");
  o.record_curve = args.Has("--curve");
  const std::string convergence = args.String("--convergence", "rounds");
  if (convergence == "rounds") {
    o.convergence = Convergence::kRounds;
  } else if (convergence == "literal") {
    o.convergence = Convergence::kLiteral;
  } else {
    throw InputError("--convergence: expected rounds or literal, got '" + convergence + "'");
  }
  if (args.Has("--step")) {
    o.initial_step = o.max_step = args.Double("--step", o.initial_step);
    if (!(o.initial_step > 0.0)) {
      throw InputError("--step: must be positive, got '" + *args.Value("--step") + "'");
    }
  }
  o.min_step = args.Double("--min-step", o.min_step);
  if (!(o.min_step >= 0.0)) {
    throw InputError("--min-step: must be non-negative, got '" + *args.Value("--min-step") + "'");
  }
  s.mu = args.Double("--mu", s.mu);
  s.cone_edges = args.Int("--cone-edges", s.cone_edges);
  s.torque_scale = args.String("--torque-scale", s.torque_scale);
  if (args.Has("--torque-origin")) {
    s.torque_origin = ParseTorqueOrigin(*args.Value("--torque-origin"));
  }
  const std::string step_scope = args.String("--step-scope", "restart");
  if (step_scope == "episode") {
    o.step_scope = StepScope::kEpisode;
  } else if (step_scope != "restart") {
    throw InputError("--step-scope: expected restart or episode, got '" + step_scope + "'");
  }
  const std::string restart_start = args.String("--restart-start", "fresh");
  if (restart_start == "continue") {
    o.restart_start = RestartStart::kContinue;
  } else if (restart_start != "fresh") {
    throw InputError("--restart-start: expected fresh or continue, got '" + restart_start + "'");
  }
  const std::string order = args.String("--finger-order", "random");
  if (order != "random") {
    // 1-based on the command line, as the paper numbers its fingers.
    std::stringstream in(order);
    std::string item;
    while (std::getline(in, item, ',')) {
      char* end = nullptr;
      const long finger = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || finger < 1 || finger > 1000) {
        throw InputError("--finger-order: expected random or fingers like 4,1,2,3, got '" + order +
                         "'");
      }
      o.finger_order.push_back(static_cast<int>(finger) - 1);
    }
    // Said here in the command line's 1-based numbers; the library checks the 0-based order.
    std::vector<int> sorted = o.finger_order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < static_cast<int>(sorted.size()); ++i) {
      if (static_cast<int>(sorted.size()) != o.fingers || sorted[i] != i) {
        throw InputError("--finger-order: expected each of the fingers 1.." +
                         std::to_string(o.fingers) + " once, got '" + order + "'");
      }
    }
  }
  s.episodes = args.Long("--episodes", 0);
  if (args.Has("--episodes") && s.episodes < 1) {
    throw InputError("--episodes: must be at least 1, got '" + *args.Value("--episodes") + "'");
  }
  s.trace = args.Has("--trace");
  if (o.fingers < 2) {
    throw InputError("--fingers: must be at least 2, got '" + *args.Value("--fingers") + "'");
  }
  if (o.K < 1) throw InputError("--K: must be at least 1, got '" + *args.Value("--K") + "'");
  if (o.restarts < 1) {
    throw InputError("--restarts: must be at least 1, got '" + *args.Value("--restarts") + "'");
  }
  if (o.threads < 0) {
    throw InputError("--threads: must be non-negative, got '" + *args.Value("--threads") + "'");
  }
  if (!(s.mu >= 0.0)) {
    throw InputError("--mu: must be non-negative, got '" + *args.Value("--mu") + "'");
  }
  if (s.cone_edges < 3) {
    throw InputError("--cone-edges: must be at least 3, got '" + *args.Value("--cone-edges") + "'");
  }
  return s;
}

namespace {

double TorqueScale(const Eigen::MatrixX3d& points, const Eigen::Vector3d& c, double max_radius,
                   const std::string& spec) {
  if (spec == "max_radius") return max_radius;
  if (spec == "unit") return 1.0;
  if (spec == "mean_radius") {
    if (points.rows() == 0) return 1.0;
    return (points.rowwise() - c.transpose()).rowwise().norm().mean();
  }
  char* end = nullptr;
  const double x = std::strtod(spec.c_str(), &end);
  if (spec.empty() || *end != '\0' || !std::isfinite(x) || !(x > 0.0)) {
    throw InputError(
        "--torque-scale: expected max_radius, mean_radius, unit or a positive "
        "number, got '" +
        spec + "'");
  }
  return x;
}

std::vector<double> Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

GraspModel MakeGraspModel(const TriangleMesh& mesh, const PlanSetup& setup) {
  GraspModel model = MeshGraspModel(mesh, setup.mu, setup.cone_edges);
  model.torque_origin = TorqueOriginOf(mesh, setup.torque_origin);
  model.torque_scale =
      TorqueScale(mesh.vertices(), mesh.center_of_mass(), mesh.max_radius(), setup.torque_scale);
  return model;
}

GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const PlanSetup& setup) {
  GraspModel model;
  model.mu = setup.mu;
  model.cone_edges = setup.cone_edges;
  model.torque_origin = points.rows() > 0 ? Eigen::Vector3d(points.colwise().mean().transpose())
                                          : Eigen::Vector3d::Zero();
  const double max_radius =
      points.rows() > 0
          ? (points.rowwise() - model.torque_origin.transpose()).rowwise().norm().maxCoeff()
          : 1.0;
  model.torque_scale = TorqueScale(points, model.torque_origin, max_radius, setup.torque_scale);
  return model;
}

MeshGeometry::MeshGeometry(const TriangleMesh& mesh) : mesh_(mesh) {}

double MeshGeometry::DihedralDegrees(int f, int g) const {
  if (f == g) return 0.0;
  const double c =
      std::clamp(mesh_.face_normals().row(f).dot(mesh_.face_normals().row(g)), -1.0, 1.0);
  return std::acos(c) * 180.0 / M_PI;
}

nlohmann::json MeshContactJson(const MeshInput& input, const SurfacePoint& point) {
  const TriangleMesh& mesh = input.mesh;
  nlohmann::json c;
  c["face"] = point.face;
  c["bary"] = {point.alpha1, point.alpha2};
  c["p"] = Vec(point.Position(mesh));
  c["n"] = Vec(mesh.face_normals().row(point.face).transpose());
  if (!mesh.patch_ids().empty()) c["patch"] = mesh.patch_ids()[point.face];
  return c;
}

namespace {

// "random", or the fixed order 1-based as on the command line.
nlohmann::json FingerOrderJson(const std::vector<int>& order) {
  if (order.empty()) return "random";
  nlohmann::json fingers = nlohmann::json::array();
  for (const int i : order) fingers.push_back(i + 1);
  return fingers;
}

}  // namespace

nlohmann::json SettingsJson(const PlanSetup& setup, const PlannerOptions& o) {
  return {{"fingers", o.fingers},
          {"K", o.K},
          {"restarts", o.restarts},
          {"mu", setup.mu},
          {"cone_edges", setup.cone_edges},
          {"metric", MetricName(o.metric)},
          {"evaluator", EvaluatorName(o.evaluator)},
          {"convergence", o.convergence == Convergence::kRounds ? "rounds" : "literal"},
          {"prune", o.prune},
          {"initial_step", o.initial_step},
          {"max_step", o.max_step},
          {"min_step", o.min_step},
          {"torque_scale", setup.torque_scale},
          {"torque_origin", TorqueOriginName(setup.torque_origin)},
          {"step_scope", StepScopeName(o.step_scope)},
          {"restart_start", RestartStartName(o.restart_start)},
          {"finger_order", FingerOrderJson(o.finger_order)},
          {"threads", o.threads}};
}

namespace {

struct Crossings {
  int sharp = 0;
  int patch = 0;
};

Crossings CountCrossings(const std::vector<std::vector<SurfacePoint>>& paths,
                         const TriangleMesh& mesh, const MeshGeometry& geometry) {
  Crossings c;
  for (const auto& path : paths) {
    for (size_t k = 1; k < path.size(); ++k) {
      const int f = path[k - 1].face, g = path[k].face;
      if (f == g) continue;
      if (geometry.DihedralDegrees(f, g) > kSharpEdgeDegrees) ++c.sharp;
      if (!mesh.patch_ids().empty() && mesh.patch_ids()[f] != mesh.patch_ids()[g]) ++c.patch;
    }
  }
  return c;
}

}  // namespace

nlohmann::json PlanResultJson(const PlanResult& result, const MeshInput& input,
                              const MeshGeometry& geometry, const PlanSetup& setup,
                              const PlannerOptions& options, const std::string& planner,
                              long sample_evaluations) {
  nlohmann::json j;
  j["planner"] = planner;
  j["mesh"] = input.path;
  j["triangles"] = input.mesh.num_faces();
  j["q"] = result.q;
  j["force_closure"] = result.force_closure;
  nlohmann::json contacts = nlohmann::json::array();
  for (const SurfacePoint& p : result.contacts) contacts.push_back(MeshContactJson(input, p));
  j["contacts"] = contacts;
  j["termination"] = PlanTerminationName(result.termination);
  j["evaluations"] = result.evaluations;
  j["full_evaluations"] = result.full_evaluations;
  j["pruned_evaluations"] = result.pruned_evaluations;
  j["triangles_visited"] = result.triangles_visited;
  j["triangles_visited_all"] = result.triangles_visited_all;
  j["seconds"] = result.seconds;
  j["seed"] = options.seed;
  j["settings"] = SettingsJson(setup, options);
  if (planner == "sample") {
    j["settings"]["evaluations"] = sample_evaluations;
  } else {
    j["threshold"] = result.threshold;
    j["best_restart"] = result.best_restart;
    const RestartResult& best = result.restarts[result.best_restart];
    Crossings in_best = CountCrossings(best.paths, input.mesh, geometry), all;
    for (const RestartResult& r : result.restarts) {
      const Crossings c = CountCrossings(r.paths, input.mesh, geometry);
      all.sharp += c.sharp;
      all.patch += c.patch;
    }
    j["sharp_crossings"] = in_best.sharp;
    j["sharp_crossings_all"] = all.sharp;
    j["patch_crossings"] = in_best.patch;
    j["patch_crossings_all"] = all.patch;
    j["start_q"] = best.start_q;
    nlohmann::json restarts = nlohmann::json::array();
    for (const RestartResult& r : result.restarts) {
      restarts.push_back({{"q", r.q},
                          {"start_q", r.start_q},
                          {"termination", RestartTerminationName(r.termination)},
                          {"threshold_reached", r.threshold_reached},
                          {"move_limit_hits", r.move_limit_hits},
                          {"draws", r.draws},
                          {"rounds", r.rounds},
                          {"evaluations", r.evaluations},
                          {"triangles_visited", r.triangles_visited}});
    }
    j["restarts"] = restarts;
    if (setup.trace) {
      nlohmann::json paths = nlohmann::json::array();
      for (const auto& path : best.paths) {
        nlohmann::json positions = nlohmann::json::array(), faces = nlohmann::json::array();
        for (const SurfacePoint& p : path) {
          positions.push_back(Vec(p.Position(input.mesh)));
          faces.push_back(p.face);
        }
        paths.push_back({{"positions", positions}, {"faces", faces}});
      }
      j["paths"] = paths;
      nlohmann::json start = nlohmann::json::array();
      for (const SurfacePoint& p : best.start) start.push_back(MeshContactJson(input, p));
      j["start"] = start;
    }
  }
  if (!result.message.empty()) j["message"] = result.message;
  if (options.record_curve) j["curve"] = result.curve;
  return j;
}

nlohmann::json SampleResultJson(const SampleResult& result, const MeshInput& input,
                                const PlanSetup& setup, const PlannerOptions& options,
                                long evaluations) {
  nlohmann::json j;
  j["planner"] = "sample";
  j["mesh"] = input.path;
  j["triangles"] = input.mesh.num_faces();
  j["q"] = result.q;
  j["force_closure"] = result.force_closure;
  nlohmann::json contacts = nlohmann::json::array();
  for (const SurfacePoint& p : result.contacts) contacts.push_back(MeshContactJson(input, p));
  j["contacts"] = contacts;
  j["termination"] = SampleTerminationName(result.termination);
  j["evaluations"] = result.evaluations;
  j["full_evaluations"] = result.full_evaluations;
  j["pruned_evaluations"] = result.pruned_evaluations;
  const std::vector<int> one_each(options.fingers, 1);
  j["triangles_visited"] = one_each;
  j["triangles_visited_all"] = one_each;
  j["seconds"] = result.seconds;
  j["seed"] = options.seed;
  j["settings"] = SettingsJson(setup, options);
  j["settings"]["evaluations"] = evaluations;
  if (!result.message.empty()) j["message"] = result.message;
  if (options.record_curve) j["curve"] = result.curve;
  return j;
}

std::string Summary(const nlohmann::json& record) {
  char buf[256];
  const double q = record.value("q", std::nan(""));
  std::snprintf(buf, sizeof buf, "q %.6g (%s), %ld evaluations, %.1f ms, seed %llu", q,
                record.value("force_closure", false) ? "force closure" : "no force closure",
                record.value("evaluations", 0L), 1000.0 * record.value("seconds", 0.0),
                static_cast<unsigned long long>(record.value("seed", 0ULL)));
  return buf;
}

}  // namespace trigrasp::cli
