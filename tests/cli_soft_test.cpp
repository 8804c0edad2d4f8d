// `--contact soft`, `--torsion` and `--min-mu` through the command line: plan, sample and
// quality, their records and their refusals.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_run.h"
#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/grasp_quality.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/mesh/surface_point.h"

namespace trigrasp {
namespace {

using testing_cli::CliRun;
using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

const std::string kCube = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";

nlohmann::json Plan(const std::string& args) {
  const CliRun run = RunTrigrasp(TempDir(), "plan '" + kCube + "' --K 30 --restarts 3 " + args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

// The contacts of a plan record on its mesh.
std::vector<Contact> ContactsOf(const nlohmann::json& record, const TriangleMesh& mesh) {
  std::vector<Contact> contacts;
  for (const auto& c : record["contacts"]) {
    SurfacePoint p;
    p.face = c["face"];
    p.alpha1 = c["bary"][0];
    p.alpha2 = c["bary"][1];
    contacts.push_back(ContactAt(mesh, p));
  }
  return contacts;
}

// The paper's point contacts cannot hold an object with two fingers; soft fingers can.
TEST(CliSoft, TwoSoftFingersCloseWhereTwoHardOnesCannot) {
  const nlohmann::json hard = Plan("--fingers 2");
  EXPECT_FALSE(hard["force_closure"]);
  EXPECT_FALSE(hard["settings"].contains("contact"));  // hard records keep their bytes
  const nlohmann::json soft = Plan("--fingers 2 --contact soft");
  EXPECT_TRUE(soft["force_closure"]);
  EXPECT_EQ(soft["settings"]["contact"], "soft");
  EXPECT_EQ(soft["settings"]["torsion"], "0.05rho");
  // Its Q is the library's for the soft model with gamma = 0.05 rho.
  const TriangleMesh mesh = LoadMesh(kCube);
  GraspModel model = MeshGraspModel(mesh, 0.5, 8);
  model.contact = ContactType::kSoft;
  model.torsion = 0.05 * model.torque_scale;
  EXPECT_EQ(GraspQuality(ContactsOf(soft, mesh), model, Metric::kL1, Evaluator::kFast).q,
            soft["q"]);
  // The two contacts face each other: opposite normals.
  const Eigen::Vector3d n0(soft["contacts"][0]["n"][0], soft["contacts"][0]["n"][1],
                           soft["contacts"][0]["n"][2]);
  const Eigen::Vector3d n1(soft["contacts"][1]["n"][0], soft["contacts"][1]["n"][1],
                           soft["contacts"][1]["n"][2]);
  EXPECT_NEAR(n0.dot(n1), -1.0, 1e-12);
  // A torsion given in mesh units, and as a multiple of rho, is the same model.
  const double rho = model.torque_scale;
  char text[64];
  std::snprintf(text, sizeof text, "%.17g", 0.05 * rho);
  EXPECT_EQ(Plan(std::string("--fingers 2 --contact soft --torsion ") + text)["q"], soft["q"]);
}

TEST(CliSoft, MinMuIsTheThresholdOfTheGraspFound) {
  const nlohmann::json r = Plan("--min-mu");
  ASSERT_TRUE(r["min_mu"].is_number());
  const double min_mu = r["min_mu"];
  EXPECT_GT(min_mu, 0.0);
  EXPECT_LE(min_mu, 0.5 + 1e-4);  // the grasp closes at the planning mu
  const TriangleMesh mesh = LoadMesh(kCube);
  const std::vector<Contact> contacts = ContactsOf(r, mesh);
  GraspModel model = MeshGraspModel(mesh, min_mu, 8);
  EXPECT_GT(GraspQuality(contacts, model, Metric::kL1, Evaluator::kFast).q, 0.0);
  model.mu = min_mu - 2e-4;
  EXPECT_LE(GraspQuality(contacts, model, Metric::kL1, Evaluator::kFast).q, 0.0);
  // Two hard fingers: no mu closes them, said as null.
  EXPECT_TRUE(Plan("--fingers 2 --min-mu")["min_mu"].is_null());
  const CliRun sample =
      RunTrigrasp(TempDir(), "sample '" + kCube + "' --evaluations 50 --contact soft --min-mu");
  EXPECT_EQ(sample.exit_code, 0) << sample.err;
  EXPECT_TRUE(nlohmann::json::parse(sample.out).contains("min_mu"));
}

TEST(CliSoft, QualityLinesTakeTheContactModelAndGetMinMu) {
  const std::string dir = TempDir();
  // The antipodal pair at the centres of the cube's x faces (faces 0 and 2 of the generated
  // cube are not known here: contacts by position and normal, torques about the origin, rho 1).
  const std::string line =
      R"({"contacts": [{"p": [1, 0, 0], "n": [1, 0, 0]}, {"p": [-1, 0, 0], "n": [-1, 0, 0]}]})";
  { std::ofstream(dir + "/pair.jsonl") << line << "\n"; }
  const auto run = [&](const std::string& flags) {
    const CliRun r = RunTrigrasp(dir, "quality " + flags + " '" + dir + "/pair.jsonl'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  EXPECT_FALSE(run("")["force_closure"]);
  const nlohmann::json soft = run("--contact soft --torsion 0.1 --min-mu");
  EXPECT_TRUE(soft["force_closure"]);
  GraspModel model;
  model.contact = ContactType::kSoft;
  model.torsion = 0.1;
  const std::vector<Contact> pair = {{Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 0, 0)},
                                     {Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
  EXPECT_EQ(soft["q"], GraspQuality(pair, model, Metric::kL1, Evaluator::kFast).q);
  EXPECT_EQ(soft["min_mu"], MinimumFriction(pair, model, Metric::kL1, Evaluator::kFast));
  EXPECT_TRUE(run("--min-mu")["min_mu"].is_null());
  EXPECT_EQ(run("--contact soft --torsion 0.1rho")["q"], soft["q"]);  // rho = 1 here
}

TEST(CliSoft, BadContactOptionsAreRefused) {
  const std::string dir = TempDir();
  struct Case {
    std::string args, message;
  } cases[] = {
      {"plan '" + kCube + "' --contact firm",
       "trigrasp: error: --contact: unknown contact type 'firm' (expected hard or soft)\n"},
      {"plan '" + kCube + "' --torsion 0.01",
       "trigrasp: error: --torsion: applies to soft contacts only (--contact soft)\n"},
      {"plan '" + kCube + "' --contact soft --torsion abc",
       "trigrasp: error: --torsion: expected a length or a multiple of rho like 0.05rho, got "
       "'abc'\n"},
      {"plan '" + kCube + "' --contact soft --torsion -1",
       "trigrasp: error: --torsion: torsion must be > 0 and at most 1000000 times the torque "
       "scale 0.04330127018922194, got -1\n"},
      {"quality --torsion 0.1 /dev/null",
       "trigrasp: error: --torsion: applies to soft contacts only (--contact soft)\n"},
      {"smooth '" + kCube + "' --contact soft", ""},
  };
  for (const Case& c : cases) {
    const CliRun run = RunTrigrasp(dir, c.args);
    EXPECT_EQ(run.exit_code, 2) << c.args;
    if (!c.message.empty()) {
      EXPECT_EQ(run.err, c.message) << c.args;
    }
  }
}

}  // namespace
}  // namespace trigrasp
