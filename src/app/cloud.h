#pragma once

// `trigrasp plan-cloud` (target trigrasp_app_cloud, which links the point-cloud planner and PCL):
// its options, its episodes on a cloud file or on clouds sampled from a mesh, and their records.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"
#include "app/planning_options.h"
#include "cloud/cloud_normals.h"
#include "cloud/cloud_surface.h"
#include "cloud/point_cloud.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::app {

// The cloud: where it comes from, how its normals are estimated and how a finger steps on it.
struct CloudOptions {
  std::string from_mesh;  // sample a cloud per episode from this mesh; "" for a cloud file
  std::string mesh;       // the true surface of a cloud file; "" for none
  cloud::CloudSampling sampling;
  cloud::NormalOptions normals;
  cloud::CloudSurfaceOptions surface;
  bool cloud_torque = false;  // torques about the points' centroid even when a mesh is known
};

struct CloudSetup {
  // The unit of the cloud file's and the meshes' coordinates (all scaled to metres as they are
  // read), and how the meshes are read.
  MeshInputOptions input;
  GraspModelOptions model;
  PlannerOptions planner;
  CloudOptions cloud;
  OutputOptions output;  // episodes, curve, trace, out, force
};

// `trigrasp plan-cloud`'s options, bound to *setup: the cloud, then the planning commands' groups
// that apply.
OptionTable CloudTable(CloudSetup* setup);

// One cloud with its normals and surface, and what the mesh says of its normals.
struct PreparedCloud {
  std::unique_ptr<cloud::CloudSurface> surface;
  std::optional<cloud::NormalError> normal_error;
};

// The episodes of one run: a cloud file read and prepared once, or (setup.cloud.from_mesh) a cloud
// sampled from the mesh per episode, from the episode's seed. Any threads may run episodes at
// once. `setup` must outlive it.
class CloudEpisodes {
 public:
  // Reads the mesh (from_mesh, or the file cloud's mesh) and the cloud file (`cloud_path`, "" with
  // from_mesh), scaled to metres from setup.input.units. Throws InputError "PATH: why" for a bad
  // file.
  CloudEpisodes(const CloudSetup& setup, const std::string& cloud_path);

  // The record of the episode with this seed on `threads` threads.
  nlohmann::json Run(std::uint64_t seed, int threads) const;

  // The files the episodes read (for a batch's provenance), and what the run is called.
  std::vector<std::string> inputs() const;
  std::string label() const;

 private:
  PreparedCloud Prepare(const Eigen::MatrixX3d& points, const Eigen::MatrixX3d* true_normals) const;
  GraspModel ModelFor(const Eigen::MatrixX3d& points) const;
  nlohmann::json Record(const PlannerOptions& o, const PreparedCloud& pc, const GraspModel& model,
                        const CloudPlanResult& r) const;

  const CloudSetup& setup_;
  std::string cloud_path_;
  std::optional<MeshInput> mesh_;
  std::optional<PreparedCloud> file_cloud_;
  std::optional<GraspModel> file_model_;
};

// One line for stderr: Summary, and q_true when the record has it.
std::string CloudSummary(const nlohmann::json& record);

}  // namespace trigrasp::app
