// `trigrasp label` (the executable trigrasp-label, which links libhdf5): grasp labels for a whole
// data set, one HDF5 file per object, resumable and sharded (app/label.h).
#include <algorithm>
#include <atomic>
#include <cctype>
#include <csignal>
#include <iostream>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/label.h"
#include "cli/args.h"
#include "cli/command.h"
#include "cli/flags.h"
#include "cli/view_labels.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {
namespace {

constexpr const char* kHelp =
    R"(usage: trigrasp label INPUT --out DIR [--grasps N] [--planner P] [OPTIONS]
       trigrasp label --merge DIR

Labels a data set: for each object, what `trigrasp info` says and N grasps (default 200 with
--planner plan-jaw, 100 otherwise), written as one HDF5 file per object, DIR/objects/NAME.h5,
and one line per object in DIR/index.jsonl (object, status labelled or refused, grasps,
positives, negatives, force_closure, candidates, triangles, seconds, error).

The grasps are candidates from the planner's restarts (their starts and their ends) and from a
sampler (the jaw: closing lines in the friction cone and in the half space of the inward
normal, at random approaches; n fingers: uniform points), each scored with hard and soft Q,
force closure, min_mu, with --robust its robust scores, and for the jaw its pose and the whole
gripper's collision; then chosen so that no two are closer than --min-distance, positives (in
force closure, collision-free, with --robust a pfc of at least --min-pfc) by falling Q and
negatives (the rest) for --negatives of them when there are enough. The layout (numeric
datasets and UTF-8 attributes, no JSON; a missing value is NaN) is docs/formats.md's "Label
folders"; read it with h5py or trigrasp.load_labels.

INPUT is a folder (every .off, .obj, .stl and .ply below it, in the order of their paths) or a
manifest: one mesh per line, a path (relative to the manifest's folder) and optionally a scale
that multiplies its coordinates ('#' starts a comment). A mesh the loader refuses is recorded
with its reason (status "refused") and the run goes on.

Resumable: each object's file is written atomically (complete or absent); a rerun keeps the
objects finished with the same settings and mesh and labels the rest. SIGINT or SIGTERM stops
after discarding the object under way (exit 130).

Sharded: --shard K/N labels the K-th (1-based) of N parts of the object list, balanced by
estimated cost, longest first (each object, in order of falling cost, to the part with the least
so far; a cost is G (1 + R) (1 + log2(2 + T) / 8) + T / 100 for G grasps, R robust samples and T
triangles, and 0 for a file that cannot be read); without --shard, SLURM_ARRAY_TASK_ID (0-based)
and SLURM_ARRAY_TASK_COUNT choose it when set. Each shard writes DIR/shards/index-K-of-N.jsonl
and its description run-K-of-N.json; `trigrasp label --merge DIR` checks that the shards ran on
one list with one set of settings, that every object was labelled exactly once, and writes
DIR/index.jsonl. A run of one shard (the default) merges by itself.

The planner's options are those of its command (`trigrasp plan --help` etc.) that apply to a data
set; a planner refuses the options of the others.

)";

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

// label's --help: the flags of every planner, each that only some planners take saying which
// (or its section saying it, when they are the same for all its flags).
std::string LabelHelp() {
  std::vector<app::Option> merged;
  std::map<std::string, std::vector<std::string>> planners_of;  // flag -> the planners taking it
  for (const std::string& planner : app::LabelPlanners()) {
    app::LabelSetup setup;
    const app::OptionTable table = app::LabelTable(planner, &setup);
    for (const app::Option& o : table.options()) {
      if (!o.listed()) continue;  // accepted by the planner only to be refused
      std::vector<std::string>& planners = planners_of[o.flag];
      planners.push_back(planner);
      if (planners.size() == 1) merged.push_back(o);
    }
  }
  const std::vector<std::string> order = {
      app::kDataSetSection, app::kModelSection,  app::kPlannerSection, app::kPaperSection,
      app::kJawSection,     app::kRobustSection, app::kOutputSection};
  auto rank = [&](const app::Option& o) {
    return std::find(order.begin(), order.end(), o.section) - order.begin();
  };
  std::stable_sort(merged.begin(), merged.end(),
                   [&](const app::Option& a, const app::Option& b) { return rank(a) < rank(b); });
  auto with = [](const std::vector<std::string>& planners) {
    std::string text = "with --planner " + planners[0];
    for (std::size_t i = 1; i < planners.size(); ++i) text += " or " + planners[i];
    return text;
  };
  std::map<std::string, std::set<std::vector<std::string>>> section_planners;
  for (const app::Option& o : merged) section_planners[o.section].insert(planners_of[o.flag]);
  for (app::Option& o : merged) {
    const std::vector<std::string>& planners = planners_of[o.flag];
    if (planners.size() == app::LabelPlanners().size()) continue;
    if (section_planners[o.section].size() > 1) {
      o.help += " (" + with(planners) + ")";
    } else {
      o.section += std::string(o.section.find('\n') == std::string::npos ? "\n" : " ") +
                   static_cast<char>(std::toupper(with(planners)[0])) + with(planners).substr(1) +
                   ".";
    }
  }
  return HelpText(merged);
}

int RunLabel(const std::vector<std::string>& argv) {
  // The planner decides which planning options apply; it is read first.
  std::string planner = "plan";
  for (std::size_t i = 0; i < argv.size(); ++i) {
    if (argv[i] == "--planner" && i + 1 < argv.size()) planner = argv[i + 1];
    if (argv[i].rfind("--planner=", 0) == 0) planner = argv[i].substr(10);
  }
  app::LabelSetup setup;
  app::OptionTable options;
  try {
    options = app::LabelTable(planner, &setup);
  } catch (const OptionError& e) {
    throw InputError("--planner: " + std::string(e.what()));
  }
  const FlagTable flags(&options);
  const Args args = flags.Parse(argv);
  if (args.help()) {
    std::cout << kHelp << LabelHelp() << kPlanHelpFooter;
    return 0;
  }
  if (!setup.data.merge.empty()) {
    if (!args.positionals().empty()) throw InputError("--merge DIR takes no INPUT");
    return app::MergeShards(setup.data.merge);
  }
  if (args.positionals().size() != 1) {
    throw InputError("expected one INPUT, a folder or a manifest (see trigrasp label --help)");
  }
  flags.Validate(args);
  const int requested = options.Value("threads")
                            ? static_cast<int>(std::get<long long>(*options.Value("threads")))
                            : 0;
  const int threads = requested > 0
                          ? requested
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return flags.Run(
      [&] { return app::LabelDataSet(args.positionals()[0], setup, threads, g_stop); });
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  // `trigrasp view` of a labels file runs here, where libhdf5 is (cli/view_labels.h).
  if (argc >= 2 && std::string(argv[1]) == "--view") {
    return trigrasp::cli::RunCommandMain(trigrasp::cli::RunLabelView, argc, argv, 2);
  }
  return trigrasp::cli::RunCommandMain(trigrasp::cli::RunLabel, argc, argv);
}
