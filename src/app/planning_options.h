#pragma once

// The options of the planning commands, one group per concern (the grasp model, the planner, the
// paper's readings, the polish, the jaw, episodes and output), and each command's set-up composed
// of the groups it takes. The command line and Python build their tables here.

#include <cstdint>
#include <string>

#include "app/mesh_input.h"
#include "app/options.h"
#include "app/robust.h"
#include "trigrasp/grasp/grasp_model.h"
#include "trigrasp/planner/jaw.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp::app {

// The sections of the planning commands' --help and docstrings (Option::section), by concern.
// docs/cli.md uses the same.
inline constexpr const char* kModelSection = "The grasp model";
inline constexpr const char* kPlannerSection = "The planner";
inline constexpr const char* kPaperSection =
    "The paper's readings\n"
    "These switches exist to reproduce the paper's alternatives, which the fidelity study "
    "compares: each default is the planner's reading of the text, the other values its other "
    "readings and Algorithm 1 as printed. Planning needs none of them.";
inline constexpr const char* kJawSection = "The jaw";
inline constexpr const char* kOutputSection = "Episodes and output";

// --torsion's text, after what a command says of the contacts it applies to ("soft contacts: ").
inline constexpr const char* kTorsionHelp =
    "gamma, a length in metres or a multiple of rho such as 0.02rho, > 0 and at most 1e6 rho "
    "(default 0.05rho)";

// What a planning command's records add to the result, and where its episodes go.
struct OutputOptions {
  long episodes = 0;         // 0: one episode, one record; N: seeds S .. S+N-1, one record each
  bool min_mu = false;       // add "min_mu": the grasp's smallest friction for force closure
  bool curve = false;        // add "curve": the best-so-far Q after every evaluation
  bool curve_steps = false;  // add "curve_steps": that curve as the evaluations where it rose
  bool trace = false;        // add "paths": every location each finger held
  std::string out;           // the command line's file; "" for stdout
  bool force = false;        // with episodes and out: recompute every episode the file holds
};

// The random sampler's budget.
struct SampleOptions {
  long evaluations = 0;  // random grasps to draw, at least 1 (0: not given)

  // False, and says why in *error ("evaluations must be at least 1, got 0").
  bool IsValid(std::string* error) const;
};

// `trigrasp plan` and `trigrasp.plan`: Algorithm 1 on a mesh.
struct PlanSetup {
  MeshInputOptions mesh;
  GraspModelOptions model;
  PlannerOptions planner;
  RobustOptions robust;  // the record's "robust" scores of the grasp found
  OutputOptions output;
};

// `trigrasp sample`: the random-sampling baseline.
struct SampleSetup {
  MeshInputOptions mesh;
  GraspModelOptions model;
  PlannerOptions planner;  // fingers, seed, threads, evaluator, prune, max_span of it
  SampleOptions sample;
  OutputOptions output;
};

// `trigrasp plan-jaw`: a parallel jaw.
struct JawSetup {
  // Two soft contacts, and the joint polish of each restart's pair on, with linear steps only.
  // `trigrasp plan-jaw` and `trigrasp label --planner plan-jaw` start from it, so that a label is
  // the command's episode.
  JawSetup();

  MeshInputOptions mesh;
  GraspModelOptions model;
  PlannerOptions planner;
  JawOptions jaw;
  RobustOptions robust;
  OutputOptions output;
};

// The groups, each over the struct of its concern.
OptionGroup<GraspModelOptions> GraspModelGroup();  // mu .. torsion
// fingers, K, restarts, step, min_step, seed, threads, evaluator, prune, max_span.
OptionGroup<PlannerOptions> PlannerGroup();
// max_evaluations, time_limit: the bounds of an episode.
OptionGroup<PlannerOptions> BoundsGroup();
OptionGroup<PlannerOptions> PaperGroup();   // convergence, step_scope, restart_start, finger_order
OptionGroup<PlannerOptions> PolishGroup();  // polish, polish_effort
// A jaw's polish, on by default: polish (--no-polish turns it off).
OptionGroup<PlannerOptions> JawPolishGroup();
OptionGroup<SampleOptions> SampleGroup();  // evaluations
OptionGroup<JawOptions> JawGroup();

// --gripper-transform's value: 16 numbers (row by row, separated by spaces or commas) or a JSON
// file of a 4x4 (4 rows of 4 numbers, or 16 numbers). Throws InputError saying what it expected.
Eigen::Matrix4d ParseGripperTransform(const std::string& text);  // max_width .. approaches
// episodes, min_mu, curve, trace, out, force.
OptionGroup<OutputOptions> OutputGroup();

// The descriptors of the options that other tables take too: the evaluator and the threads.
Option EvaluatorOption();
Option ThreadsOption();

// The mesh's options of a command whose mesh is a path: on the command line only, since Python's
// commands take a Mesh, which trigrasp.load read with these options.
OptionGroup<MeshInputOptions> CommandMeshGroup();

// The options of each command, bound to *setup, in the order of their --help.
OptionTable PlanTable(PlanSetup* setup);
OptionTable SampleTable(SampleSetup* setup);
OptionTable JawTable(JawSetup* setup);

// The planner's options of one episode: the set-up's, with this seed and thread count, the
// model's metric and the curve when the record asks for it.
PlannerOptions EpisodeOptions(const PlannerOptions& planner, const GraspModelOptions& model,
                              const OutputOptions& output, std::uint64_t seed, int threads);

// What sample says of the walker's options, which it accepts only to refuse.
extern const char* const kNotSampleMessage;

}  // namespace trigrasp::app
