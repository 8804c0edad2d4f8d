// The planning commands' tables: each composed of the groups its command takes
// (planning_options.h), and the output group they share.
#include <utility>

#include "app/planning_options.h"
#include "trigrasp/error.h"

namespace trigrasp::app {
namespace {

long long Integer(const OptionValue& v) { return std::get<long long>(v); }
bool Flag(const OptionValue& v) { return std::get<bool>(v); }
const std::string& Text(const OptionValue& v) { return std::get<std::string>(v); }

}  // namespace

OptionGroup<OutputOptions> OutputGroup() {
  using T = OutputOptions;
  OptionGroup<T> g;
  const std::string s = kOutputSection;
  Option episodes = MakeOption(
      "episodes", "--episodes", OptionType::kCount, "N",
      "run N episodes, at least 1, with seeds S..S+N-1 as JSON Lines, in parallel; with --out, "
      "finished episodes of the same run (planner, settings, inputs, build) are kept and reused",
      s);
  episodes.doc =
      "None (default): one episode; N: seeds seed .. seed+N-1 in parallel, one thread each, a "
      "list of N results (Ctrl-C raises KeyboardInterrupt once the episodes under way are done)";
  episodes.none_default = true;
  g.options.push_back({episodes, [](const OptionValue& v, T* o) {
                         o->episodes = Integer(v);
                         if (o->episodes < 1) {
                           throw InputError("must be at least 1, got '" +
                                            std::to_string(o->episodes) + "'");
                         }
                       }});
  auto flag = [&](const char* name, const char* flag_name, const char* help, const char* doc,
                  bool T::*field) {
    Option o = MakeOption(name, flag_name, OptionType::kSwitch, "", help, s);
    o.doc = doc;
    g.options.push_back({o, [field](const OptionValue& v, T* t) { t->*field = Flag(v); },
                         [field](const T& t) { return OptionValue(t.*field); }});
  };
  flag("min_mu", "--min-mu",
       "add \"min_mu\": the smallest mu at which the grasp found is in force closure (to 1e-4; "
       "null when no mu up to 10 is)",
       "add the smallest mu at which the grasp found is in force closure, to 1e-4 (the result's "
       "min_mu; inf when no mu up to 10 is)",
       &T::min_mu);
  flag("curve", "--curve", "add \"curve\": the best-so-far Q after every evaluation",
       "record the best-so-far Q after every evaluation (the result's curve)", &T::curve);
  flag("curve_steps", "--curve-steps",
       "add \"curve_steps\": the curve of --curve as its length and the [evaluation, q] pairs "
       "at which the best-so-far Q changed (a few hundred numbers instead of one per evaluation)",
       "add the curve's steps to the record (to_dict()[\"curve_steps\"]): its length and the "
       "[evaluation, q] pairs at which the best-so-far Q changed",
       &T::curve_steps);
  flag("trace", "--trace", "add \"paths\": every location each finger held",
       "record every location each finger held (to_dict()[\"paths\"])", &T::trace);
  Option out = MakeOption("out", "--out", OptionType::kText, "FILE",
                          "write to FILE (atomically, through links; never over a file that is not "
                          "a trigrasp result) instead of stdout",
                          s);
  out.face = Face::kCommandLine;
  g.options.push_back({out, [](const OptionValue& v, T* o) { o->out = Text(v); }});
  Option force = MakeOption("force", "--force", OptionType::kSwitch, "",
                            "with --episodes and --out: recompute every episode, even those FILE "
                            "holds (without it, FILE's episodes of another run are refused)",
                            s);
  force.face = Face::kCommandLine;
  g.options.push_back({force, [](const OptionValue& v, T* o) { o->force = Flag(v); }});
  return g;
}

PlannerOptions EpisodeOptions(const PlannerOptions& planner, const GraspModelOptions& model,
                              const OutputOptions& output, std::uint64_t seed, int threads) {
  PlannerOptions o = planner;
  o.metric = model.metric;
  o.record_curve = output.curve || output.curve_steps;
  o.seed = seed;
  o.threads = threads;
  return o;
}

OptionGroup<MeshInputOptions> CommandMeshGroup() {
  OptionGroup<MeshInputOptions> g = MeshInputGroup();
  for (OptionSpec<MeshInputOptions>& spec : g.options) spec.option.face = Face::kCommandLine;
  return g;
}

OptionTable PlanTable(PlanSetup* setup) {
  OptionTable table;
  table.Add(CommandMeshGroup(), &setup->mesh);
  table.Add(GraspModelGroup(), &setup->model);
  table.Add(PlannerGroup(), &setup->planner);
  table.Add(BoundsGroup(), &setup->planner);
  table.Add(PolishGroup(), &setup->planner);
  table.Add(PaperGroup(), &setup->planner);
  table.Add(RobustGroup(), &setup->robust);
  table.Add(OutputGroup(), &setup->output);
  return table;
}

OptionTable SampleTable(SampleSetup* setup) {
  OptionTable table;
  table.Add(CommandMeshGroup(), &setup->mesh);
  table.Add(GraspModelGroup(), &setup->model);
  table.Add(SampleGroup(), &setup->sample);
  table.Add(PlannerGroup(), &setup->planner);
  table.Add(PaperGroup(), &setup->planner);
  table.Add(OutputGroup(), &setup->output);
  // The walker's own options (and trace, its paths): sample draws random grasps and walks nowhere.
  table.Refuse({"K", "restarts", "step", "min_step", "convergence", "step_scope", "restart_start",
                "finger_order", "trace"},
               kNotSampleMessage);
  return table;
}

OptionTable JawTable(JawSetup* setup) {
  OptionTable table;
  table.Add(CommandMeshGroup(), &setup->mesh);
  OptionGroup<GraspModelOptions> model = GraspModelGroup().Without({"contact"});  // two soft
  model["torsion"].option.help = kTorsionHelp;
  table.Add(std::move(model), &setup->model);
  // A jaw has two fingers, its boxes.
  table.Add(PlannerGroup().Without({"fingers", "max_span", "fingertip_radius"}), &setup->planner);
  table.Add(BoundsGroup(), &setup->planner);
  table.Add(JawPolishGroup(), &setup->planner);
  table.Add(PaperGroup(), &setup->planner);
  table.Add(JawGroup(), &setup->jaw);
  table.Add(RobustGroup(), &setup->robust);
  table.Add(OutputGroup(), &setup->output);
  return table;
}

}  // namespace trigrasp::app
