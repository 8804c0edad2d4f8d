#include "cli/plan_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace trigrasp::cli {

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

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
  c["p"] = Vec3Json(point.Position(mesh));
  c["n"] = Vec3Json(mesh.face_normals().row(point.face).transpose());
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
  nlohmann::json j = {
      {"fingers", o.fingers},
      {"K", o.K},
      {"restarts", o.restarts},
      {"mu", setup.mu},
      {"cone_edges", setup.cone_edges},
      {"metric", MetricName(o.metric)},
      {"evaluator", EvaluatorName(o.evaluator)},
      {"convergence", o.paper.convergence == Convergence::kRounds ? "rounds" : "literal"},
      {"prune", o.prune},
      {"initial_step", o.initial_step},
      {"max_step", o.max_step},
      {"min_step", o.min_step},
      {"torque_scale", setup.torque_scale},
      {"torque_origin", TorqueOriginName(setup.torque_origin)},
      {"step_scope", StepScopeName(o.paper.step_scope)},
      {"restart_start", RestartStartName(o.paper.restart_start)},
      {"finger_order", FingerOrderJson(o.paper.finger_order)},
      {"threads", o.threads}};
  if (o.polish) j["polish"] = true;  // only when on, so that records without it keep their bytes
  if (o.polish && o.polish_options.hops > 0) j["polish_hops"] = o.polish_options.hops;
  if (o.polish && o.polish_options.smooth_steps > 0) {
    j["polish_smooth"] = o.polish_options.smooth_steps;
  }
  if (o.polish && o.polish_options.best_restarts > 0)
    j["polish_best"] = o.polish_options.best_restarts;
  if (o.polish && o.polish_options.screen_steps > 0)
    j["polish_screen"] = o.polish_options.screen_steps;
  if (setup.contact == ContactType::kSoft) {
    j["contact"] = "soft";
    j["torsion"] = setup.torsion.empty() ? kDefaultTorsion : setup.torsion;
  }
  if (setup.min_mu) j["min_mu"] = true;
  if (!std::isinf(o.max_span)) j["max_span"] = o.max_span;
  return j;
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

// The fields that a plan record and a sample record share.
template <typename Result>
nlohmann::json RecordHead(const Result& result, const MeshInput& input, const PlanSetup& setup,
                          const PlannerOptions& options, const std::string& planner) {
  nlohmann::json j;
  j["planner"] = planner;
  j["mesh"] = input.path;
  if (!input.hash.empty()) j["mesh_hash"] = input.hash;  // FileHash: what `view` checks
  j["triangles"] = input.mesh.num_faces();
  j["q"] = result.q;
  j["force_closure"] = result.force_closure;
  nlohmann::json contacts = nlohmann::json::array();
  for (const SurfacePoint& p : result.contacts) contacts.push_back(MeshContactJson(input, p));
  j["contacts"] = contacts;
  j["evaluations"] = result.evaluations;
  j["full_evaluations"] = result.full_evaluations;
  j["pruned_evaluations"] = result.pruned_evaluations;
  j["seconds"] = result.seconds;
  j["seed"] = options.seed;
  j["settings"] = SettingsJson(setup, options);
  return j;
}

}  // namespace

nlohmann::json PlanResultJson(const PlanResult& result, const MeshInput& input,
                              const MeshGeometry& geometry, const PlanSetup& setup,
                              const PlannerOptions& options, const std::string& planner) {
  nlohmann::json j = RecordHead(result, input, setup, options, planner);
  j["termination"] = PlanTerminationName(result.termination);
  j["triangles_visited"] = result.triangles_visited;
  j["triangles_visited_all"] = result.triangles_visited_all;
  j["threshold"] = result.threshold;
  j["best_restart"] = result.best_restart;
  if (result.best_restart < 0) {  // no grasp obeyed the rules: nothing was walked
    for (const char* key :
         {"sharp_crossings", "sharp_crossings_all", "patch_crossings", "patch_crossings_all"}) {
      j[key] = 0;
    }
    j["start_q"] = nullptr;
    j["restarts"] = RestartsJson(result.restarts, "triangles_visited");
    if (!result.message.empty()) j["message"] = result.message;
    if (options.record_curve) j["curve"] = result.curve;
    return j;
  }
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
  j["restarts"] = RestartsJson(result.restarts, "triangles_visited");
  if (setup.trace) {
    j["paths"] = PathsJson<SurfacePoint>(
        best, [&](const SurfacePoint& p) { return p.Position(input.mesh); }, "faces");
    nlohmann::json start = nlohmann::json::array();
    for (const SurfacePoint& p : best.start) start.push_back(MeshContactJson(input, p));
    j["start"] = start;
  }
  if (!result.message.empty()) j["message"] = result.message;
  if (options.record_curve) j["curve"] = result.curve;
  return j;
}

nlohmann::json SampleResultJson(const SampleResult& result, const MeshInput& input,
                                const PlanSetup& setup, const PlannerOptions& options) {
  nlohmann::json j = RecordHead(result, input, setup, options, "sample");
  j["termination"] = SampleTerminationName(result.termination);
  const std::vector<int> one_each(options.fingers, 1);
  j["triangles_visited"] = one_each;
  j["triangles_visited_all"] = one_each;
  j["settings"]["evaluations"] = setup.evaluations;
  if (result.failed_draws > 0) j["failed_draws"] = result.failed_draws;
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
