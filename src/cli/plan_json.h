#pragma once

// The JSON records of the planning commands: the pieces that plan, sample, smooth and plan-cloud
// write alike.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "trigrasp/mesh/surface_point.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cli {

// [x, y, z]
nlohmann::json Vec3Json(const Eigen::Vector3d& v);

// Per mesh edge: whether it is sharp (dihedral angle above 30 degrees), to count crossings.
class MeshGeometry {
 public:
  explicit MeshGeometry(const TriangleMesh& mesh);
  // The angle in degrees between the outward normals of faces f and g (0 when f == g).
  double DihedralDegrees(int f, int g) const;

 private:
  const TriangleMesh& mesh_;
};

inline constexpr double kSharpEdgeDegrees = 30.0;

// {"face", "bary", "p", "n", "patch"?} of a mesh location.
nlohmann::json MeshContactJson(const MeshInput& input, const SurfacePoint& point);

// The "restarts" array: per restart q, start_q, how it ended, whether its draws reached Thr, how
// often the move limit stopped a finger, draws, rounds, evaluations, and the elements each finger
// visited under `visited_key` ("triangles_visited" on a mesh, "points_visited" on a cloud);
// after a polish also walk_q (where the walk ended) and how the polish went.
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

// The "paths" of a restart: per finger {"positions": [[x, y, z], ...], ids_key: [element, ...]},
// each location placed by `position`.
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

// The record of one planning episode on a mesh (design of `trigrasp plan --help`).
nlohmann::json PlanResultJson(const PlanResult& result, const MeshInput& input,
                              const MeshGeometry& geometry, const PlanSetup& setup,
                              const PlannerOptions& options, const std::string& planner);

// The record of one random-sampling episode (`trigrasp sample`): the fields of a plan record that
// a sampler has, each finger having visited the one element it was drawn on.
nlohmann::json SampleResultJson(const SampleResult& result, const MeshInput& input,
                                const PlanSetup& setup, const PlannerOptions& options);

// One line for stderr: "q 0.4123 (force closure), 2981 evaluations, 12.3 ms, seed 1".
std::string Summary(const nlohmann::json& record);

// The settings part of a record (everything that affects the result).
nlohmann::json SettingsJson(const PlanSetup& setup, const PlannerOptions& options);

}  // namespace trigrasp::cli
