#pragma once

// The JSON records of the commands that plan on a mesh (plan, sample, plan-jaw) and of info, and
// the pieces that every planning record shares (the smooth and the cloud records take them too).
// The fields are those of docs/formats.md.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/planning_options.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::app {

// [x, y, z]
nlohmann::json Vec3Json(const Eigen::Vector3d& v);

// The angle between the outward normals of two faces of a mesh, for counting the sharp edges a
// path crosses.
class DihedralAngles {
 public:
  explicit DihedralAngles(const TriangleMesh& mesh);
  // In degrees (0 when f == g).
  double Degrees(int f, int g) const;

 private:
  const TriangleMesh& mesh_;
};

// An edge is sharp above this dihedral angle.
inline constexpr double kSharpEdgeDegrees = 30.0;

// {"face", "bary", "p", "n", "patch"?} of a mesh location.
nlohmann::json MeshContactJson(const MeshInput& input, const SurfacePoint& point);

// The settings part of a record: every option that affects the result (threads included, though
// it does not). The planner's metric is the model's.
nlohmann::json SettingsJson(const GraspModelOptions& model, const PlannerOptions& planner,
                            const OutputOptions& output);

// The "restarts" array: per restart q, start_q, how it ended, whether its draws reached Thr, how
// often the move limit stopped a finger, draws, rounds, evaluations, and the elements each finger
// visited under `visited_key` ("triangles_visited" on a mesh, "points_visited" on a cloud);
// after a polish also walk_q (where the walk ended) and how the polish went.
template <typename Location>
nlohmann::json RestartsJson(const std::vector<BasicRestartResult<Location>>& restarts,
                            const std::string& visited_key);

// The "paths" of a restart: per finger {"positions": [[x, y, z], ...], ids_key: [element, ...]},
// each location placed by `position`.
template <typename Location>
nlohmann::json PathsJson(const BasicRestartResult<Location>& restart,
                         const std::function<Eigen::Vector3d(const Location&)>& position,
                         const std::string& ids_key);

// The record of one planning episode on a mesh (`trigrasp plan --help`), by the planner named.
nlohmann::json PlanRecord(const PlanResult& result, const MeshInput& input,
                          const DihedralAngles& angles, const GraspModelOptions& model,
                          const PlannerOptions& planner, const OutputOptions& output,
                          const std::string& planner_name);

// The record of one random-sampling episode (`trigrasp sample`): the fields of a plan record that
// a sampler has, each finger having visited the one element it was drawn on.
nlohmann::json SampleRecord(const SampleResult& result, const MeshInput& input,
                            const GraspModelOptions& model, const PlannerOptions& planner,
                            const SampleOptions& sample, const OutputOptions& output);

// The jaw's settings ("settings"."jaw" of a plan-jaw record).
nlohmann::json JawSettingsJson(const JawOptions& jaw);

// The record of one plan-jaw episode: plan's record of it, plus width, approach, approach_index
// and pose (null when no pair had room) and settings.jaw.
nlohmann::json JawRecord(const JawPlanResult& result, const MeshInput& input,
                         const DihedralAngles& angles, const JawSetup& setup,
                         const PlannerOptions& planner);

// {"length": n, "steps": [[e, q], ...]} of a best-so-far curve of n values: the 1-based
// evaluations e at which the value changed (the first always), with the value from there on, so
// that the curve is curve[i] = q of the last pair with e <= i + 1. A NaN or an infinity is written
// as null, as in "curve".
nlohmann::json CurveStepsJson(const std::vector<double>& curve);

// Adds "curve" (output.curve) and "curve_steps" (output.curve_steps) of the result's curve.
void AddCurve(const std::vector<double>& curve, const OutputOptions& output,
              nlohmann::json* record);

// "min_mu" of a record: the number, or null when no mu up to 10 closes the grasp.
nlohmann::json MinMuJson(double mu);

// One line for stderr: "q 0.4123 (force closure), 2981 evaluations, 12.3 ms, seed 1".
std::string Summary(const nlohmann::json& record);

// What `trigrasp info` prints about a mesh: vertices, triangles, closed, boundary_edges,
// components, non_manifold_edges, non_manifold_vertices, degenerate_faces,
// orientation_ambiguous, area, volume, center_of_mass, max_radius, bbox, and when present
// out_of_range and patches (see `trigrasp info --help`).
nlohmann::ordered_json MeshInfoJson(const MeshInput& input);

// ---- Implementation of the templates.

template <typename Location>
nlohmann::json RestartsJson(const std::vector<BasicRestartResult<Location>>& restarts,
                            const std::string& visited_key) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : restarts) {
    out.push_back({{"q", r.q},
                   {"start_q", r.start_q},
                   {"termination", RestartTerminationName(r.termination)},
                   {"threshold_reached", r.threshold_reached},
                   {"move_limit_hits", r.move_limit_hits},
                   {"draws", r.draws},
                   {"rounds", r.rounds},
                   {"evaluations", r.evaluations},
                   {visited_key, r.triangles_visited}});
    if (r.polished) {
      out.back()["walk_q"] = r.walk_q;
      out.back()["polish"] = {{"termination", PolishTerminationName(r.polish.termination)},
                              {"steps", r.polish.iterations},
                              {"accepted", r.polish.accepted},
                              {"evaluations", r.polish.evaluations},
                              {"crossings", r.polish.crossings},
                              {"hops", r.polish.hops}};
      // Only when some grasp could not be evaluated, so that records without keep their bytes.
      if (r.polish.unevaluable > 0) out.back()["polish"]["unevaluable"] = r.polish.unevaluable;
      if (r.polish_continued) out.back()["polish"]["continued"] = true;
      if (r.polish.smooth_iterations > 0) {
        out.back()["polish"]["smooth_steps"] = r.polish.smooth_iterations;
      }
      if (!std::isnan(r.polish.overstated_q)) {
        out.back()["polish"]["fast_evaluator_overstated_q"] = r.polish.overstated_q;
      }
    }
  }
  return out;
}

template <typename Location>
nlohmann::json PathsJson(const BasicRestartResult<Location>& restart,
                         const std::function<Eigen::Vector3d(const Location&)>& position,
                         const std::string& ids_key) {
  nlohmann::json paths = nlohmann::json::array();
  for (const auto& path : restart.paths) {
    nlohmann::json positions = nlohmann::json::array(), ids = nlohmann::json::array();
    for (const Location& p : path) {
      positions.push_back(Vec3Json(position(p)));
      ids.push_back(ElementOf(p));
    }
    paths.push_back({{"positions", positions}, {ids_key, ids}});
  }
  return paths;
}

}  // namespace trigrasp::app
