// `trigrasp plan` (Algorithms 1 and 2) and `trigrasp sample` (the random-sampling baseline).
#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "cli/mesh_episode.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "trigrasp/error.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kPlanHelp = R"(usage: trigrasp plan MESH [OPTIONS]

Plans an n-finger force-closure grasp on a triangle mesh with the triangle-walking global planner
(Algorithm 1: K random grasps set a threshold, then R restarts each pushed to a local optimum by
Algorithm 2, which moves one finger at a time across the triangles). Writes one JSON object: q,
force_closure, contacts [{face, bary, p, n, patch}], evaluations, triangles_visited, seconds,
seed and the settings; a one-line summary goes to stderr.

)";

constexpr const char* kSampleHelp = R"(usage: trigrasp sample MESH --evaluations N [OPTIONS]

The random-sampling baseline (paper Sec. V-A): draws N random grasps (uniform points of the
surface), evaluates each and keeps the best; anytime. Writes the same JSON as `plan`, with the
best-so-far curve. Its first K grasps are the planner's K-phase grasps for the same seed.

)";

int RunPlanOrSample(const std::vector<std::string>& argv, bool sample) {
  PlanSetup setup;
  const FlagTable flags(PlanFlags(&setup, sample ? PlanCommand::kSample : PlanCommand::kPlan));
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << (sample ? kSampleHelp : kPlanHelp) << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw InputError(std::string("expected one MESH argument (see trigrasp ") +
                     (sample ? "sample" : "plan") + " --help)");
  }
  if (sample && !args.Has("--evaluations")) throw InputError("--evaluations: required");
  ValidatePlanSetup(setup, flags);

  // The library checks what it is given where it is given it (SampleGrasps its evaluations);
  // its message names the field, which the table turns into the flag.
  return flags.Run([&] {
    const MeshInput input = LoadMeshInput(args.positionals()[0]);
    const MeshEpisodes episodes(input, setup, sample);
    // A single episode (no --episodes) runs on this thread; its result's BriefReport is the
    // summary line on stderr.
    std::string brief;
    auto episode = [&](std::uint64_t seed, int threads) {
      return episodes.Run(seed, threads, setup.episodes == 0 ? &brief : nullptr);
    };
    auto summary = [&](const nlohmann::json& record) {
      return brief + ", seed " + std::to_string(record.value("seed", 0ULL));
    };
    return RunPlanEpisodes(setup, episodes.planner() + " " + args.positionals()[0],
                           {args.positionals()[0]}, episode, summary);
  });
}

int RunPlan(const std::vector<std::string>& argv) { return RunPlanOrSample(argv, false); }
int RunSample(const std::vector<std::string>& argv) { return RunPlanOrSample(argv, true); }

}  // namespace

TRIGRASP_COMMAND(plan, "plan", kPlanning,
                 "plan a force-closure grasp with the triangle-walking planner", RunPlan);
TRIGRASP_COMMAND(sample, "sample", kBaselines,
                 "the random-sampling baseline (best of N random grasps)", RunSample);

}  // namespace trigrasp::cli
