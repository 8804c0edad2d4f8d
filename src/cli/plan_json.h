#pragma once

// The JSON records of the planning commands: the pieces that plan, sample, smooth and plan-cloud
// write alike.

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

// The "restarts" array: per restart q, start_q, draws, rounds, evaluations, and the elements each
// finger visited under `visited_key` ("triangles_visited" on a mesh, "points_visited" on a cloud).
nlohmann::json RestartsJson(const std::vector<RestartResult>& restarts,
                            const std::string& visited_key);

// The "paths" of a restart: per finger {"positions": [[x, y, z], ...], ids_key: [element, ...]},
// each location placed by `position`.
nlohmann::json PathsJson(const RestartResult& restart,
                         const std::function<Eigen::Vector3d(const SurfacePoint&)>& position,
                         const std::string& ids_key);

// The record of one planning episode on a mesh (design of `trigrasp plan --help`).
nlohmann::json PlanResultJson(const PlanResult& result, const MeshInput& input,
                              const MeshGeometry& geometry, const PlanSetup& setup,
                              const PlannerOptions& options, const std::string& planner);

// One line for stderr: "q 0.4123 (force closure), 2981 evaluations, 12.3 ms, seed 1".
std::string Summary(const nlohmann::json& record);

// The settings part of a record (everything that affects the result).
nlohmann::json SettingsJson(const PlanSetup& setup, const PlannerOptions& options);

}  // namespace trigrasp::cli
