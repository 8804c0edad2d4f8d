// Real hands through the command line: `trigrasp plan-jaw` and `plan --max-span`, their records
// and their refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include <Eigen/Dense>

#include "cli_run.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp {
namespace {

using testing_cli::CliRun;
using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

const std::string kMeshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";
const std::string kCube = kMeshes + "cube.off";

nlohmann::json RunOk(const std::string& args) {
  const CliRun run = RunTrigrasp(TempDir(), args);
  EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
  return nlohmann::json::parse(run.out);
}

Eigen::Vector3d Vec(const nlohmann::json& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// The palm 2 cm behind the contacts (half the 4 cm finger depth): the jaw pinches the 5 cm cube
// within 2 cm of the face it approaches through, where the palm has room.
TEST(CliJaw, ThePalmKeepsTheCubeGraspNearAFace) {
  const nlohmann::json r = RunOk("plan-jaw '" + kCube + "' --max-width 0.08 --K 40 --restarts 4");
  EXPECT_TRUE(r["force_closure"]);
  EXPECT_EQ(r["settings"]["jaw"]["palm_width"], 0.06);
  const Eigen::Vector3d a = Vec(r["contacts"][0]["p"]), b = Vec(r["contacts"][1]["p"]);
  const Eigen::Vector3d behind = -Vec(r["approach"]);
  // How far the cube [-0.025, 0.025]^3 reaches behind the midpoint along -approach.
  const double depth = 0.025 * behind.lpNorm<1>() - behind.dot((a + b) / 2);
  EXPECT_LE(depth, 0.02 + 1e-12);
  EXPECT_GT(depth, 0.0);
}

TEST(CliJaw, CubeInAnEightCentimetreJaw) {
  const nlohmann::json r =
      RunOk("plan-jaw '" + kCube + "' --max-width 0.08 --K 40 --restarts 4 --palm-width 0");
  EXPECT_EQ(r["planner"], "plan-jaw");
  EXPECT_TRUE(r["force_closure"]);
  ASSERT_EQ(r["contacts"].size(), 2u);
  EXPECT_NEAR(r["width"].get<double>(), 0.05, 1e-6);
  EXPECT_EQ(r["settings"]["contact"], "soft");
  EXPECT_EQ(r["settings"]["fingers"], 2);
  EXPECT_EQ(r["settings"]["jaw"]["max_width"], 0.08);
  EXPECT_EQ(r["settings"]["jaw"]["approaches"], 8);
  // The pose: a rotation with x along contact 1 -> 2 and z the approach, at the midpoint.
  const Eigen::Vector3d a = Vec(r["contacts"][0]["p"]), b = Vec(r["contacts"][1]["p"]);
  Eigen::Matrix4d pose;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) pose(i, j) = r["pose"][i][j];
  }
  const Eigen::Matrix3d R = pose.topLeftCorner<3, 3>();
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((pose.topRightCorner<3, 1>() - (a + b) / 2).norm(), 1e-15);
  EXPECT_LT((R.col(0) - (b - a).normalized()).norm(), 1e-12);
  EXPECT_LT((R.col(2) - Vec(r["approach"])).norm(), 1e-15);
  EXPECT_EQ(pose.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(CliJaw, TooSmallAJawFindsNothingAndExitsZero) {
  const nlohmann::json r = RunOk("plan-jaw '" + kCube + "' --max-width 0.04 --K 20 --restarts 2");
  EXPECT_FALSE(r["force_closure"]);
  EXPECT_TRUE(r["contacts"].empty());
  EXPECT_TRUE(r["q"].is_null());
  EXPECT_TRUE(r["pose"].is_null());
  EXPECT_TRUE(r["width"].is_null());
  EXPECT_EQ(r["termination"], "no_admissible_grasp");
  EXPECT_EQ(r["message"],
            "none of the K = 20 random draws found a grasp with a jaw opening 0 to 0.04 with "
            "room for its fingers");
}

TEST(CliJaw, MinMuOfTheJawGrasp) {
  const nlohmann::json r =
      RunOk("plan-jaw '" + kCube + "' --max-width 0.08 --K 20 --restarts 2 --min-mu");
  ASSERT_TRUE(r["min_mu"].is_number());
  // Opposite faces, the axis along their normal: a pair in closure at any mu > 0 once soft.
  EXPECT_LT(r["min_mu"].get<double>(), 0.05);
}

TEST(CliJaw, BadOptionsAreRefused) {
  const std::string dir = TempDir();
  struct Case {
    std::string args, message;
  } cases[] = {
      {"plan-jaw '" + kCube + "'", "trigrasp: error: --max-width: required\n"},
      {"plan-jaw '" + kCube + "' --max-width -1",
       "trigrasp: error: --max-width: max_width must be finite and > 0, got -1\n"},
      {"plan-jaw '" + kCube + "' --max-width 0.08 --min-width 0.1",
       "trigrasp: error: --min-width: min_width must be in [0, max_width = "
       "0.080000000000000002], got 0.10000000000000001\n"},
      {"plan-jaw '" + kCube + "' --max-width 0.08 --approaches 0",
       "trigrasp: error: --approaches: approaches must be in [1, 360], got 0\n"},
      {"plan-jaw '" + kCube + "' --max-width 0.08 --fingers 3",
       "trigrasp: error: unknown option --fingers (see --help)\n"},
      {"plan-jaw '" + kCube + "' --max-width 0.08 --polish",
       "trigrasp: error: unknown option --polish (see --help)\n"},
      {"plan '" + kCube + "' --max-span 0",
       "trigrasp: error: --max-span: max_span must be > 0 (infinity: no bound), got 0\n"},
      {"plan '" + kCube + "' --max-span abc",
       "trigrasp: error: --max-span: expected a number, got 'abc'\n"},
  };
  for (const Case& c : cases) {
    const CliRun run = RunTrigrasp(dir, c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    EXPECT_EQ(run.err, c.message) << c.args;
  }
}

// --max-span on the five meshes: no two contacts of the record farther apart than the reach.
TEST(CliSpan, NoPairFartherApartThanTheReach) {
  for (const char* name : {"joystick", "c_shape", "teapot", "cube", "sphere"}) {
    const TriangleMesh mesh = LoadMesh(kMeshes + name + ".off");
    const double span = 0.6 * (mesh.bbox_max() - mesh.bbox_min()).norm();
    for (const char* command : {"plan --K 20 --restarts 2", "sample --evaluations 200"}) {
      const std::string c = command;
      const nlohmann::json r = RunOk(c.substr(0, c.find(' ')) + " '" + kMeshes + name + ".off'" +
                                     c.substr(c.find(' ')) + " --max-span " + std::to_string(span));
      SCOPED_TRACE(std::string(name) + " " + command);
      ASSERT_EQ(r["contacts"].size(), 4u);
      EXPECT_EQ(r["settings"]["max_span"], std::stod(std::to_string(span)));
      for (const auto& a : r["contacts"]) {
        for (const auto& b : r["contacts"]) EXPECT_LE((Vec(a["p"]) - Vec(b["p"])).norm(), span);
      }
    }
  }
  // Without it, records keep their bytes: no max_span in the settings.
  EXPECT_FALSE(RunOk("plan '" + kCube + "' --K 5 --restarts 1")["settings"].contains("max_span"));
}

}  // namespace
}  // namespace trigrasp
