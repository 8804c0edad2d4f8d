#pragma once

// `trigrasp smooth` (target trigrasp_app_smooth, which links the Ipopt baseline): its options,
// its episodes on a mesh with its patch file, and their records.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "app/mesh_input.h"
#include "app/options.h"
#include "app/planning_options.h"
#include "smooth_ipopt/patch.h"
#include "smooth_ipopt/smooth_planner.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/mesh/triangle_mesh.h"

namespace trigrasp::app {

struct SmoothSetup {
  MeshInputOptions mesh;    // the mesh's unit (its patch file is in the same unit), strict, fill
  GraspModelOptions model;  // hard contacts: a patch contact has no torsion
  // The walker's options (planner: fingers, K, restarts, seed, threads, ...), Ipopt's (solver:
  // its metric and evaluator are the model's and the planner's) and the starts (assign).
  smooth::SmoothEpisodeOptions episode;
  std::string patches;   // the patch file; "" for NAME.patches.json beside the mesh
  OutputOptions output;  // episodes, trace (every contact at each Ipopt iterate), out, force
};

// `trigrasp smooth`'s options, bound to *setup: the patches and Ipopt, then the planning
// commands' groups that apply.
OptionTable SmoothTable(SmoothSetup* setup);

// The mesh, its patches and the grasp model of one run, loaded once for any number of episodes.
class SmoothEpisodes {
 public:
  // Loads the patch file (setup.patches, or the one beside the mesh) and the mesh with its
  // patches, both scaled to metres from setup.mesh.units. Throws InputError "PATH: why" for a
  // bad file.
  SmoothEpisodes(const std::string& mesh_path, const SmoothSetup& setup);

  // The record of the episode with this seed on `threads` threads.
  nlohmann::json Run(std::uint64_t seed, int threads) const;

  // The files the episodes read: the mesh and the patch file.
  const std::string& patch_path() const { return patch_path_; }

 private:
  std::string mesh_path_;
  const SmoothSetup& setup_;
  smooth::SmoothEpisodeOptions options_;
  std::string patch_path_;
  smooth::PatchSet patches_;
  MeshInput input_;
  GraspModel model_;
  nlohmann::json settings_;
};

}  // namespace trigrasp::app
