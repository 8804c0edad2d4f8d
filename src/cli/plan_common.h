#pragma once

// What the planning commands (plan, sample, smooth, plan-cloud) share: their options, the flags
// that set them, the grasp model built from them, and how an episode or a batch of them is run.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/args.h"
#include "cli/flags.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/triangle_mesh.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::cli {

struct PlanSetup {
  PlannerOptions options;  // seed, threads, K, restarts, fingers, metric, ...
  double mu = 0.5;
  int cone_edges = 8;
  std::string torque_scale = "max_radius";    // max_radius | mean_radius | unit | a number
  std::optional<double> torque_scale_number;  // set when torque_scale is a number
  TorqueOrigin torque_origin = TorqueOrigin::kCentreOfMass;
  ContactType contact = ContactType::kHard;
  // --torsion as given: a length in mesh units, or a multiple of rho ("0.05rho"); "" when not
  // given (a soft contact then takes kDefaultTorsion).
  std::string torsion;
  bool min_mu = false;   // --min-mu: the record gets the grasp's smallest friction for closure
  JawOptions jaw;        // plan-jaw only: the opening range and the fingers
  long evaluations = 0;  // sample only: random grasps to draw
  long episodes = 0;     // 0: one episode, one JSON object; N: a JSON Lines batch
  bool trace = false;    // paths of every finger
  std::string out;       // --out; "" for stdout
  bool force = false;    // --force: recompute the episodes --out holds
};

// A soft contact's torsion when --torsion is not given: 5% of rho (a pad of a tenth of the
// object's radius with torsional friction 0.5).
inline constexpr const char* kDefaultTorsion = "0.05rho";

// The torsion gamma in mesh units, for torque scale rho, of --torsion's text (kDefaultTorsion
// when empty): a length, or a multiple of rho. Throws InputError "--torsion: ..." for a text that
// is neither.
double TorsionOf(const std::string& torsion, double rho);

// Which command the planning flags are for: sample adds --evaluations and lists none of the
// walker's own flags (it accepts them, as its K phase is the planner's); smooth has no --curve;
// plan-jaw has two soft contacts (no --fingers, --contact), the jaw's flags and no --polish.
enum class PlanCommand { kPlan, kSample, kSmooth, kCloud, kJaw };

// The sections of the planning commands' --help (Flag::section), by concern. docs/cli.md and
// the Python module's docstrings use the same.
inline constexpr const char* kModelSection = "The grasp model";
inline constexpr const char* kPlannerSection = "The planner";
inline constexpr const char* kPaperSection =
    "The paper's readings\n"
    "These switches exist to reproduce the paper's alternatives, which the fidelity study "
    "compares: each default is the planner's reading of the text, the other values its other "
    "readings and Algorithm 1 as printed. Planning needs none of them.";
inline constexpr const char* kJawSection = "The jaw";
inline constexpr const char* kOutputSection = "Episodes and output";

// The flags of every planning command, each setting its field of *setup, in the sections above
// (in this order).
std::vector<Flag> PlanFlags(PlanSetup* setup, PlanCommand command);

// The end of every planning command's --help.
extern const char* const kPlanHelpFooter;

// plan-jaw's setup before its flags: two soft contacts, and the joint polish of each restart's
// pair on, with linear steps only. `trigrasp plan-jaw` and `trigrasp label --planner plan-jaw`
// start from it, so that a label is the command's episode.
PlanSetup JawSetup();

// Checks *setup as the library will (PlannerOptions::IsValid, GraspModel::IsValid with the
// torque scale when it is a number, and for sample the evaluations), so that bad options are
// reported before a mesh is read; a library message gets its flag from `flags`.
void ValidatePlanSetup(const PlanSetup& setup, const FlagTable& flags);

// mu and m from the setup; torques about the mesh's centre of mass, scaled as the setup says.
GraspModel MakeGraspModel(const TriangleMesh& mesh, const PlanSetup& setup);
// The same for a set of points (a cloud): centroid and the chosen radius of the points.
GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const PlanSetup& setup);

// One episode's record, for the seed and the planner threads given.
using EpisodeFn = std::function<nlohmann::json(std::uint64_t seed, int threads)>;

// Runs one episode (seed --seed on --threads threads) and writes its record to --out or stdout,
// with summary(record) on stderr when a summary is given; or, with --episodes N, the batch of
// seeds S .. S+N-1 as JSON Lines (RunEpisodes: one thread per episode, resumable with --out).
// `label` names the batch in its progress line. Returns the exit code.
int RunPlanEpisodes(const PlanSetup& setup, const std::string& label,
                    const std::vector<std::string>& inputs, const EpisodeFn& episode,
                    const std::function<std::string(const nlohmann::json&)>& summary = nullptr);

}  // namespace trigrasp::cli
