#pragma once

// One `plan-jaw` episode on a mesh, as a JSON record: what the command runs per seed and what
// `trigrasp label --planner plan-jaw` stores.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "trigrasp/grasp/contact_wrenches.h"

namespace trigrasp::cli {

// The grasp model and geometry of one mesh under one setup (setup.jaw, soft contacts), built once
// for any number of episodes. `input` and `setup` must outlive it.
class JawEpisodes {
 public:
  JawEpisodes(const MeshInput& input, const PlanSetup& setup);

  // plan's record of the episode with this seed, plus width, approach, approach_index and pose
  // (null when no pair had room) and settings.jaw; min_mu when the setup asks. The result's
  // one-line report in *brief when brief is not null.
  nlohmann::json Run(std::uint64_t seed, int threads, std::string* brief = nullptr) const;

 private:
  const MeshInput& input_;
  const PlanSetup& setup_;
  GraspModel model_;
  MeshGeometry geometry_;
};

}  // namespace trigrasp::cli
