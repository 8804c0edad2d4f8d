// `trigrasp simulate` end to end: a planned grasp of the cube checked in physics, and the errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "tests/cli_run.h"

namespace trigrasp {
namespace {

using ::testing::HasSubstr;
using testing_cli::RunTrigrasp;

const std::string kCube = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";

TEST(SimulateCli, APlannedCubeGraspHoldsAndItsQIsTheRecordsQ) {
  const std::string dir = testing_cli::TempDir();
  ASSERT_EQ(RunTrigrasp(dir, "plan '" + kCube + "' --seed 1 --out '" + dir + "/g.json'").exit_code,
            0);
  const auto run = RunTrigrasp(dir, "simulate '" + kCube + "' '" + dir +
                                        "/g.json' --directions 4 --bisections 4 --threads 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "1 of 1 grasps held\n");
  const nlohmann::json r = nlohmann::json::parse(run.out);
  const nlohmann::json plan = nlohmann::json::parse(testing_cli::Slurp(dir + "/g.json"));
  EXPECT_TRUE(r["held"].get<bool>());
  EXPECT_TRUE(r["failed"].is_null());
  EXPECT_NEAR(r["q"].get<double>(), plan["q"].get<double>(), 1e-6);
  EXPECT_EQ(r["contacts"].size(), 4u);
  EXPECT_EQ(r["directions"].size(), 5u);
  EXPECT_EQ(r["gravity_held"].size(), 6u);
  EXPECT_EQ(r["contact"], "hard");
  EXPECT_NEAR(r["mass"].get<double>(), 500.0 * 0.05 * 0.05 * 0.05, 1e-12);
  // The default grip: 5 weights shared by 4 fingers.
  EXPECT_NEAR(r["grip"].get<double>(), 5.0 * r["mass"].get<double>() * 9.81 / 4.0, 1e-12);
}

TEST(SimulateCli, BadInputIsOneLine) {
  const std::string dir = testing_cli::TempDir();
  auto run = RunTrigrasp(dir, "simulate '" + kCube + "'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: simulate: expected MESH and RESULT (see --help)\n");
  run = RunTrigrasp(dir, "simulate '" + kCube + "' '" + dir + "/none.json'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: " + dir + "/none.json: cannot open file\n");
  run = RunTrigrasp(dir, "simulate '" + kCube + "' x.json --timestep -1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: --timestep: timestep must be > 0, got -1\n");
  run = RunTrigrasp(dir, "simulate '" + kCube + "' x.json --gripper hand");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err,
            "trigrasp: error: --gripper: unknown gripper 'hand' (expected auto, fingertips or "
            "jaw)\n");
  run = RunTrigrasp(dir, "simulate --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, HasSubstr("usage: trigrasp simulate MESH RESULT [OPTIONS]"));
  EXPECT_THAT(run.out, HasSubstr("--fingertip-radius M"));
  EXPECT_THAT(run.out, HasSubstr("--gripper G"));
}

}  // namespace
}  // namespace trigrasp
