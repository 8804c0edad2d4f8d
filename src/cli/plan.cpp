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
#include "cli/episodes.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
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
  std::set<std::string> value_flags = PlanValueFlags();
  if (sample) value_flags.insert("--evaluations");
  const Args args(argv, value_flags, PlanSwitches());
  if (args.help()) {
    std::cout << (sample ? kSampleHelp : kPlanHelp) << PlanOptionsHelp(sample);
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw InputError(std::string("expected one MESH argument (see trigrasp ") +
                     (sample ? "sample" : "plan") + " --help)");
  }
  const long evaluations = sample ? args.Long("--evaluations", 0) : 0;
  if (sample && !args.Has("--evaluations")) throw InputError("--evaluations: required");
  if (sample && evaluations < 1) {
    throw InputError("--evaluations: must be at least 1, got " + std::to_string(evaluations));
  }

  const PlanSetup setup = ParsePlanSetup(args);
  const MeshInput input = LoadMeshInput(args.positionals()[0]);
  const MeshSurface surface(input.mesh);
  const GraspModel model = MakeGraspModel(input.mesh, setup);
  const MeshGeometry geometry(input.mesh);

  // One episode's record; *brief gets the result's one-line report when asked for.
  auto run = [&](std::uint64_t seed, const PlannerOptions& options, std::string* brief) {
    PlannerOptions o = options;
    o.seed = seed;
    if (sample) {
      const SampleResult r = SampleGrasps(surface, model, o, evaluations);
      if (brief != nullptr) *brief = r.BriefReport();
      return SampleResultJson(r, input, setup, o, evaluations);
    }
    const PlanResult r = PlanGrasp(surface, model, o);
    if (brief != nullptr) *brief = r.BriefReport();
    return PlanResultJson(r, input, geometry, setup, o, "plan", 0);
  };

  if (setup.episodes > 0) {
    PlannerOptions per_episode = setup.options;
    per_episode.threads = 1;  // the batch spreads episodes over the threads instead
    EpisodeBatch batch;
    batch.out_path = args.String("--out", "");
    batch.episodes = setup.episodes;
    batch.first_seed = setup.options.seed;
    batch.threads = setup.options.threads;
    batch.label = std::string(sample ? "sample " : "plan ") + args.positionals()[0];
    return RunEpisodes(batch, [&](std::uint64_t seed) { return run(seed, per_episode, nullptr); });
  }
  std::string brief;
  const nlohmann::json record = run(setup.options.seed, setup.options, &brief);
  WriteOutput(args.String("--out", ""), record.dump(2) + "\n");
  std::cerr << brief << ", seed " << setup.options.seed << "\n";
  return 0;
}

int RunPlan(const std::vector<std::string>& argv) { return RunPlanOrSample(argv, false); }
int RunSample(const std::vector<std::string>& argv) { return RunPlanOrSample(argv, true); }

}  // namespace

TRIGRASP_COMMAND(plan, "plan", "plan a force-closure grasp with the triangle-walking planner",
                 RunPlan);
TRIGRASP_COMMAND(sample, "sample", "the random-sampling baseline (best of N random grasps)",
                 RunSample);

}  // namespace trigrasp::cli
