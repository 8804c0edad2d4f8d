// `trigrasp plan` (Algorithms 1 and 2) and `trigrasp sample` (the random-sampling baseline).
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/batch.h"
#include "app/mesh_episodes.h"
#include "app/mesh_input.h"
#include "app/planning_options.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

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

// A planning command on one mesh: its flags from `table` (bound to *setup), then the episodes of
// Episodes (PlanEpisodes, SampleEpisodes, JawEpisodes) on the mesh, one or a batch.
template <typename Episodes, typename Setup>
int RunOnMesh(const std::vector<std::string>& argv, const char* command, const char* help,
              Setup* setup, app::OptionTable table) {
  const FlagTable flags(&table);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << help << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw InputError(std::string("expected one MESH argument (see trigrasp ") + command +
                     " --help)");
  }
  flags.Validate(args);
  // The library checks what depends on the mesh where it is given it (a torque scale out of range
  // for this mesh); its error names the option, which the table spells as the flag.
  return flags.Run([&] {
    const std::string& path = args.positionals()[0];
    const app::MeshInput input = app::LoadMeshInput(path, "", setup->mesh);
    const Episodes episodes(input, *setup);
    if (!episodes.warning().empty())
      std::cerr << "trigrasp: warning: " << episodes.warning() << "\n";
    // A single episode (no --episodes) runs on this thread; its result's BriefReport is the
    // summary line on stderr.
    std::string brief;
    auto episode = [&](std::uint64_t seed, int threads) {
      app::Episode e = episodes.Run(seed, threads);
      if (setup->output.episodes == 0) brief = e.brief;
      return e.record;
    };
    auto summary = [&](const nlohmann::json& record) {
      return brief + ", seed " + std::to_string(record.value("seed", 0ULL));
    };
    return app::RunEpisodesOf(setup->output, setup->planner.seed, setup->planner.threads,
                              std::string(command) + " " + path, {path}, episode, summary);
  });
}

int RunPlan(const std::vector<std::string>& argv) {
  app::PlanSetup setup;
  return RunOnMesh<app::PlanEpisodes>(argv, "plan", kPlanHelp, &setup, app::PlanTable(&setup));
}

int RunSample(const std::vector<std::string>& argv) {
  app::SampleSetup setup;
  return RunOnMesh<app::SampleEpisodes>(argv, "sample", kSampleHelp, &setup,
                                        app::SampleTable(&setup));
}

constexpr const char* kJawHelp = R"(usage: trigrasp plan-jaw MESH --max-width W [OPTIONS]

Plans a parallel-jaw grasp: two soft contacts (each resists a torsion about its normal, see
--torsion) on the line the jaw closes along. The triangle walker runs on the pair: K random
antipodal pairs (a uniform point, a closing direction uniform in its friction cone, the contacts
where that line meets the surface first and last) set the threshold, R restarts walk one contact
at a time. A pair is taken only when the jaw admits it: the opening |b - a| in [min-width,
max-width], the line from each open finger to its contact clear of the mesh, and for one of
--approaches directions about the axis the two finger boxes (thickness T along the axis outward
from the open jaw's faces at +-W/2, width A, depth D along the approach with the contact at the
middle) and the palm box behind them (--palm-length L along the axis, at least the fingers'
span, --palm-width B, --palm-depth H along the approach, from D/2 behind the contacts; B = 0 for
none), each extended back along the approach past the object (the path in), meet no triangle
(CGAL AABB tree). With --gripper-mesh FILE a closed mesh of the whole gripper, mapped into the
grasp frame by --gripper-transform, is checked instead of the boxes, swept along its path in the
same way; the finger boxes still place the contacts. Lengths are in metres (the mesh is scaled to
metres by --units).

Writes the record of `trigrasp plan` (q under the soft model, force_closure, contacts, ...) plus
width, approach (the chosen direction, unit), approach_index and pose: the 4x4 gripper frame,
origin midway between the contacts, columns x (the closing axis, contact 1 to 2), y, z (the
approach), in metres. When no antipodal draw gives a pair the jaw admits, contacts is empty,
q, width, approach and pose are null, force_closure false, termination "no_admissible_grasp" and
the exit code 0.

)";

int RunPlanJaw(const std::vector<std::string>& argv) {
  app::JawSetup setup;
  return RunOnMesh<app::JawEpisodes>(argv, "plan-jaw", kJawHelp, &setup, app::JawTable(&setup));
}

}  // namespace

TRIGRASP_COMMAND(plan, "plan", kPlanning,
                 "plan a force-closure grasp with the triangle-walking planner", RunPlan);
TRIGRASP_COMMAND(sample, "sample", kBaselines,
                 "the random-sampling baseline (best of N random grasps)", RunSample);
TRIGRASP_COMMAND(plan_jaw, "plan-jaw", kPlanning,
                 "plan a parallel-jaw grasp (two soft contacts; finger boxes and a palm)",
                 RunPlanJaw);

}  // namespace trigrasp::cli
