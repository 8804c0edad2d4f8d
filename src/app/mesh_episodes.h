#pragma once

// The episodes of the commands that plan on a mesh (plan, sample, plan-jaw): what the commands
// run per seed, what `trigrasp label` stores and what the Python module returns.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/planning_options.h"
#include "app/records.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/closest_point.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::app {

// One episode: its record, the grasp it found (no contacts when none obeyed the rules) and the
// result's one-line report.
struct Episode {
  nlohmann::json record;  // with "units_warning" when the set-up's warning is not empty
  std::vector<SurfacePoint> contacts;
  std::string brief;
};

// The surface, grasp model and geometry of one mesh under one set-up, built once for any number
// of episodes; any threads may run episodes at once. `input` and `setup` must outlive it.
// Throws OptionError when the grasp model is out of range for this mesh (MakeGraspModel).
class PlanEpisodes {
 public:
  PlanEpisodes(const MeshInput& input, const PlanSetup& setup);
  // The episode with this seed on `threads` threads (PlanRecord).
  Episode Run(std::uint64_t seed, int threads) const;
  // The likely unit mismatch of the mesh and the hand's reach (max_span), or "" (UnitMismatch).
  const std::string& warning() const { return warning_; }

 private:
  const MeshInput& input_;
  const PlanSetup& setup_;
  MeshSurface surface_;
  GraspModel model_;
  DihedralAngles angles_;
  std::unique_ptr<ClosestPoints> nearest_;  // with robust draws: where perturbed contacts go
  std::string warning_;
};

class SampleEpisodes {
 public:
  SampleEpisodes(const MeshInput& input, const SampleSetup& setup);
  Episode Run(std::uint64_t seed, int threads) const;      // SampleRecord
  const std::string& warning() const { return warning_; }  // as PlanEpisodes'

 private:
  const MeshInput& input_;
  const SampleSetup& setup_;
  MeshSurface surface_;
  GraspModel model_;
  std::string warning_;
};

class JawEpisodes {
 public:
  JawEpisodes(const MeshInput& input, const JawSetup& setup);
  Episode Run(std::uint64_t seed, int threads) const;  // JawRecord
  // The likely unit mismatch of the mesh and the jaw (its max_width, its fingers), or "".
  const std::string& warning() const { return warning_; }

 private:
  const MeshInput& input_;
  const JawSetup& setup_;
  GraspModel model_;
  DihedralAngles angles_;
  std::unique_ptr<JawScene> scene_;  // with robust draws: where the perturbed jaw closes
  std::string warning_;
};

}  // namespace trigrasp::app
