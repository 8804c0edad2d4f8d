#include "cli/plan_common.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <utility>

#include "cli/episodes.h"
#include "trigrasp/error.h"
#include "trigrasp/format_number.h"

namespace trigrasp::cli {
namespace {

// The torque scale's names; anything else must be a number.
bool IsTorqueScaleName(const std::string& spec) {
  return spec == "max_radius" || spec == "mean_radius" || spec == "unit";
}

// rho, within kTorqueScaleRange of the object's largest radius either way: beyond it the torques
// are rounding next to the forces (or the forces next to the torques), and Q says nothing.
constexpr double kTorqueScaleRange = 1e6;

double TorqueScale(const Eigen::MatrixX3d& points, const Eigen::Vector3d& c, double max_radius,
                   const PlanSetup& setup) {
  double rho = max_radius;
  if (setup.torque_scale_number) {
    rho = *setup.torque_scale_number;
  } else if (setup.torque_scale == "unit") {
    rho = 1.0;
  } else if (setup.torque_scale == "mean_radius" && points.rows() > 0) {
    rho = (points.rowwise() - c.transpose()).rowwise().norm().mean();
  }
  if (!(rho >= max_radius / kTorqueScaleRange && rho <= max_radius * kTorqueScaleRange)) {
    throw InputError("--torque-scale: rho = " + FormatFull(rho) +
                     " must be within 1e-6 to 1e6 times the object's largest radius " +
                     FormatFull(max_radius));
  }
  return rho;
}

// --finger-order: "random" (empty), or the fingers 1..n in a fixed order, as 0-based indices.
// The order's size is checked against --fingers by the library (PlannerOptions::finger_order).
std::vector<int> ParseFingerOrder(const Args& a, const std::string& flag) {
  const std::string text = a.String(flag, "");
  std::vector<int> order;
  if (text == "random") return order;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long finger = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || finger < 1 || finger > 1000000) {
      throw InputError(flag + ": expected random or fingers like 4 or 4,1,2,3, got '" + text + "'");
    }
    order.push_back(static_cast<int>(finger) - 1);
  }
  if (order.empty()) {
    throw InputError(flag + ": expected random or fingers like 4 or 4,1,2,3, got '" + text + "'");
  }
  return order;
}

}  // namespace

double TorsionOf(const std::string& torsion, double rho) {
  const std::string text = torsion.empty() ? kDefaultTorsion : torsion;
  const bool relative = text.size() > 3 && text.compare(text.size() - 3, 3, "rho") == 0;
  const std::string number = relative ? text.substr(0, text.size() - 3) : text;
  char* end = nullptr;
  const double x = std::strtod(number.c_str(), &end);
  if (number.empty() || *end != '\0' || !std::isfinite(x)) {
    throw InputError("--torsion: expected a length or a multiple of rho like 0.05rho, got '" +
                     text + "'");
  }
  return relative ? x * rho : x;
}

const char* const kPlanHelpFooter =
    "\nLengths are in mesh units: the units of the mesh file's coordinates.\n"
    "Bad input: one line 'trigrasp: error: ...' on stderr, exit code 2. A mesh on which\n"
    "no force-closure grasp was found is not an error: force_closure is false, exit 0.\n";

std::vector<Flag> PlanFlags(PlanSetup* setup, PlanCommand command) {
  PlanSetup& s = *setup;
  PlannerOptions& o = setup->options;
  const bool sample = command == PlanCommand::kSample;
  const bool jaw = command == PlanCommand::kJaw;
  const bool smooth = command == PlanCommand::kSmooth;
  // The walker's own flags (and --trace, its paths): not listed by sample, and refused there (it
  // draws random grasps and walks nowhere), since a run that silently ignored them would not be
  // the run asked for.
  auto walker = [&](const char* help) { return sample ? std::string() : std::string(help); };

  std::vector<Flag> model = {
      {"--mu",
       "X",
       {"mu"},
       "friction coefficient in [0, 100] (default 0.5)",
       [&s](const Args& a, const std::string& f) { s.mu = a.Double(f, s.mu); }},
      {"--cone-edges",
       "M",
       {"cone_edges"},
       "edges of each polyhedral friction cone, 3 to 256 (default 8)",
       [&s](const Args& a, const std::string& f) { s.cone_edges = a.Int(f, s.cone_edges); }},
      {"--metric",
       "l1|linf",
       {"metric"},
       "Q on all cone edges (l1, the paper's, default) or on the Minkowski sum of the cones "
       "(linf)",
       [&o](const Args& a, const std::string& f) { o.metric = ParseMetric(a.String(f, "")); }},
      {"--torque-scale",
       "S",
       {"torque_scale"},
       "rho of the torques (p - c) x f / rho: max_radius (default) or mean_radius, the largest or "
       "mean vertex distance from the centre of mass; unit (1); or a number in mesh units; within "
       "1e-6 to 1e6 times max_radius",
       [&s](const Args& a, const std::string& f) {
         s.torque_scale = a.String(f, s.torque_scale);
         s.torque_scale_number.reset();
         if (IsTorqueScaleName(s.torque_scale)) return;
         // Whether the number is usable (positive, finite) is the grasp model's to say.
         const char* text = s.torque_scale.c_str();
         char* end = nullptr;
         const double x = std::strtod(text, &end);
         if (s.torque_scale.empty() || *end != '\0') {
           throw InputError(f + ": expected max_radius, mean_radius, unit or a number, got '" +
                            s.torque_scale + "'");
         }
         s.torque_scale_number = x;
       }},
      {"--torque-origin",
       "C",
       {"torque_origin"},
       "c: com (default, the centre of mass), mesh-origin (the file's origin), bbox-min (the "
       "bounding box's lowest corner) or bbox-centre",
       [&s](const Args& a, const std::string& f) {
         s.torque_origin = ParseTorqueOrigin(a.String(f, ""));
       }},
  };
  // plan-jaw's contacts are soft; smooth's are hard.
  if (!smooth && !jaw) {
    model.push_back({"--contact",
                     "hard|soft",
                     {"contact"},
                     "hard (default): point contacts with friction, the paper's; soft: each "
                     "contact also resists a torsion about its normal of up to gamma times its "
                     "normal force (--torsion)",
                     [&s](const Args& a, const std::string& f) {
                       s.contact = ParseContactType(a.String(f, ""));
                     }});
  }
  if (!smooth) {
    model.push_back({"--torsion",
                     "G",
                     {"torsion"},
                     std::string(jaw ? "" : "soft contacts: ") +
                         "gamma, a length in mesh units or a multiple of rho such as 0.02rho, > 0 "
                         "and at most 1e6 rho (default 0.05rho)",
                     [&s](const Args& a, const std::string& f) {
                       s.torsion = a.String(f, "");
                       TorsionOf(s.torsion, 1.0);  // the syntax now, the range once rho is known
                     }});
  }

  std::vector<Flag> planner;
  if (sample) {
    planner.push_back(
        {"--evaluations",
         "N",
         {"evaluations"},
         "random grasps to draw, at least 1 (required)",
         [&s](const Args& a, const std::string& f) { s.evaluations = a.Long(f, 0); }});
  }
  if (!jaw) {  // a jaw has two
    planner.push_back(
        {"--fingers",
         "N",
         {"fingers"},
         "contacts n, at least 2 (default 4)",
         [&o](const Args& a, const std::string& f) { o.fingers = a.Int(f, o.fingers); }});
  }
  for (Flag& f : std::vector<Flag>{
           {"--K",
            "N",
            {"K"},
            walker("random grasps that set the threshold Thr, at least 1 (default 100)"),
            [&o](const Args&a, const std::string&f) { o.K = a.Int(f, o.K); }},
           {"--restarts",
            "R",
            {"restarts"},
            walker("restarts R, at least 1 (default 10)"),
            [&o](const Args&a, const std::string&f) { o.restarts = a.Int(f, o.restarts); }},
           // One flag for both: a restart starts at S and S never grows past it.
           {"--step",
            "S",
            {"initial_step", "max_step"},
            walker("initial (and largest) step S in (0, 1], in barycentric coordinates "
                   "(default 0.5)"),
            [&o](const Args&a, const std::string&f) {
              o.initial_step = o.max_step = a.Double(f, o.initial_step);
            }},
           {"--min-step",
            "S",
            {"min_step"},
            walker("the step below which a restart ends, in [0, S] (default 0.01)"),
            [&o](const Args&a, const std::string&f) { o.min_step = a.Double(f, o.min_step); }},
           {"--seed",
            "S",
            {"seed"},
            "seed of the episode, a non-negative integer (default 1)",
            [&o](const Args&a, const std::string&f) { o.seed = a.Seed(f, o.seed); }},
           {"--threads",
            "T",
            {"threads"},
            "threads, 0 for all cores (default); the result does not depend on it",
            [&o](const Args&a, const std::string&f) { o.threads = a.Int(f, o.threads); }},
           {"--evaluator",
            "fast|qhull",
            {"evaluator"},
            "how Q is computed: fast (exact, default) or qhull (the reference)",
            [&o](const Args&a, const std::string&f) {
              o.evaluator = ParseEvaluator(a.String(f, ""));
            }},
           {"--no-prune",
            "",
            {"prune"},
            "evaluate every candidate fully (the same result, slower)",
            [&o](const Args&, const std::string&) { o.prune = false; }},
       }) {
    planner.push_back(std::move(f));
  }
  if (command == PlanCommand::kPlan || sample) {
    planner.push_back(
        {"--max-span",
         "D",
         {"max_span"},
         "a hand's reach: every pair of contacts at most D apart, > 0, in mesh units "
         "(default: no bound)",
         [&o](const Args& a, const std::string& f) { o.max_span = a.Double(f, o.max_span); }});
  }
  if (command == PlanCommand::kPlan) {
    planner.push_back(
        {"--polish",
         "",
         {"polish"},
         "after the walks, move all contacts together to a local optimum of Q (--polish-effort "
         "fast); off by default: the paper's walk alone",
         [&o](const Args&, const std::string&) { UsePolish(PolishEffort::kFast, &o); }});
    // After --polish in the table: `--polish --polish-effort thorough` is thorough.
    planner.push_back(
        {"--polish-effort",
         "fast|thorough",
         {"polish_options: hops", "polish_best", "polish_screen"},
         "the polish (implied): fast (default) screens every restart's polish for 7 steps and "
         "polishes the best 3 on, with one hop; thorough polishes every restart, with up to 3 "
         "hops (about twice the time, a higher Q)",
         [&o](const Args& a, const std::string& f) {
           const std::string v = a.String(f, "");
           if (v != "fast" && v != "thorough") {
             throw InputError(f + ": expected fast or thorough, got '" + v + "'");
           }
           UsePolish(v == "thorough" ? PolishEffort::kThorough : PolishEffort::kFast, &o);
         }});
  }
  if (jaw) {
    planner.push_back({"--no-polish",
                       "",
                       {"polish"},
                       "the walk alone, without the joint polish of each restart's pair (on by "
                       "default: the walk moves one contact at a time)",
                       [&o](const Args&, const std::string&) { o.polish = false; }});
  }

  std::vector<Flag> paper = {
      {"--convergence",
       "C",
       {"convergence"},
       walker("rounds (default): until a whole round over the fingers improves nothing; literal: "
              "Algorithm 1 as printed (the first finger that fails to improve ends the restart "
              "with its round)"),
       [&o](const Args& a, const std::string& f) {
         const std::string c = a.String(f, "");
         if (c == "rounds") {
           o.paper.convergence = Convergence::kRounds;
         } else if (c == "literal") {
           o.paper.convergence = Convergence::kLiteral;
         } else {
           throw InputError(f + ": expected rounds or literal, got '" + c + "'");
         }
       }},
      {"--step-scope",
       "SCOPE",
       {"step_scope"},
       walker("restart (default): S and Best start afresh in every restart; episode: set once "
              "before the restarts, as Algorithm 1 prints"),
       [&o](const Args& a, const std::string& f) {
         const std::string v = a.String(f, "");
         if (v != "restart" && v != "episode") {
           throw InputError(f + ": expected restart or episode, got '" + v + "'");
         }
         o.paper.step_scope = v == "episode" ? StepScope::kEpisode : StepScope::kRestart;
       }},
      {"--restart-start",
       "HOW",
       {"restart_start"},
       walker("fresh (default): each restart draws its own start; continue: walk on from the "
              "previous restart's optimum (line 12 as printed)"),
       [&o](const Args& a, const std::string& f) {
         const std::string v = a.String(f, "");
         if (v != "fresh" && v != "continue") {
           throw InputError(f + ": expected fresh or continue, got '" + v + "'");
         }
         o.paper.restart_start = v == "continue" ? RestartStart::kContinue : RestartStart::kFresh;
       }},
      {"--finger-order",
       "O",
       {"finger_order"},
       walker("random (default): a random permutation of the fingers per round; or these fingers "
              "first, the others after them in a random order: 4 (finger 4 first, as the text "
              "says), 4,1,2,3 (a fixed order)"),
       [&o](const Args& a, const std::string& f) {
         o.paper.finger_order = ParseFingerOrder(a, f);
       }},
  };

  std::vector<Flag> jaw_flags;
  if (jaw) {
    JawOptions& j = s.jaw;
    auto length = [](double* field) {
      return [field](const Args& a, const std::string& f) { *field = a.Double(f, *field); };
    };
    jaw_flags = {
        {"--max-width",
         "W",
         {"max_width"},
         "the jaw's largest opening, > 0, in mesh units (required)",
         length(&j.max_width)},
        {"--min-width",
         "w",
         {"min_width"},
         "the smallest opening it holds, in [0, W] (default 0)",
         length(&j.min_width)},
        {"--finger-depth",
         "D",
         {"finger_depth"},
         "each finger box's depth along the approach, > 0 (default 0.04)",
         length(&j.finger_depth)},
        {"--finger-width",
         "A",
         {"finger_width"},
         "its width across the axis and the approach, > 0 (default 0.02)",
         length(&j.finger_width)},
        {"--finger-thickness",
         "T",
         {"finger_thickness"},
         "its thickness along the closing axis, > 0 (default 0.01)",
         length(&j.finger_thickness)},
        {"--approaches",
         "N",
         {"approaches"},
         "approach directions tried about the axis, 1 to 360 (default 8)",
         [&j](const Args& a, const std::string& f) { j.approaches = a.Int(f, j.approaches); }},
    };
  }

  std::vector<Flag> output = {
      {"--episodes",
       "N",
       {},
       "run N episodes, at least 1, with seeds S..S+N-1 as JSON Lines, in parallel; with --out, "
       "finished episodes of the same run (planner, settings, inputs, build) are kept and reused",
       [&s](const Args& a, const std::string& f) {
         s.episodes = a.Long(f, 0);
         if (s.episodes < 1) {
           throw InputError(f + ": must be at least 1, got '" + *a.Value(f) + "'");
         }
       }},
  };
  if (command == PlanCommand::kPlan || sample || jaw) {
    output.push_back({"--min-mu",
                      "",
                      {},
                      "add \"min_mu\": the smallest mu at which the grasp found is in force "
                      "closure (to 1e-4; null when no mu up to 10 is)",
                      [&s](const Args&, const std::string&) { s.min_mu = true; }});
  }
  if (!smooth) {
    output.push_back({"--curve",
                      "",
                      {"record_curve"},
                      "add \"curve\": the best-so-far Q after every evaluation",
                      [&o](const Args&, const std::string&) { o.record_curve = true; }});
  }
  output.push_back({"--trace",
                    "",
                    {},
                    // sample walks nowhere: it has no paths to add.
                    smooth ? "add every contact's position at each Ipopt iterate of every restart"
                           : walker("add \"paths\": every location each finger held"),
                    [&s](const Args&, const std::string&) { s.trace = true; }});
  output.push_back({"--out",
                    "FILE",
                    {},
                    "write to FILE (atomically, through links; never over a file that is not a "
                    "trigrasp result) instead of stdout",
                    [&s](const Args& a, const std::string& f) { s.out = a.String(f, ""); }});
  output.push_back({"--force",
                    "",
                    {},
                    "with --episodes and --out: recompute every episode, even those FILE holds "
                    "(without it, FILE's episodes of another run are refused)",
                    [&s](const Args&, const std::string&) { s.force = true; }});

  std::vector<Flag> flags;
  for (auto& [section, group] :
       std::vector<std::pair<const char*, std::vector<Flag>*>>{{kModelSection, &model},
                                                               {kPlannerSection, &planner},
                                                               {kPaperSection, &paper},
                                                               {kJawSection, &jaw_flags},
                                                               {kOutputSection, &output}}) {
    for (Flag& f : InSection(section, std::move(*group))) {
      if (sample && f.help.empty()) {
        f.set = [](const Args&, const std::string& name) {
          throw InputError(name +
                           ": does not apply to sample (it draws --evaluations random grasps "
                           "and walks nowhere)");
        };
      }
      flags.push_back(std::move(f));
    }
  }
  return flags;
}

PlanSetup JawSetup() {
  PlanSetup setup;
  setup.contact = ContactType::kSoft;
  setup.options.fingers = 2;
  setup.options.polish = true;
  // The jaw's polish takes linear steps only: its two contacts' trials are cheap to evaluate
  // and dear to admit (the fingers' room), and the step with curvature, which saves
  // evaluations where they are dear, costs it more trials.
  setup.options.polish_options.newton_below = 0.0;
  return setup;
}

void ValidatePlanSetup(const PlanSetup& setup, const FlagTable& flags) {
  // The finger order is said in the command line's 1-based numbers (the library, which checks it
  // too, counts from 0).
  const std::vector<int>& order = setup.options.paper.finger_order;
  const int n = setup.options.fingers;
  std::vector<bool> seen(std::max(n, 0), false);
  bool valid = static_cast<int>(order.size()) <= n;
  for (const int i : order) {
    valid = valid && i < n && !seen[i];
    if (valid) seen[i] = true;
  }
  if (!valid) {
    std::string text;
    for (std::size_t i = 0; i < order.size(); ++i) {
      text += (i ? "," : "") + std::to_string(order[i] + 1);
    }
    throw InputError("--finger-order: expected distinct fingers of 1.." + std::to_string(n) +
                     ", got '" + text + "'");
  }
  if (!setup.torsion.empty() && setup.contact != ContactType::kSoft) {
    throw InputError("--torsion: applies to soft contacts only (--contact soft)");
  }
  std::string error;
  flags.Require(setup.options.IsValid(&error), error);
  // The mesh gives the torque origin and the named scales; what the flags set is checked now.
  GraspModel model;
  model.mu = setup.mu;
  model.cone_edges = setup.cone_edges;
  if (setup.torque_scale_number) model.torque_scale = *setup.torque_scale_number;
  flags.Require(model.IsValid(&error), error);
}

namespace {

// The contact type and its torsion, once rho is known; the model as a whole is checked where it
// is used (a torsion out of range names the field).
void SetContact(const PlanSetup& setup, GraspModel* model) {
  model->contact = setup.contact;
  if (setup.contact == ContactType::kSoft) {
    model->torsion = TorsionOf(setup.torsion, model->torque_scale);
  }
}

}  // namespace

GraspModel MakeGraspModel(const TriangleMesh& mesh, const PlanSetup& setup) {
  GraspModel model = MeshGraspModel(mesh, setup.mu, setup.cone_edges);
  model.torque_origin = TorqueOriginOf(mesh, setup.torque_origin);
  model.torque_scale =
      TorqueScale(mesh.vertices(), mesh.center_of_mass(), mesh.max_radius(), setup);
  SetContact(setup, &model);
  return model;
}

GraspModel MakeGraspModel(const Eigen::MatrixX3d& points, const PlanSetup& setup) {
  GraspModel model;
  model.mu = setup.mu;
  model.cone_edges = setup.cone_edges;
  model.torque_origin = points.rows() > 0 ? Eigen::Vector3d(points.colwise().mean().transpose())
                                          : Eigen::Vector3d::Zero();
  const double max_radius =
      points.rows() > 0
          ? (points.rowwise() - model.torque_origin.transpose()).rowwise().norm().maxCoeff()
          : 1.0;
  model.torque_scale = TorqueScale(points, model.torque_origin, max_radius, setup);
  SetContact(setup, &model);
  return model;
}

int RunPlanEpisodes(const PlanSetup& setup, const std::string& label,
                    const std::vector<std::string>& inputs, const EpisodeFn& episode,
                    const std::function<std::string(const nlohmann::json&)>& summary) {
  if (setup.episodes > 0) {
    EpisodeBatch batch;
    batch.out_path = setup.out;
    batch.episodes = setup.episodes;
    batch.first_seed = setup.options.seed;
    batch.threads = setup.options.threads;
    batch.label = label;
    batch.inputs = inputs;
    batch.force = setup.force;
    // The batch spreads the episodes over the threads, so each episode plans on one.
    return RunEpisodes(batch, [&](std::uint64_t seed) { return episode(seed, 1); });
  }
  const nlohmann::json record = episode(setup.options.seed, setup.options.threads);
  WriteOutput(setup.out, record.dump(2) + "\n");
  if (summary) std::cerr << summary(record) << "\n";
  return 0;
}

}  // namespace trigrasp::cli
