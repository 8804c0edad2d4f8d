#include "app/records.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include "trigrasp/check.h"

namespace trigrasp::app {

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

DihedralAngles::DihedralAngles(const TriangleMesh& mesh) : mesh_(mesh) {}

double DihedralAngles::Degrees(int f, int g) const {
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

// "random", or the fixed order 1-based as the option takes it.
nlohmann::json FingerOrderJson(const std::vector<int>& order) {
  if (order.empty()) return "random";
  nlohmann::json fingers = nlohmann::json::array();
  for (const int i : order) fingers.push_back(i + 1);
  return fingers;
}

}  // namespace

nlohmann::json SettingsJson(const GraspModelOptions& model, const PlannerOptions& o,
                            const OutputOptions& output) {
  nlohmann::json j = {{"fingers", o.fingers},
                      {"K", o.K},
                      {"restarts", o.restarts},
                      {"mu", model.mu},
                      {"cone_edges", model.cone_edges},
                      {"metric", MetricName(model.metric)},
                      {"evaluator", EvaluatorName(o.evaluator)},
                      {"convergence", ConvergenceName(o.paper.convergence)},
                      {"prune", o.prune},
                      {"initial_step", o.initial_step},
                      {"max_step", o.max_step},
                      {"min_step", o.min_step},
                      {"torque_scale", TorqueScaleName(model.torque_scale)},
                      {"torque_origin", TorqueOriginName(model.torque_origin)},
                      {"step_scope", StepScopeName(o.paper.step_scope)},
                      {"restart_start", RestartStartName(o.paper.restart_start)},
                      {"finger_order", FingerOrderJson(o.paper.finger_order)},
                      {"threads", o.threads}};
  // The polish's fields only when it is on, so that records without it keep their bytes.
  if (o.polish) {
    const PolishOptions& p = o.polish_options;
    j["polish"] = true;
    if (p.hops > 0) j["polish_hops"] = p.hops;
    if (p.smooth_steps > 0) j["polish_smooth"] = p.smooth_steps;
    if (p.best_restarts > 0) j["polish_best"] = p.best_restarts;
    if (p.screen_steps > 0) j["polish_screen"] = p.screen_steps;
  }
  if (model.contact == ContactType::kSoft) {
    j["contact"] = "soft";
    j["torsion"] = TorsionName(model.torsion);
  }
  if (output.min_mu) j["min_mu"] = true;
  if (!std::isinf(o.max_span)) j["max_span"] = o.max_span;
  if (o.fingertip_radius > 0.0) j["fingertip_radius"] = o.fingertip_radius;
  if (o.max_evaluations > 0) j["max_evaluations"] = o.max_evaluations;
  if (o.time_limit > 0.0) j["time_limit"] = o.time_limit;
  return j;
}

namespace {

struct Crossings {
  int sharp = 0;
  int patch = 0;
};

Crossings CountCrossings(const std::vector<std::vector<SurfacePoint>>& paths,
                         const TriangleMesh& mesh, const DihedralAngles& angles) {
  Crossings c;
  for (const auto& path : paths) {
    for (size_t k = 1; k < path.size(); ++k) {
      const int f = path[k - 1].face, g = path[k].face;
      if (f == g) continue;
      if (angles.Degrees(f, g) > kSharpEdgeDegrees) ++c.sharp;
      if (!mesh.patch_ids().empty() && mesh.patch_ids()[f] != mesh.patch_ids()[g]) ++c.patch;
    }
  }
  return c;
}

// The fields that a plan record and a sample record share.
template <typename Result>
nlohmann::json RecordHead(const Result& result, const MeshInput& input,
                          const GraspModelOptions& model, const PlannerOptions& planner,
                          const OutputOptions& output, const std::string& planner_name) {
  nlohmann::json j;
  j["planner"] = planner_name;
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
  j["seed"] = planner.seed;
  j["settings"] = SettingsJson(model, planner, output);
  AddMeshSettings(input.options, &j["settings"]);
  j["mesh_input"] = MeshInputJson(input);
  return j;
}

}  // namespace

nlohmann::json PlanRecord(const PlanResult& result, const MeshInput& input,
                          const DihedralAngles& angles, const GraspModelOptions& model,
                          const PlannerOptions& planner, const OutputOptions& output,
                          const std::string& planner_name) {
  nlohmann::json j = RecordHead(result, input, model, planner, output, planner_name);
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
    AddCurve(result.curve, output, &j);
    return j;
  }
  const RestartResult& best = result.restarts[result.best_restart];
  Crossings in_best = CountCrossings(best.paths, input.mesh, angles), all;
  for (const RestartResult& r : result.restarts) {
    const Crossings c = CountCrossings(r.paths, input.mesh, angles);
    all.sharp += c.sharp;
    all.patch += c.patch;
  }
  j["sharp_crossings"] = in_best.sharp;
  j["sharp_crossings_all"] = all.sharp;
  j["patch_crossings"] = in_best.patch;
  j["patch_crossings_all"] = all.patch;
  j["start_q"] = best.start_q;
  j["restarts"] = RestartsJson(result.restarts, "triangles_visited");
  if (output.trace) {
    j["paths"] = PathsJson<SurfacePoint>(
        best, [&](const SurfacePoint& p) { return p.Position(input.mesh); }, "faces");
    nlohmann::json start = nlohmann::json::array();
    for (const SurfacePoint& p : best.start) start.push_back(MeshContactJson(input, p));
    j["start"] = start;
  }
  if (!result.message.empty()) j["message"] = result.message;
  AddCurve(result.curve, output, &j);
  return j;
}

nlohmann::json SampleRecord(const SampleResult& result, const MeshInput& input,
                            const GraspModelOptions& model, const PlannerOptions& planner,
                            const SampleOptions& sample, const OutputOptions& output) {
  nlohmann::json j = RecordHead(result, input, model, planner, output, "sample");
  j["termination"] = SampleTerminationName(result.termination);
  const std::vector<int> one_each(planner.fingers, 1);
  j["triangles_visited"] = one_each;
  j["triangles_visited_all"] = one_each;
  j["settings"]["evaluations"] = sample.evaluations;
  if (result.failed_draws > 0) j["failed_draws"] = result.failed_draws;
  if (!result.message.empty()) j["message"] = result.message;
  AddCurve(result.curve, output, &j);
  return j;
}

nlohmann::json CurveStepsJson(const std::vector<double>& curve) {
  nlohmann::json steps = nlohmann::json::array();
  for (std::size_t i = 0; i < curve.size(); ++i) {
    const double q = curve[i];
    // A step where the value differs from the previous one; NaN after NaN is no step.
    const bool same = i > 0 && (curve[i - 1] == q || (std::isnan(q) && std::isnan(curve[i - 1])));
    if (!same) steps.push_back({static_cast<long long>(i) + 1, q});
  }
  return {{"length", curve.size()}, {"steps", steps}};
}

void AddCurve(const std::vector<double>& curve, const OutputOptions& output,
              nlohmann::json* record) {
  if (output.curve) (*record)["curve"] = curve;
  if (output.curve_steps) (*record)["curve_steps"] = CurveStepsJson(curve);
}

nlohmann::json JawSettingsJson(const JawOptions& jaw) {
  nlohmann::json j = {{"max_width", jaw.max_width},
                      {"min_width", jaw.min_width},
                      {"finger_depth", jaw.finger_depth},
                      {"finger_width", jaw.finger_width},
                      {"finger_thickness", jaw.finger_thickness},
                      {"palm_length", jaw.palm_length},
                      {"palm_width", jaw.palm_width},
                      {"palm_depth", jaw.palm_depth},
                      {"approaches", jaw.approaches}};
  if (jaw.gripper_faces.rows() > 0) {
    // The mesh by its counts and a hash of its arrays (FNV-1a, 64 bits), and the transform.
    std::uint64_t hash = 1469598103934665603ULL;
    auto mix = [&hash](const void* data, std::size_t bytes) {
      const auto* p = static_cast<const unsigned char*>(data);
      for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ULL;
    };
    mix(jaw.gripper_vertices.data(), sizeof(double) * jaw.gripper_vertices.size());
    mix(jaw.gripper_faces.data(), sizeof(int) * jaw.gripper_faces.size());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    nlohmann::json transform = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
      transform.push_back({jaw.gripper_transform(r, 0), jaw.gripper_transform(r, 1),
                           jaw.gripper_transform(r, 2), jaw.gripper_transform(r, 3)});
    }
    j["gripper_mesh"] = {{"vertices", jaw.gripper_vertices.rows()},
                         {"faces", jaw.gripper_faces.rows()},
                         {"hash", hex},
                         {"transform", transform}};
  }
  return j;
}

nlohmann::json JawRecord(const JawPlanResult& result, const MeshInput& input,
                         const DihedralAngles& angles, const JawSetup& setup,
                         const PlannerOptions& planner) {
  nlohmann::json j =
      PlanRecord(result.plan, input, angles, setup.model, planner, setup.output, "plan-jaw");
  j["settings"]["jaw"] = JawSettingsJson(setup.jaw);
  if (result.pose) {
    const JawPose& p = *result.pose;
    j["width"] = p.width;
    j["approach"] = Vec3Json(p.approach);
    j["approach_index"] = p.approach_index;
    nlohmann::json pose = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) {
      pose.push_back({p.pose(r, 0), p.pose(r, 1), p.pose(r, 2), p.pose(r, 3)});
    }
    j["pose"] = pose;
  } else {
    j["width"] = j["approach"] = j["approach_index"] = j["pose"] = nullptr;
  }
  return j;
}

nlohmann::json MinMuJson(double mu) {
  return std::isfinite(mu) ? nlohmann::json(mu) : nlohmann::json(nullptr);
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

const char* CenterOfMassBasisName(CenterOfMassBasis basis) {
  switch (basis) {
    case CenterOfMassBasis::kVolume:
      return "volume";
    case CenterOfMassBasis::kVolumeFilledHoles:
      return "volume_filled_holes";
    case CenterOfMassBasis::kArea:
      return "area";
  }
  TRIGRASP_CHECK(false, "unknown centre of mass basis");
}

std::string OpenMeshNote(const TriangleMesh& mesh) {
  const int holes = mesh.diagnostics().holes;
  const std::string loops = std::to_string(holes) + (holes == 1 ? " hole" : " holes");
  if (mesh.center_of_mass_basis() == CenterOfMassBasis::kVolumeFilledHoles) {
    return "open mesh (" + loops +
           "): the centre of mass and the torque origin are those of the volume its holes, "
           "closed by --fill-holes, enclose";
  }
  return "open mesh (" + loops +
         "): the centre of mass and the torque origin are the area centroid of its surface, not "
         "of a solid (--fill-holes closes small holes for them)";
}

nlohmann::ordered_json MeshInfoJson(const MeshInput& input) {
  const TriangleMesh& mesh = input.mesh;
  const MeshDiagnostics& d = mesh.diagnostics();
  const auto vec = [](const Eigen::Vector3d& v) -> nlohmann::ordered_json {
    return {v.x(), v.y(), v.z()};
  };
  nlohmann::ordered_json out;
  out["vertices"] = mesh.num_vertices();
  out["triangles"] = mesh.num_faces();
  out["closed"] = mesh.closed();
  out["boundary_edges"] = d.boundary_edges;
  out["components"] = d.components;
  out["non_manifold_edges"] = 0;
  out["non_manifold_vertices"] = d.non_manifold_vertices;
  out["degenerate_faces"] = d.degenerate_faces_dropped;
  out["orientation_ambiguous"] = d.orientation_ambiguous;
  // A mesh with coordinates near the ends of double's range is planned on (Q is scale-free), but
  // its area and volume may not be representable: say so rather than print 0 or infinity.
  std::vector<std::string> out_of_range;
  const auto value = [&](const char* name, double x) -> nlohmann::ordered_json {
    if (std::isfinite(x) && x != 0.0) return x;
    out_of_range.push_back(name);
    return nullptr;
  };
  out["area"] = value("area", mesh.area());
  out["volume"] = mesh.volume() ? value("volume", *mesh.volume()) : nullptr;
  out["center_of_mass"] = vec(mesh.center_of_mass());
  out["max_radius"] = mesh.max_radius();
  out["bbox"] = {{"min", vec(mesh.bbox_min())}, {"max", vec(mesh.bbox_max())}};
  if (!out_of_range.empty()) out["out_of_range"] = out_of_range;
  if (input.patches_path) out["patches"] = input.patches.size();
  out["center_of_mass_basis"] = CenterOfMassBasisName(mesh.center_of_mass_basis());
  out["units"] = input.options.units;
  out["scale"] = input.scale;
  out["repairs"] = MeshRepairsJson(d);
  if (!mesh.closed()) {
    out["notes"] = {OpenMeshNote(mesh)};
  }
  return out;
}

}  // namespace trigrasp::app
