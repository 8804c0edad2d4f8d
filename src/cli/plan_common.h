#pragma once

// What the planning commands (plan, sample, smooth, plan-cloud) share: their options, the grasp
// model built from them, and the JSON they write.

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/mesh_input.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cli {

// Flags every planning command accepts (add your own to the set before parsing).
std::set<std::string> PlanValueFlags();
std::set<std::string> PlanSwitches();
// The OPTIONS part of --help for these flags.
std::string PlanOptionsHelp(bool sample);

struct PlanSetup {
  PlannerOptions options;  // seed, threads, K, restarts, fingers, metric, ...
  double mu = 0.5;
  int cone_edges = 8;
  std::string torque_scale = "max_radius";  // max_radius | mean_radius | unit | a number
  TorqueOrigin torque_origin = TorqueOrigin::kCentreOfMass;
  long episodes = 0;   // 0: one episode, one JSON object; N: a JSON Lines batch
  bool trace = false;  // paths of every finger
};

// Parses the shared flags; throws InputError naming a bad value.
PlanSetup ParsePlanSetup(const Args& args);

// mu and m from the setup; torques about the mesh's centre of mass, scaled as the setup says.
GraspModel MakeGraspModel(const TriangleMesh& mesh, const PlanSetup& setup);
// The same for a set of points (a cloud): centroid and the chosen radius of the points.
GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const PlanSetup& setup);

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

// The record of one planning episode on a mesh (design of `trigrasp plan --help`).
nlohmann::json PlanResultJson(const PlanResult& result, const MeshInput& input,
                              const MeshGeometry& geometry, const PlanSetup& setup,
                              const PlannerOptions& options, const std::string& planner,
                              long sample_evaluations);

// The record of one random-sampling episode (`trigrasp sample`): the fields of a plan record that
// a sampler has, each finger having visited the one element it was drawn on.
nlohmann::json SampleResultJson(const SampleResult& result, const MeshInput& input,
                                const PlanSetup& setup, const PlannerOptions& options,
                                long evaluations);

// One line for stderr: "q 0.4123 (force closure), 2981 evaluations, 12.3 ms, seed 1".
std::string Summary(const nlohmann::json& record);

// The settings part of a record (everything that affects the result).
nlohmann::json SettingsJson(const PlanSetup& setup, const PlannerOptions& options);

}  // namespace trigrasp::cli
