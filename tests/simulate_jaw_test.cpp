// `trigrasp simulate` with the jaw: plan-jaw's grasp of the cube held by the jaw's boxes through
// the lift and the shake, dropped with too small a grip or too little friction, not held when
// the jaw closes on nothing; the boxes where the record's pose puts them; the same records on one
// and two threads.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "app/simulate.h"
#include "app/simulate_physics.h"
#include "tests/cli_run.h"
#include "trigrasp/error.h"
#include "trigrasp/mesh/load_mesh.h"

namespace trigrasp::app {
namespace {

const std::string kCube = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";

// plan-jaw's grasp of the cube across two opposite faces (its record, as the command wrote it).
nlohmann::json CubeJawRecord(const std::string& dir, int seed) {
  const std::string out = dir + "/jaw" + std::to_string(seed) + ".json";
  const auto run =
      testing_cli::RunTrigrasp(dir, "plan-jaw '" + kCube + "' --max-width 0.08 --seed " +
                                        std::to_string(seed) + " --out '" + out + "'");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(testing_cli::Slurp(out));
}

std::string Write(const std::string& dir, const std::string& name,
                  const std::vector<nlohmann::json>& records) {
  const std::string path = dir + "/" + name;
  std::ofstream out(path);
  for (const nlohmann::json& r : records) out << r.dump() << "\n";
  return path;
}

SimulateSetup Fast() {
  SimulateSetup setup;
  setup.physics.directions = 4;
  setup.physics.bisections = 4;
  setup.threads = 1;
  return setup;
}

nlohmann::json SimulateOne(const std::string& dir, const nlohmann::json& record,
                           const SimulateSetup& setup) {
  const SimulateOutput out = RunSimulate(kCube, Write(dir, "one.json", {record}), setup);
  EXPECT_TRUE(out.single);
  return out.records.at(0);
}

Eigen::Matrix4d Pose(const nlohmann::json& record) {
  Eigen::Matrix4d pose;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) pose(r, c) = record["pose"][r][c].get<double>();
  }
  return pose;
}

class SimulateJaw : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The suite's own folder (testing_cli::TempDir names a test case's).
    dir_ = new std::string(::testing::TempDir() + "/trigrasp_SimulateJaw_" +
                           std::to_string(::getpid()));
    std::filesystem::create_directories(*dir_);
    record_ = new nlohmann::json(CubeJawRecord(*dir_, 1));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete record_;
    delete dir_;
  }
  static std::string* dir_;
  static nlohmann::json* record_;
};
std::string* SimulateJaw::dir_ = nullptr;
nlohmann::json* SimulateJaw::record_ = nullptr;

TEST_F(SimulateJaw, PlanJawsCubeGraspAcrossOppositeFacesHoldsTheLiftAndTheShake) {
  const nlohmann::json& plan = *record_;
  // Across two opposite faces: the contacts' normals opposed, 0.05 m apart.
  const Eigen::Vector3d n0(plan["contacts"][0]["n"][0], plan["contacts"][0]["n"][1],
                           plan["contacts"][0]["n"][2]);
  const Eigen::Vector3d n1(plan["contacts"][1]["n"][0], plan["contacts"][1]["n"][1],
                           plan["contacts"][1]["n"][2]);
  ASSERT_NEAR(n0.dot(n1), -1.0, 1e-9);
  ASSERT_NEAR(plan["width"].get<double>(), 0.05, 1e-4);
  const nlohmann::json r = SimulateOne(*dir_, plan, Fast());
  EXPECT_EQ(r["gripper"], "jaw");
  EXPECT_TRUE(r["held"].get<bool>()) << r.dump();
  EXPECT_TRUE(r["failed"].is_null());
  EXPECT_TRUE(r["lift_held"].get<bool>());
  EXPECT_TRUE(r["shake_held"].get<bool>());
  EXPECT_EQ(r["gravity_held"].size(), 6u);
  EXPECT_TRUE(r["fingertip_radius"].is_null());
  // The default grip: 5 weights shared by the two fingers.
  EXPECT_NEAR(r["grip"].get<double>(), 5.0 * 500.0 * 1.25e-4 * 9.81 / 2.0, 1e-12);
  ASSERT_EQ(r["contacts"].size(), 2u);
  for (const nlohmann::json& c : r["contacts"]) {
    EXPECT_TRUE(c["touching"].get<bool>());
    EXPECT_LT(c["normal_angle"].get<double>(), 0.02);  // the finger's face flat on the cube's
  }
  EXPECT_EQ(r["prisms"], 12);  // every face lies within the boxes' reach
  EXPECT_FALSE(r["penetration_warning"].get<bool>());
}

TEST_F(SimulateJaw, TooSmallAGripOrTooLittleFrictionDropsIt) {
  // Each finger's friction holds mu N: two of them hold the weight 0.613 N only while the grip
  // N is above 0.613 N at mu = 0.5; the lift and the shake accelerate it more.
  SimulateSetup setup = Fast();
  setup.physics.directions = 0;
  setup.physics.grip = 0.3;
  nlohmann::json r = SimulateOne(*dir_, *record_, setup);
  EXPECT_FALSE(r["held"].get<bool>());
  EXPECT_FALSE(r["lift_held"].get<bool>()) << r.dump();
  EXPECT_FALSE(r["shake_held"].get<bool>());
  // The same grip holds under gravity along the closing axis: the coupled fingers hold that.
  const Eigen::Matrix4d pose = Pose(*record_);
  Eigen::Index axis;
  pose.block<3, 1>(0, 0).cwiseAbs().maxCoeff(&axis);
  const std::string name = std::string("xyz").substr(axis, 1);
  const auto& held = r["gravity_held"];
  EXPECT_NE(std::find(held.begin(), held.end(), "+" + name), held.end()) << r.dump();
  EXPECT_NE(std::find(held.begin(), held.end(), "-" + name), held.end()) << r.dump();

  nlohmann::json slippery = *record_;
  slippery["settings"]["mu"] = 0.02;
  r = SimulateOne(*dir_, slippery, Fast());
  EXPECT_FALSE(r["held"].get<bool>());
  EXPECT_FALSE(r["lift_held"].get<bool>()) << r.dump();
}

TEST_F(SimulateJaw, AJawClosedOnNothingIsNotHeld) {
  // The gripper moved back along its approach by 0.1 m: its fingers, 0.04 m deep, close on air.
  nlohmann::json miss = *record_;
  const Eigen::Matrix4d pose = Pose(miss);
  for (int r = 0; r < 3; ++r) miss["pose"][r][3] = pose(r, 3) - 0.1 * pose(r, 2);
  const nlohmann::json r = SimulateOne(*dir_, miss, Fast());
  EXPECT_EQ(r["gripper"], "jaw");
  EXPECT_FALSE(r["held"].get<bool>());
  EXPECT_EQ(r["failed"], "contact");
  EXPECT_FALSE(r["lift_held"].get<bool>());
  EXPECT_FALSE(r["shake_held"].get<bool>());
  for (const nlohmann::json& c : r["contacts"]) EXPECT_FALSE(c["touching"].get<bool>());
}

TEST_F(SimulateJaw, TheBoxesLieWhereThePoseTimesTheirOffsetsPutsThem) {
  const nlohmann::json& s = (*record_)["settings"]["jaw"];
  const double w = s["max_width"], ft = s["finger_thickness"], fw = s["finger_width"];
  const double fd = s["finger_depth"], pl = s["palm_length"], pw = s["palm_width"];
  const double pd = s["palm_depth"];
  // docs/formats.md's offsets in the gripper frame: the open fingers' centres at -+(w/2 + ft/2)
  // on x, the palm's at -(fd/2 + pd/2) on z, half as long as the larger of pl and the fingers'
  // outer span.
  const std::vector<Eigen::Vector3d> centres = {Eigen::Vector3d(-(w / 2 + ft / 2), 0, 0),
                                                Eigen::Vector3d(w / 2 + ft / 2, 0, 0),
                                                Eigen::Vector3d(0, 0, -(fd / 2 + pd / 2))};
  const std::vector<Eigen::Vector3d> halves = {
      Eigen::Vector3d(ft / 2, fw / 2, fd / 2), Eigen::Vector3d(ft / 2, fw / 2, fd / 2),
      Eigen::Vector3d(std::max(pl, w + 2 * ft) / 2, pw / 2, pd / 2)};
  // The same record turned and moved, so that the pose is no near-identity.
  nlohmann::json record = *record_;
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix4d pose0 = Pose(record);
  Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
  pose.topLeftCorner<3, 3>() = turn * pose0.topLeftCorner<3, 3>();
  pose.topRightCorner<3, 1>() = pose0.topRightCorner<3, 1>() + Eigen::Vector3d(0.3, -0.2, 0.1);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) record["pose"][r][c] = pose(r, c);
  }
  for (const Eigen::Matrix4d& p : {pose0, pose}) {
    const TriangleMesh cube = LoadMesh(kCube);
    const PhysicsScene scene(cube, PhysicsOptions());
    GraspToSimulate g;
    g.contacts = {{Eigen::Vector3d(0, -0.025, 0), -Eigen::Vector3d::UnitY()},
                  {Eigen::Vector3d(0, 0.025, 0), Eigen::Vector3d::UnitY()}};
    JawToSimulate jaw;
    jaw.pose = p;
    jaw.jaw.max_width = w;
    jaw.jaw.finger_thickness = ft;
    jaw.jaw.finger_width = fw;
    jaw.jaw.finger_depth = fd;
    jaw.jaw.palm_length = pl;
    jaw.jaw.palm_width = pw;
    jaw.jaw.palm_depth = pd;
    g.jaw = jaw;
    const std::vector<GeomPose> geoms = scene.GeomPoses(g, {"finger0_box", "finger1_box", "palm"});
    ASSERT_EQ(geoms.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d expected = (p * centres[k].homogeneous()).head<3>();
      EXPECT_LT((geoms[k].position - expected).norm(), 1e-12) << k;
      EXPECT_LT((geoms[k].rotation - p.topLeftCorner<3, 3>()).norm(), 1e-12) << k;
      EXPECT_LT((geoms[k].half_size - halves[k]).norm(), 1e-15) << k;
    }
  }
}

TEST_F(SimulateJaw, RecordsAreTheSameOnOneAndTwoThreadsAndAgain) {
  const std::string path = Write(*dir_, "two.jsonl", {*record_, CubeJawRecord(*dir_, 2), *record_});
  SimulateSetup setup = Fast();
  setup.physics.directions = 2;
  const SimulateOutput one = RunSimulate(kCube, path, setup);
  setup.threads = 2;
  const SimulateOutput two = RunSimulate(kCube, path, setup);
  ASSERT_EQ(one.records.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    nlohmann::json a = one.records[i], b = two.records[i];
    a.erase("seconds");
    b.erase("seconds");
    EXPECT_EQ(a, b) << i;
    EXPECT_EQ(a["gripper"], "jaw");
  }
  nlohmann::json first = one.records[0], third = one.records[2];
  first.erase("seconds");
  third.erase("seconds");
  first.erase("grasp");
  third.erase("grasp");
  EXPECT_EQ(first, third);
}

TEST_F(SimulateJaw, TheGripperChoice) {
  SimulateSetup setup = Fast();
  setup.physics.directions = 0;
  setup.gripper = GripperChoice::kFingertips;
  const nlohmann::json r = SimulateOne(*dir_, *record_, setup);
  EXPECT_EQ(r["gripper"], "fingertips");
  EXPECT_TRUE(r["lift_held"].is_null());
  EXPECT_GT(r["fingertip_radius"].get<double>(), 0.0);
  // A record of plan has no jaw to take.
  nlohmann::json plan = *record_;
  plan.erase("pose");
  setup.gripper = GripperChoice::kJaw;
  try {
    SimulateOne(*dir_, plan, setup);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), *dir_ +
                                         "/one.json: --gripper jaw needs a record of plan-jaw "
                                         "(its \"pose\" and settings' \"jaw\")");
  }
  setup.gripper = GripperChoice::kAuto;
  EXPECT_EQ(SimulateOne(*dir_, plan, setup)["gripper"], "fingertips");
  // A jaw planned with a gripper mesh is not the boxes': fingertips hold it, or --gripper jaw
  // says why not.
  nlohmann::json meshed = *record_;
  meshed["settings"]["jaw"]["gripper_mesh"] = {{"vertices", 8}, {"faces", 12}};
  EXPECT_EQ(SimulateOne(*dir_, meshed, setup)["gripper"], "fingertips");
  setup.gripper = GripperChoice::kJaw;
  try {
    SimulateOne(*dir_, meshed, setup);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              *dir_ +
                  "/one.json: --gripper jaw holds a grasp by the jaw's boxes, and this one "
                  "was planned with a gripper mesh (--gripper-mesh); use --gripper fingertips");
  }
  setup.gripper = GripperChoice::kAuto;
  // A record of plan-jaw that found no pair is the jaw's, and holds nothing.
  nlohmann::json none = *record_;
  none["contacts"] = nlohmann::json::array();
  none["pose"] = nullptr;
  const nlohmann::json r_none = SimulateOne(*dir_, none, setup);
  EXPECT_EQ(r_none["gripper"], "jaw");
  EXPECT_FALSE(r_none["held"].get<bool>());
  EXPECT_EQ(r_none["failed"], "no_contacts");
}

}  // namespace
}  // namespace trigrasp::app
