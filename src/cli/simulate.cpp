// `trigrasp simulate` (the executable trigrasp-simulate, which `trigrasp simulate` runs): every
// grasp of a result checked in physics (MuJoCo).
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/files.h"
#include "app/simulate.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kUsage = R"(usage: trigrasp simulate MESH RESULT [OPTIONS]

Checks every grasp of RESULT (a record of plan, plan-jaw, sample, smooth or plan-cloud, or a
JSON Lines file of them) in physics (MuJoCo). The object is a free body with the mass, centre
of mass and inertia of the closed MESH (in metres) at --density or --mass; its collision shape
is one thin convex prism per triangle (the triangle and a copy moved inward, 0.05 x the largest
radius deep, clamped to 1-5 mm and to under 0.45 x the wall below the face), of the faces a
fingertip can reach before a test is decided. Each contact is a fingertip sphere on a
world-fixed slide along -n, pressed by a spring preloaded --preload into the surface with --grip
newtons; its weight is compensated. Soft contacts (the record's settings) have MuJoCo's
torsional friction with the planner's gamma (condim 4), hard ones none (condim 3).

A record of plan-jaw (planned with the boxes, not --gripper-mesh) is held by the jaw instead
(--gripper): its two finger boxes and its palm (the record's settings' dimensions), placed at
the record's pose as plan-jaw's room check places them, the fingers open at its max_width. The
fingers slide along the closing axis, coupled (one closes as far as the other), each pressed
towards the object with --grip newtons, at most --closing-speed fast; the gripper is held still
but in the lift and the shake. After gravity, as for a gripper that came from above (gravity
along its approach): it lifts by --lift back along the approach in --lift-time, then shakes
--shake-cycles times by --shake-amplitude at --shake-frequency; held while the object stays
within the thresholds in the gripper.

The tests, one after the other: the settle without gravity (each fingertip's contact error:
distance and normal angle to the planned contact); gravity along +-x, +-y, +-z, each from the
settled state; and the wrench test: along --directions random unit directions of (force,
torque / largest radius) at the centre of mass and along Q's nearest facet, the largest
disturbance held (each probe ramped in over --ramp and held for --hold; a bisection in log scale
between --min-load and --max-load times the total grip). A grasp holds when the object moved
less than --move-threshold x the largest radius and turned less than --turn-threshold in the
settle, under every gravity direction (and the jaw's lift and shake), and q_sim (the least load held over all directions,
over the total grip) is at least --min-q-sim. Q of the contacts (the record's grasp model, the
exact evaluator) is beside q_sim and q_sim_facet (the load held along Q's facet): at unit grip
the grasp resists Q along that direction in the model.

Writes one JSON record per grasp (gripper, held, failed and why, contacts, gravity_held,
lift_held, shake_held, directions, loads, q_sim, q_sim_facet, penetration, seconds;
docs/formats.md): one object for a RESULT of
one record, else JSON Lines. Grasps run on --threads cores; the result does not depend on it.

)";

int RunSimulate(const std::vector<std::string>& argv) {
  app::SimulateSetup setup;
  app::OptionTable options = app::SimulateTable(&setup);
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kUsage << flags.Help();
    return 0;
  }
  if (args.positionals().size() != 2) {
    throw InputError("simulate: expected MESH and RESULT (see --help)");
  }
  flags.Validate(args);
  return flags.Run([&] {
    const app::SimulateOutput output =
        app::RunSimulate(args.positionals()[0], args.positionals()[1], setup);
    std::ostringstream text;
    if (output.single) {
      text << output.records.front().dump(2) << "\n";
    } else {
      for (const nlohmann::json& r : output.records) text << r.dump() << "\n";
    }
    app::WriteResult(setup.out, text.str());
    int held = 0;
    for (const nlohmann::json& r : output.records) held += r.value("held", false) ? 1 : 0;
    std::cerr << held << " of " << output.records.size() << " grasps held\n";
    return 0;
  });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunSimulate, argc, argv);
}
