#pragma once

// One `plan` or `sample` episode on a mesh, as a JSON record: what the commands run per seed and
// what the Python module's plan() and sample() return.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cli {

// The surface, grasp model and geometry of one mesh under one setup, built once for any number
// of episodes. `input` and `setup` must outlive it.
class MeshEpisodes {
 public:
  // Throws InputError for a torque scale out of range for this mesh (MakeGraspModel).
  MeshEpisodes(const MeshInput& input, const PlanSetup& setup, bool sample);

  // The record of the episode with this seed on `threads` threads (PlanResultJson or
  // SampleResultJson), the result's one-line report in *brief when brief is not null.
  nlohmann::json Run(std::uint64_t seed, int threads, std::string* brief = nullptr) const;

  // "plan" or "sample".
  const std::string& planner() const { return planner_; }

 private:
  const MeshInput& input_;
  const PlanSetup& setup_;
  bool sample_;
  std::string planner_;
  MeshSurface surface_;
  GraspModel model_;
  MeshGeometry geometry_;
};

}  // namespace trigrasp::cli
