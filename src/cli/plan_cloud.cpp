// `trigrasp plan-cloud` (the executable trigrasp-plan-cloud, which `trigrasp plan-cloud` runs):
// Algorithm 1 on a point cloud with estimated normals, judged on the true surface when a mesh is
// known.
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/batch.h"
#include "app/cloud.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp = R"(usage: trigrasp plan-cloud (CLOUD | --from-mesh MESH) [OPTIONS]

Plans an n-finger grasp on a point cloud: Algorithm 1 unchanged, with contacts at cloud points
and, in place of Algorithm 2's six moves in a triangle, the cloud points nearest to six targets
60 degrees apart in the tangent plane at distance r = S * step_radius * D (D the cloud's
bounding-box diagonal), among the neighbours within r (PCL kd-tree). Normals are estimated with
PCL (a plane fit to k nearest neighbours or to a radius) and oriented outward by propagation
along a minimum spanning tree of the neighbour graph from the highest point (Hoppe et al. 1992).

CLOUD is a PCD or PLY file (x, y, z). --from-mesh samples the cloud from a mesh instead, one
cloud per episode (drawn from the episode's seed). When a mesh is known (--from-mesh, or --mesh
for a file cloud), each contact is also moved to the nearest mesh point with the mesh's normal
and Q is evaluated there: q_true, beside the planner's own q_belief; normal_error compares the
estimated normals with the mesh's.

Torques are taken about the mesh's centre of mass, scaled by --torque-scale, when a mesh is
known (so q_belief and q_true differ only by contacts and normals); without a mesh, or with
--cloud-torque, about the centroid of the points, rho the largest distance from it to a point.

Writes the JSON of `trigrasp plan` with contacts [{point, p, n, true}] and points_visited, plus
q_belief, q_true, force_closure_true and normal_error {mean_deg, max_deg, flipped_fraction}.

)";

int RunPlanCloud(const std::vector<std::string>& argv) {
  app::CloudSetup setup;
  app::OptionTable options = app::CloudTable(&setup);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  // Where the cloud comes from, as the command line names it.
  const bool from_mesh = args.Has("--from-mesh");
  if (from_mesh == (args.positionals().size() == 1) || args.positionals().size() > 1) {
    throw InputError(
        "expected one CLOUD argument or --from-mesh MESH (see trigrasp plan-cloud --help)");
  }
  if (from_mesh && args.Has("--mesh")) {
    throw InputError("--mesh: only for a CLOUD file; --from-mesh already gives the mesh");
  }
  if (!from_mesh) {
    for (const char* flag : {"--points", "--noise"}) {
      if (args.Has(flag)) throw InputError(std::string(flag) + ": only with --from-mesh");
    }
  }
  if (args.Has("--k") && args.Has("--radius")) {
    throw InputError("--k and --radius: give one neighbourhood, not both");
  }
  flags.Validate(args);
  return flags.Run([&] {
    const app::CloudEpisodes episodes(setup, from_mesh ? "" : args.positionals()[0]);
    auto episode = [&](std::uint64_t seed, int threads) { return episodes.Run(seed, threads); };
    return app::RunEpisodesOf(setup.output, setup.planner.seed, setup.planner.threads,
                              episodes.label(), episodes.inputs(), episode, app::CloudSummary);
  });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunPlanCloud, argc, argv);
}
