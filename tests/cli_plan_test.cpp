// `trigrasp plan` and `trigrasp sample` option errors: the library's own message (naming its
// field), prefixed with the flag that set the field, before any mesh is read.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/planner/planner.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_cli::CliRun;
using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

const std::string kCube = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";

struct OptionCase {
  const char* args;     // after "plan MESH"
  const char* flag;     // the flag the message is given for
  const char* message;  // the library's message
  // What the library says today for the same value, to tell whether it speaks of its fields yet.
  std::function<std::string()> library;
};

std::string PlannerSays(const std::function<void(PlannerOptions&)>& set) {
  PlannerOptions o;
  set(o);
  std::string why;
  o.IsValid(&why);
  return why;
}

std::string ModelSays(const std::function<void(GraspModel&)>& set) {
  GraspModel m;
  set(m);
  std::string why;
  m.IsValid(&why);
  return why;
}

const OptionCase kCases[] = {
    {"--fingers 1", "--fingers", "fingers must be at least 2, got 1",
     [] { return PlannerSays([](PlannerOptions& o) { o.fingers = 1; }); }},
    {"--K 0", "--K", "K must be at least 1, got 0",
     [] { return PlannerSays([](PlannerOptions& o) { o.K = 0; }); }},
    {"--restarts 0", "--restarts", "restarts must be at least 1, got 0",
     [] { return PlannerSays([](PlannerOptions& o) { o.restarts = 0; }); }},
    {"--threads -1", "--threads", "threads must be non-negative, got -1",
     [] { return PlannerSays([](PlannerOptions& o) { o.threads = -1; }); }},
    {"--step 0", "--step", "initial_step must be in (0, 1], got 0",
     [] { return PlannerSays([](PlannerOptions& o) { o.initial_step = o.max_step = 0; }); }},
    {"--step 1e300", "--step", "initial_step must be in (0, 1], got 1.0000000000000001e+300",
     [] { return PlannerSays([](PlannerOptions& o) { o.initial_step = o.max_step = 1e300; }); }},
    {"--min-step -1", "--min-step", "min_step must be in [0, initial_step = 0.5], got -1",
     [] { return PlannerSays([](PlannerOptions& o) { o.min_step = -1; }); }},
    {"--min-step 1e300", "--min-step",
     "min_step must be in [0, initial_step = 0.5], got 1.0000000000000001e+300",
     [] { return PlannerSays([](PlannerOptions& o) { o.min_step = 1e300; }); }},
    {"--mu -1", "--mu", "mu must be in [0, 100], got -1",
     [] { return ModelSays([](GraspModel& m) { m.mu = -1; }); }},
    {"--mu 1e300", "--mu", "mu must be in [0, 100], got 1.0000000000000001e+300",
     [] { return ModelSays([](GraspModel& m) { m.mu = 1e300; }); }},
    {"--cone-edges 2", "--cone-edges", "cone_edges must be in [3, 256], got 2",
     [] { return ModelSays([](GraspModel& m) { m.cone_edges = 2; }); }},
    {"--cone-edges 1000000", "--cone-edges", "cone_edges must be in [3, 256], got 1000000",
     [] { return ModelSays([](GraspModel& m) { m.cone_edges = 1000000; }); }},
    {"--torque-scale -1", "--torque-scale", "torque_scale must be finite and > 0, got -1",
     [] { return ModelSays([](GraspModel& m) { m.torque_scale = -1; }); }},
};

TEST(CliPlan, ALibraryMessageGetsTheFlagOfItsField) {
  for (const OptionCase& c : kCases) {
    // The case's text is the library's own, word for word.
    EXPECT_EQ(c.library(), c.message) << c.args;
    // The mesh does not exist: the options are checked before it is read.
    const CliRun run = RunTrigrasp(TempDir(), std::string("plan missing.off ") + c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err, "trigrasp: error: " + std::string(c.flag) + ": " + c.message + "\n");
  }
}

// rho far from the object's size makes the torques rounding next to the forces (or the other
// way round): refused, whether given as a number or as `unit` on a mesh in other units.
TEST(CliPlan, TorqueScaleMustBeWithinAMillionOfTheObjectsSize) {
  const std::string dir = TempDir();
  for (const char* scale : {"1e-300", "4e-8", "5e4", "1e300"}) {  // the radius is 0.0433
    const CliRun run =
        RunTrigrasp(dir, "plan '" + kCube + "' --K 5 --restarts 1 --torque-scale " + scale);
    EXPECT_EQ(run.exit_code, 2) << scale;
    EXPECT_THAT(run.err, StartsWith("trigrasp: error: --torque-scale: rho = "));
    EXPECT_THAT(run.err,
                HasSubstr(" must be within 1e-6 to 1e6 times the object's largest radius "));
  }
  const CliRun ok = RunTrigrasp(dir, "plan '" + kCube + "' --K 5 --restarts 1 --torque-scale 1e-3");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

// sample draws random grasps: the walker's options would be ignored, so they are refused.
TEST(CliPlan, SampleRefusesTheWalkersOptions) {
  const std::string dir = TempDir();
  for (const char* flag :
       {"--K 5", "--restarts 3", "--step 0.2", "--min-step 0.1", "--convergence literal",
        "--step-scope episode", "--restart-start continue", "--finger-order 2", "--trace"}) {
    const CliRun run =
        RunTrigrasp(dir, "sample '" + kCube + "' --evaluations 10 " + std::string(flag));
    EXPECT_EQ(run.exit_code, 2) << flag;
    const std::string name = std::string(flag).substr(0, std::string(flag).find(' '));
    EXPECT_EQ(run.err, "trigrasp: error: " + name +
                           ": does not apply to sample (it draws --evaluations random grasps and "
                           "walks nowhere)\n");
  }
  EXPECT_EQ(RunTrigrasp(dir, "sample '" + kCube + "' --evaluations 10 --torque-origin bbox-min")
                .exit_code,
            0);
}

TEST(CliPlan, SampleEvaluationsAreTheLibrarysToCheck) {
  const std::string dir = TempDir();
  CliRun run = RunTrigrasp(dir, "sample '" + kCube + "' --evaluations 0");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: --evaluations: evaluations must be at least 1, got 0\n");
  run = RunTrigrasp(dir, "sample '" + kCube + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: --evaluations: required\n");
}

// Syntax and the command line's own concepts are the command line's to check.
TEST(CliPlan, SyntaxErrorsNameTheFlagAndTheText) {
  const std::string dir = TempDir();
  struct Case {
    const char* args;
    const char* err;
  } cases[] = {
      {"--mu abc", "--mu: expected a number, got 'abc'"},
      {"--fingers 2.5", "--fingers: expected an integer, got '2.5'"},
      {"--seed -3", "--seed: expected a non-negative integer, got '-3'"},
      {"--episodes 0", "--episodes: must be at least 1, got '0'"},
      {"--convergence fast", "--convergence: expected rounds or literal, got 'fast'"},
      {"--torque-scale big",
       "--torque-scale: expected max_radius, mean_radius, unit or a number, got 'big'"},
      {"--metric l2", "--metric: unknown metric 'l2' (expected l1 or linf)"},
      {"--fingers", "--fingers: missing value"},
      {"--frobnicate 3", "unknown option --frobnicate (see --help)"},
      {"--step-scope run", "--step-scope: expected restart or episode, got 'run'"},
      {"--restart-start warm", "--restart-start: expected fresh or continue, got 'warm'"},
      {"--finger-order 4,x",
       "--finger-order: expected random or fingers like 4 or 4,1,2,3, got '4,x'"},
      {"--finger-order 4,1,1,3",
       "--finger-order: expected distinct fingers of 1..4, got '4,1,1,3'"},
      {"--finger-order 5", "--finger-order: expected distinct fingers of 1..4, got '5'"},
      {"--fingers 3 --finger-order 4,1,2,3",
       "--finger-order: expected distinct fingers of 1..3, got '4,1,2,3'"},
      {"--torque-origin centre",
       "--torque-origin: unknown torque origin 'centre' (expected com, mesh-origin, bbox-min or "
       "bbox-centre)"},
  };
  for (const Case& c : cases) {
    const CliRun run = RunTrigrasp(dir, std::string("plan missing.off ") + c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.err, "trigrasp: error: " + std::string(c.err) + "\n");
  }
}

// A flag given twice is refused (the last once won silently), and seeds that would pass the
// largest 64-bit number are refused (they once wrapped to 0).
TEST(CliPlan, RepeatedFlagsAndWrappingSeedsAreRefused) {
  const std::string dir = TempDir();
  auto run = RunTrigrasp(dir, "plan '" + kCube + "' --mu 1 --mu 2");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: --mu: given twice ('1', then '2')\n");
  run = RunTrigrasp(dir, "sample '" + kCube + "' --evaluations 10 --curve --curve");
  EXPECT_EQ(run.err, "trigrasp: error: --curve: given twice\n");
  run = RunTrigrasp(dir, "plan '" + kCube + "' --seed 18446744073709551615 --episodes 3");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "trigrasp: error: --seed 18446744073709551615 --episodes 3: the seeds would pass "
            "18446744073709551615\n");
  EXPECT_EQ(RunTrigrasp(dir, "plan '" + kCube +
                                 "' --seed 18446744073709551614 --episodes 2 --K 5 "
                                 "--restarts 1")
                .exit_code,
            0);
}

TEST(CliPlan, HelpListsTheFlagsOfEachCommandBySection) {
  const CliRun plan = RunTrigrasp(TempDir(), "plan --help");
  EXPECT_EQ(plan.exit_code, 0);
  // The sections by concern, in this order; each flag in its own.
  const std::vector<std::string> titles = {"\nThe grasp model:\n", "\nThe planner:\n",
                                           "\nThe paper's readings:\n", "\nEpisodes and output:\n"};
  std::vector<std::size_t> at;
  for (const std::string& title : titles) at.push_back(plan.out.find(title));
  for (std::size_t i = 0; i < at.size(); ++i) {
    ASSERT_NE(at[i], std::string::npos) << titles[i];
    if (i > 0) {
      EXPECT_LT(at[i - 1], at[i]) << titles[i];
    }
  }
  auto section_of = [&](const std::string& flag) {
    const std::size_t p = plan.out.find("\n  " + flag + " ");
    EXPECT_NE(p, std::string::npos) << flag;
    return std::upper_bound(at.begin(), at.end(), p) - at.begin() - 1;
  };
  EXPECT_EQ(section_of("--mu"), 0);
  EXPECT_EQ(section_of("--torsion"), 0);
  EXPECT_EQ(section_of("--K"), 1);
  EXPECT_EQ(section_of("--polish-effort"), 1);
  for (const char* flag : {"--convergence", "--step-scope", "--restart-start", "--finger-order"}) {
    EXPECT_EQ(section_of(flag), 2) << flag;
  }
  EXPECT_EQ(section_of("--episodes"), 3);
  EXPECT_EQ(section_of("--force"), 3);
  EXPECT_THAT(plan.out, ::testing::HasSubstr("The paper's readings:\n  These switches exist to "
                                             "reproduce the paper's alternatives"));
  // One column for the whole table, past the longest flag with its value; text wrapped to 100.
  EXPECT_THAT(plan.out, ::testing::HasSubstr("\n  --polish-effort fast|thorough  the polish "));
  EXPECT_THAT(plan.out, ::testing::HasSubstr("\n  --K N                          random grasps "
                                             "that set the threshold Thr, at least 1 (default "
                                             "100)\n"));
  EXPECT_THAT(plan.out, ::testing::HasSubstr("\n  --convergence C                rounds (default): "
                                             "until a whole round over the fingers improves\n"
                                             "                                 nothing; literal: "
                                             "Algorithm 1 as printed"));
  std::istringstream lines(plan.out);
  for (std::string line; std::getline(lines, line);) EXPECT_LE(line.size(), 100u) << line;

  const CliRun sample = RunTrigrasp(TempDir(), "sample --help");
  EXPECT_THAT(sample.out, ::testing::HasSubstr("\nThe planner:\n  --evaluations N         random "
                                               "grasps to draw, at least 1 (required)\n"
                                               "  --fingers N"));
  // The walker's flags are not sample's.
  EXPECT_THAT(sample.out, ::testing::Not(::testing::HasSubstr("--restarts")));
  EXPECT_THAT(sample.out, ::testing::Not(::testing::HasSubstr("The paper's readings")));
}

}  // namespace
}  // namespace trigrasp
