// `trigrasp plan-jaw`: a parallel-jaw grasp (two soft contacts on the closing line, an opening
// range, box fingers with room).
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "cli/jaw_episode.h"
#include "cli/mesh_input.h"
#include "cli/plan_common.h"
#include "cli/plan_json.h"
#include "trigrasp/error.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/planner/jaw.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp = R"(usage: trigrasp plan-jaw MESH --max-width W [OPTIONS]

Plans a parallel-jaw grasp: two soft contacts (each resists a torsion about its normal, see
--torsion) on the line the jaw closes along. The triangle walker runs on the pair: K random
antipodal pairs (a uniform point, a closing direction uniform in its friction cone, the contacts
where that line meets the surface first and last) set the threshold, R restarts walk one contact
at a time. A pair is taken only when the jaw admits it: the opening |b - a| in [min-width,
max-width], the line from each open finger to its contact clear of the mesh, and for one of
--approaches directions about the axis the two finger boxes (thickness T along the axis outward
from the open jaw's faces at +-W/2, width A, depth D along the approach with the contact at the
middle, extended back along the approach past the object: the path in) meet no triangle (CGAL
AABB tree). The palm is not modelled. Lengths are in the mesh's units (metres for a mesh in
metres).

Writes the record of `trigrasp plan` (q under the soft model, force_closure, contacts, ...) plus
width, approach (the chosen direction, unit), approach_index and pose: the 4x4 gripper frame,
origin midway between the contacts, columns x (the closing axis, contact 1 to 2), y, z (the
approach), in mesh units. When no antipodal draw gives a pair the jaw admits, contacts is empty,
q, width, approach and pose are null, force_closure false, termination "no_admissible_grasp" and
the exit code 0.

)";

int RunPlanJaw(const std::vector<std::string>& argv) {
  PlanSetup setup = JawSetup();
  const FlagTable flags(PlanFlags(&setup, PlanCommand::kJaw));
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << flags.Help() << kPlanHelpFooter;
    return 0;
  }
  if (args.positionals().size() != 1) {
    throw InputError("expected one MESH argument (see trigrasp plan-jaw --help)");
  }
  if (!args.Has("--max-width")) throw InputError("--max-width: required");
  ValidatePlanSetup(setup, flags);
  std::string error;
  flags.Require(setup.jaw.IsValid(&error), error);
  return flags.Run([&] {
    const MeshInput input = LoadMeshInput(args.positionals()[0]);
    const JawEpisodes episodes(input, setup);
    std::string brief;
    auto episode = [&](std::uint64_t seed, int threads) {
      return episodes.Run(seed, threads, setup.episodes == 0 ? &brief : nullptr);
    };
    auto summary = [&](const nlohmann::json& record) {
      return brief + ", seed " + std::to_string(record.value("seed", 0ULL));
    };
    return RunPlanEpisodes(setup, "plan-jaw " + args.positionals()[0], {args.positionals()[0]},
                           episode, summary);
  });
}

}  // namespace

TRIGRASP_COMMAND(plan_jaw, "plan-jaw", kPlanning,
                 "plan a parallel-jaw grasp (two soft contacts, box fingers)", RunPlanJaw);

}  // namespace trigrasp::cli
