#include "app/planning_options.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::app {
namespace {

long long Integer(const OptionValue& v) { return std::get<long long>(v); }
double Number(const OptionValue& v) { return std::get<double>(v); }
bool Flag(const OptionValue& v) { return std::get<bool>(v); }
const std::string& Text(const OptionValue& v) { return std::get<std::string>(v); }

// --finger-order's text: "random" (an empty order), or the fingers 1..n as 0-based indices. The
// order's size is checked against the fingers by the option's own check.
std::vector<int> ParseFingerOrder(const std::string& text) {
  std::vector<int> order;
  if (text == "random") return order;
  const std::string expected = "expected random or fingers like 4 or 4,1,2,3, got '" + text + "'";
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long finger = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || finger < 1 || finger > 1000000) throw InputError(expected);
    order.push_back(static_cast<int>(finger) - 1);
  }
  if (order.empty()) throw InputError(expected);
  return order;
}

// The order as --finger-order spells it: 1-based.
std::string FingerOrderText(const std::vector<int>& order) {
  if (order.empty()) return "random";
  std::string text;
  for (std::size_t i = 0; i < order.size(); ++i) {
    text += (i ? "," : "") + std::to_string(order[i] + 1);
  }
  return text;
}

}  // namespace

const char* const kNotSampleMessage =
    "does not apply to sample (it draws --evaluations random grasps and walks nowhere)";

bool SampleOptions::IsValid(std::string* error) const {
  if (evaluations >= 1) return true;
  if (error) *error = "evaluations must be at least 1, got " + std::to_string(evaluations);
  return false;
}

JawSetup::JawSetup() {
  model.contact = ContactType::kSoft;
  planner.fingers = 2;
  planner.polish = true;
  // The jaw's polish takes linear steps only: its two contacts' trials are cheap to evaluate
  // and dear to admit (the fingers' room), and the step with curvature, which saves
  // evaluations where they are dear, costs it more trials.
  planner.polish_options.bfgs_switch_threshold = 0.0;
}

OptionGroup<GraspModelOptions> GraspModelGroup() {
  using T = GraspModelOptions;
  OptionGroup<T> g;
  g.check_name = "grasp model";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  const std::string s = kModelSection;
  g.options.push_back({MakeOption("mu", "--mu", OptionType::kNumber, "X",
                                  "friction coefficient in [0, 100] (default 0.5)", s),
                       [](const OptionValue& v, T* o) { o->mu = Number(v); },
                       [](const T& o) { return OptionValue(o.mu); }});
  g.options.push_back(
      {MakeOption("cone_edges", "--cone-edges", OptionType::kInteger, "M",
                  "edges of each polyhedral friction cone, 3 to 256 (default 8)", s),
       [](const OptionValue& v, T* o) { o->cone_edges = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.cone_edges)); }});
  Option metric =
      MakeOption("metric", "--metric", OptionType::kChoice, "l1|linf",
                 "Q on all cone edges (l1, the paper's, default) or on the Minkowski sum "
                 "of the cones (linf)",
                 s);
  metric.choices = {"l1", "linf"};
  g.options.push_back({metric, [](const OptionValue& v, T* o) { o->metric = ParseMetric(Text(v)); },
                       [](const T& o) { return OptionValue(std::string(MetricName(o.metric))); }});
  Option scale = MakeOption(
      "torque_scale", "--torque-scale", OptionType::kNameOrNumber, "S",
      "rho of the torques (p - c) x f / rho: max_radius (default) or mean_radius, the largest or "
      "mean vertex distance from the centre of mass; unit (1); or a number in metres; within "
      "1e-6 to 1e6 times max_radius",
      s);
  scale.choices = {"max_radius", "mean_radius", "unit"};
  g.options.push_back(
      {scale, [](const OptionValue& v, T* o) { o->torque_scale = ParseTorqueScale(Text(v)); },
       [](const T& o) { return OptionValue(TorqueScaleName(o.torque_scale)); }});
  Option origin =
      MakeOption("torque_origin", "--torque-origin", OptionType::kChoice, "C",
                 "c: com (default, the centre of mass), mesh-origin (the file's origin), "
                 "bbox-min (the bounding box's lowest corner) or bbox-centre",
                 s);
  origin.choices = {"com", "mesh-origin", "bbox-min", "bbox-centre"};
  g.options.push_back(
      {origin, [](const OptionValue& v, T* o) { o->torque_origin = ParseTorqueOrigin(Text(v)); },
       [](const T& o) { return OptionValue(std::string(TorqueOriginName(o.torque_origin))); }});
  Option contact =
      MakeOption("contact", "--contact", OptionType::kChoice, "hard|soft",
                 "hard (default): point contacts with friction, the paper's; soft: each "
                 "contact also resists a torsion about its normal of up to gamma times "
                 "its normal force (--torsion)",
                 s);
  contact.doc =
      "hard (default): point contacts with friction, the paper's; soft: each contact also "
      "resists a torsion about its normal of up to gamma times its normal force (torsion)";
  contact.choices = {"hard", "soft"};
  g.options.push_back(
      {contact, [](const OptionValue& v, T* o) { o->contact = ParseContactType(Text(v)); },
       [](const T& o) { return OptionValue(std::string(ContactTypeName(o.contact))); }});
  Option torsion = MakeOption("torsion", "--torsion", OptionType::kNumberOrText, "G",
                              std::string("soft contacts: ") + kTorsionHelp, s);
  torsion.none_default = true;
  g.options.push_back(
      {torsion, [](const OptionValue& v, T* o) { o->torsion = ParseTorsion(Text(v)); }, nullptr,
       [](const T& o, std::string* error) {
         if (o.contact == ContactType::kSoft) return true;
         *error = "applies to soft contacts only (--contact soft)";
         return false;
       }});
  return g;
}

Option EvaluatorOption() {
  Option o = MakeOption("evaluator", "--evaluator", OptionType::kChoice, "fast|qhull",
                        "how Q is computed: fast (exact, default) or qhull (the reference)",
                        kPlannerSection);
  o.choices = {"fast", "qhull"};
  return o;
}

Option ThreadsOption() {
  return MakeOption("threads", "--threads", OptionType::kInteger, "T",
                    "threads, 0 for all cores (default); the result does not depend on it",
                    kPlannerSection);
}

OptionGroup<PlannerOptions> PlannerGroup() {
  using T = PlannerOptions;
  OptionGroup<T> g;
  g.check_name = "planner";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  const std::string s = kPlannerSection;
  g.options.push_back(
      {MakeOption("fingers", "--fingers", OptionType::kInteger, "N",
                  "contacts n, at least 2 (default 4)", s),
       [](const OptionValue& v, T* o) { o->fingers = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.fingers)); }});
  g.options.push_back(
      {MakeOption("K", "--K", OptionType::kInteger, "N",
                  "random grasps that set the threshold Thr, at least 1 (default 100)", s),
       [](const OptionValue& v, T* o) { o->K = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.K)); }});
  g.options.push_back(
      {MakeOption("restarts", "--restarts", OptionType::kInteger, "R",
                  "restarts R, at least 1 (default 10)", s),
       [](const OptionValue& v, T* o) { o->restarts = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.restarts)); }});
  // One option for both: a restart starts at S and S never grows past it.
  g.options.push_back(
      {MakeOption("step", "--step", OptionType::kNumber, "S",
                  "initial (and largest) step S in (0, 1], in barycentric "
                  "coordinates (default 0.5)",
                  s),
       [](const OptionValue& v, T* o) { o->initial_step = o->max_step = Number(v); },
       [](const T& o) { return OptionValue(o.initial_step); }});
  Option min_step = MakeOption("min_step", "--min-step", OptionType::kNumber, "S",
                               "the step below which a restart ends, in [0, S] (default 0.01)", s);
  min_step.doc = "the step below which a restart ends, in [0, step] (default 0.01)";
  g.options.push_back({min_step, [](const OptionValue& v, T* o) { o->min_step = Number(v); },
                       [](const T& o) { return OptionValue(o.min_step); }});
  g.options.push_back({MakeOption("seed", "--seed", OptionType::kSeed, "S",
                                  "seed of the episode, a non-negative integer (default 1)", s),
                       [](const OptionValue& v, T* o) { o->seed = std::get<std::uint64_t>(v); },
                       [](const T& o) { return OptionValue(o.seed); }});
  g.options.push_back(
      {ThreadsOption(),
       [](const OptionValue& v, T* o) { o->threads = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.threads)); }});
  g.options.push_back(
      {EvaluatorOption(),
       [](const OptionValue& v, T* o) { o->evaluator = ParseEvaluator(Text(v)); },
       [](const T& o) { return OptionValue(std::string(EvaluatorName(o.evaluator))); }});
  Option prune = MakeOption("prune", "--no-prune", OptionType::kSwitch, "",
                            "evaluate every candidate fully (the same result, slower)", s);
  prune.switch_value = false;
  prune.doc = "False: evaluate every candidate fully (the same result, slower)";
  g.options.push_back({prune, [](const OptionValue& v, T* o) { o->prune = Flag(v); },
                       [](const T& o) { return OptionValue(o.prune); }});
  Option span = MakeOption("max_span", "--max-span", OptionType::kNumber, "D",
                           "a hand's reach: every pair of contacts at most D apart, > 0, in "
                           "metres (default: no bound)",
                           s);
  span.doc =
      "a hand's reach: every pair of contacts at most this far apart, > 0, in metres "
      "(default: no bound). When no random draw finds a grasp within it, the result has no "
      "contacts, q is -inf and its termination \"no_admissible_grasp\"";
  span.none_default = true;
  g.options.push_back({span, [](const OptionValue& v, T* o) { o->max_span = Number(v); }});
  Option fingertip = MakeOption(
      "fingertip_radius", "--fingertip-radius", OptionType::kNumber, "R",
      "a fingertip's size: a contact only where a sphere of radius R in metres touching the "
      "surface there cuts no other part of the mesh, >= 0 (default 0: a point)",
      s);
  fingertip.doc =
      "a fingertip's size: a contact only where a sphere of this radius in metres, touching the "
      "surface there from outside, cuts no other part of the mesh (not in a groove or an inner "
      "corner narrower than the sphere); >= 0, default 0 (a point fingertip, the paper's). "
      "trigrasp.simulate uses the same radius for the record's fingertips";
  g.options.push_back({fingertip,
                       [](const OptionValue& v, T* o) { o->fingertip_radius = Number(v); },
                       [](const T& o) { return OptionValue(o.fingertip_radius); }});
  return g;
}

OptionGroup<PlannerOptions> BoundsGroup() {
  using T = PlannerOptions;
  OptionGroup<T> g;
  g.check_name = "planner";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  const std::string s = kPlannerSection;
  Option evaluations =
      MakeOption("max_evaluations", "--max-evaluations", OptionType::kCount, "N",
                 "at most N evaluations in the episode, 0 for no bound (default), else at least "
                 "K + restarts: the K phase whole, the rest shared equally among the restarts; "
                 "deterministic (termination \"evaluation_limit\", the best grasp so far)",
                 s);
  g.options.push_back(
      {evaluations, [](const OptionValue& v, T* o) { o->max_evaluations = Integer(v); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.max_evaluations)); }});
  Option time = MakeOption("time_limit", "--time-limit", OptionType::kNumber, "SECONDS",
                           "stop the episode (its K phase, start searches and walks) after "
                           "SECONDS of wall time, 0 for no limit (default); not deterministic: "
                           "where it stops depends on the machine (termination \"time_limit\", "
                           "the best grasp so far)",
                           s);
  g.options.push_back({time, [](const OptionValue& v, T* o) { o->time_limit = Number(v); },
                       [](const T& o) { return OptionValue(o.time_limit); }});
  return g;
}

OptionGroup<PlannerOptions> PolishGroup() {
  using T = PlannerOptions;
  OptionGroup<T> g;
  g.check_name = "planner";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  Option polish = MakeOption("polish", "--polish", OptionType::kSwitch, "",
                             "after the walks, move all contacts together to a local optimum of Q "
                             "(--polish-effort fast); off by default: the paper's walk alone",
                             kPlannerSection);
  polish.doc =
      "after the walks, move all contacts together to a local optimum of Q (polish_effort "
      "\"fast\"); off by default: the paper's walk alone";
  g.options.push_back({polish,
                       [](const OptionValue& v, T* o) {
                         if (Flag(v)) {
                           UsePolish(PolishEffort::kFast, o);
                         } else {
                           o->polish = false;
                         }
                       },
                       [](const T& o) { return OptionValue(o.polish); }});
  // After polish in the table: `--polish --polish-effort thorough` is thorough.
  Option effort =
      MakeOption("polish_effort", "--polish-effort", OptionType::kChoice, "fast|thorough",
                 "the polish (implied): fast (default) screens every restart's polish "
                 "for 7 steps and polishes the best 3 on, with one hop; thorough "
                 "polishes every restart, with up to 3 hops (two to three times the "
                 "time, a higher Q)",
                 kPlannerSection);
  effort.choices = {"fast", "thorough"};
  effort.none_default = true;
  g.options.push_back({effort, [](const OptionValue& v, T* o) {
                         UsePolish(Choose(v, {"fast", "thorough"}) == "thorough"
                                       ? PolishEffort::kThorough
                                       : PolishEffort::kFast,
                                   o);
                       }});
  return g;
}

OptionGroup<PlannerOptions> JawPolishGroup() {
  using T = PlannerOptions;
  OptionGroup<T> g;
  g.check_name = "planner";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  Option polish = MakeOption("polish", "--no-polish", OptionType::kSwitch, "",
                             "the walk alone, without the joint polish of each restart's pair (on "
                             "by default: the walk moves one contact at a time)",
                             kPlannerSection);
  polish.switch_value = false;
  polish.doc =
      "False: the walk alone, without the joint polish of each restart's pair (on by default: "
      "the walk moves one contact at a time)";
  g.options.push_back({polish, [](const OptionValue& v, T* o) { o->polish = Flag(v); },
                       [](const T& o) { return OptionValue(o.polish); }});
  return g;
}

OptionGroup<PlannerOptions> PaperGroup() {
  using T = PlannerOptions;
  OptionGroup<T> g;
  g.check_name = "planner";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  const std::string s = kPaperSection;
  Option convergence = MakeOption(
      "convergence", "--convergence", OptionType::kChoice, "C",
      "rounds (default): until a whole round over the fingers improves nothing; literal: "
      "Algorithm 1 as printed (the first finger that fails to improve ends the restart with its "
      "round)",
      s);
  convergence.choices = {"rounds", "literal"};
  g.options.push_back(
      {convergence,
       [](const OptionValue& v, T* o) {
         o->paper.convergence = Choose(v, {"rounds", "literal"}) == "literal"
                                    ? Convergence::kLiteral
                                    : Convergence::kRounds;
       },
       [](const T& o) { return OptionValue(std::string(ConvergenceName(o.paper.convergence))); }});
  Option scope = MakeOption("step_scope", "--step-scope", OptionType::kChoice, "SCOPE",
                            "restart (default): S and Best start afresh in every restart; episode: "
                            "set once before the restarts, as Algorithm 1 prints",
                            s);
  scope.choices = {"restart", "episode"};
  g.options.push_back(
      {scope,
       [](const OptionValue& v, T* o) {
         o->paper.step_scope = Choose(v, {"restart", "episode"}) == "episode" ? StepScope::kEpisode
                                                                              : StepScope::kRestart;
       },
       [](const T& o) { return OptionValue(std::string(StepScopeName(o.paper.step_scope))); }});
  Option start = MakeOption("restart_start", "--restart-start", OptionType::kChoice, "HOW",
                            "fresh (default): each restart draws its own start; continue: walk on "
                            "from the previous restart's optimum (line 12 as printed)",
                            s);
  start.choices = {"fresh", "continue"};
  g.options.push_back({start,
                       [](const OptionValue& v, T* o) {
                         o->paper.restart_start = Choose(v, {"fresh", "continue"}) == "continue"
                                                      ? RestartStart::kContinue
                                                      : RestartStart::kFresh;
                       },
                       [](const T& o) {
                         return OptionValue(std::string(RestartStartName(o.paper.restart_start)));
                       }});
  Option order = MakeOption("finger_order", "--finger-order", OptionType::kIndexList, "O",
                            "random (default): a random permutation of the fingers per round; or "
                            "these fingers first, the others after them in a random order: 4 "
                            "(finger 4 first, as the text says), 4,1,2,3 (a fixed order)",
                            s);
  order.choices = {"random"};
  g.options.push_back(
      {order, [](const OptionValue& v, T* o) { o->paper.finger_order = ParseFingerOrder(Text(v)); },
       [](const T& o) { return OptionValue(FingerOrderText(o.paper.finger_order)); },
       // Said in the 1-based numbers the option is given in (the library counts from 0).
       [](const T& o, std::string* error) {
         const std::vector<int>& fingers = o.paper.finger_order;
         std::vector<bool> seen(std::max(o.fingers, 0), false);
         bool valid = static_cast<int>(fingers.size()) <= o.fingers;
         for (const int i : fingers) {
           valid = valid && i < o.fingers && !seen[i];
           if (valid) seen[i] = true;
         }
         if (valid) return true;
         *error = "expected distinct fingers of 1.." + std::to_string(o.fingers) + ", got '" +
                  FingerOrderText(fingers) + "'";
         return false;
       }});
  return g;
}

OptionGroup<SampleOptions> SampleGroup() {
  using T = SampleOptions;
  OptionGroup<T> g;
  g.check_name = "sample";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  Option evaluations = MakeOption("evaluations", "--evaluations", OptionType::kCount, "N",
                                  "random grasps to draw, at least 1 (required)", kPlannerSection);
  evaluations.required = true;
  g.options.push_back(
      {evaluations, [](const OptionValue& v, T* o) { o->evaluations = Integer(v); }});
  return g;
}

Eigen::Matrix4d ParseGripperTransform(const std::string& text) {
  std::vector<double> numbers;
  std::string words = text;
  for (char& c : words) c = c == ',' ? ' ' : c;
  std::istringstream in(words);
  std::string word;
  bool all_numbers = true;
  while (in >> word) {
    char* end = nullptr;
    const double x = std::strtod(word.c_str(), &end);
    if (*end != '\0' || !std::isfinite(x)) {
      all_numbers = false;
      break;
    }
    numbers.push_back(x);
  }
  if (!all_numbers) {  // a JSON file: [[4 numbers] x 4] or 16 numbers, row by row
    numbers.clear();
    std::ifstream file(text);
    if (!file) {
      throw InputError("expected 16 numbers (row by row) or a JSON file of a 4x4, got '" + text +
                       "'");
    }
    const nlohmann::json j = nlohmann::json::parse(file, nullptr, false);
    const nlohmann::json flat = j.is_array() && j.size() == 4 && j[0].is_array()
                                    ? [&] {
                                        nlohmann::json f = nlohmann::json::array();
                                        for (const auto& row : j) {
                                          for (const auto& x : row) f.push_back(x);
                                        }
                                        return f;
                                      }()
                                    : j;
    if (flat.is_array()) {
      for (const auto& x : flat) {
        if (!x.is_number()) break;
        numbers.push_back(x.get<double>());
      }
    }
    if (!flat.is_array() || numbers.size() != flat.size()) numbers.clear();
    if (numbers.size() != 16) {
      throw InputError(text + ": expected a JSON 4x4 (4 rows of 4 numbers) or 16 numbers");
    }
  }
  if (numbers.size() != 16) {
    throw InputError("expected 16 numbers (row by row), got " + std::to_string(numbers.size()));
  }
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) T(i / 4, i % 4) = numbers[i];
  return T;
}

OptionGroup<JawOptions> JawGroup() {
  using T = JawOptions;
  OptionGroup<T> g;
  g.check_name = "jaw";
  g.is_valid = [](const T& o, std::string* error) { return o.IsValid(error); };
  const std::string s = kJawSection;
  auto length = [&](const char* name, const char* flag, const char* metavar, const char* help,
                    double T::*field) {
    g.options.push_back({MakeOption(name, flag, OptionType::kNumber, metavar, help, s),
                         [field](const OptionValue& v, T* o) { o->*field = Number(v); },
                         [field](const T& o) { return OptionValue(o.*field); }});
  };
  length("max_width", "--max-width", "W", "the jaw's largest opening, > 0, in metres (required)",
         &T::max_width);
  g.options.back().option.required = true;
  g.options.back().get = nullptr;  // no default: it is required
  length("min_width", "--min-width", "w", "the smallest opening it holds, in [0, W] (default 0)",
         &T::min_width);
  length("finger_depth", "--finger-depth", "D",
         "each finger box's depth along the approach, > 0, in metres (default 0.04)",
         &T::finger_depth);
  length("finger_width", "--finger-width", "A",
         "its width across the axis and the approach, > 0 (default 0.02)", &T::finger_width);
  length("finger_thickness", "--finger-thickness", "T",
         "its thickness along the closing axis, > 0 (default 0.01)", &T::finger_thickness);
  length("palm_length", "--palm-length", "L",
         "the palm box's length along the closing axis, >= 0, at least the open fingers' span "
         "(default 0.2)",
         &T::palm_length);
  length("palm_width", "--palm-width", "B",
         "its width across the axis and the approach, >= 0; 0: no palm (default 0.06)",
         &T::palm_width);
  length("palm_depth", "--palm-depth", "H",
         "its depth along the approach, behind the fingers, >= 0 (default 0.06)", &T::palm_depth);
  g.options.push_back(
      {MakeOption("approaches", "--approaches", OptionType::kInteger, "N",
                  "approach directions tried about the axis, 1 to 360 (default 8)", s),
       [](const OptionValue& v, T* o) { o->approaches = static_cast<int>(Integer(v)); },
       [](const T& o) { return OptionValue(static_cast<long long>(o.approaches)); }});
  g.options.push_back(
      {MakeOption("gripper_mesh", "--gripper-mesh", OptionType::kText, "FILE",
                  "a closed mesh of the whole gripper (.stl, .off, .obj, .ply), collision-checked "
                  "instead of the finger and palm boxes; the contacts stay the fingers' (default: "
                  "the boxes)",
                  s),
       [](const OptionValue& v, T* o) {
         const TriangleMesh gripper = LoadMesh(Text(v));
         o->gripper_vertices = gripper.vertices();
         o->gripper_faces = gripper.faces();
       }});
  g.options.push_back(
      {MakeOption("gripper_transform", "--gripper-transform", OptionType::kText, "M",
                  "the 4x4 from the gripper mesh's frame to the grasp frame (metres): 16 numbers "
                  "row by row, or a JSON file of 4 rows of 4 (default: the identity)",
                  s),
       [](const OptionValue& v, T* o) { o->gripper_transform = ParseGripperTransform(Text(v)); }});
  return g;
}

}  // namespace trigrasp::app
