// `trigrasp quality` end to end: the built command on JSON Lines files in a temporary folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/mesh/load_mesh.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::vector<std::string> lines;  // stdout
  std::string err;
};

class CliQuality : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("trigrasp_cli_quality_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // Runs `trigrasp quality ARGS < stdin_file`.
  CliRun RunQuality(const std::string& args, const std::string& stdin_text = "") {
    const std::string in = Write("stdin.jsonl", stdin_text);
    const std::string out = (dir_ / "stdout.txt").string();
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string command = std::string(TRIGRASP_CLI) + " quality " + args + " < '" + in +
                                "' > '" + out + "' 2> '" + err + "'";
    const int status = std::system(command.c_str());
    CliRun run;
    run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream o(out);
    for (std::string line; std::getline(o, line);) run.lines.push_back(line);
    std::stringstream e;
    e << std::ifstream(err).rdbuf();
    run.err = e.str();
    return run;
  }

  fs::path dir_;
};

const char* const kCrossPolytope =
    R"({"wrenches": [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],[0,0,0,0,1,0],)"
    R"([0,0,0,0,0,1],[-1,0,0,0,0,0],[0,-1,0,0,0,0],[0,0,-1,0,0,0],[0,0,0,-1,0,0],)"
    R"([0,0,0,0,-1,0],[0,0,0,0,0,-1]]})";

// Four contacts on the unit sphere (outward normal = position): a force-closure grasp.
const char* const kSphereContacts =
    R"({"contacts": [{"p": [1,0,0], "n": [1,0,0]}, {"p": [-1,0,0], "n": [-1,0,0]},)"
    R"( {"p": [0,0.6,0.8], "n": [0,0.6,0.8]}, {"p": [0,-0.8,-0.6], "n": [0,-0.8,-0.6]}],)"
    R"( "mu": 0.5, "cone_edges": 6, "torque_origin": [0,0,0], "torque_scale": 1.0})";

std::vector<Contact> SphereContacts() {
  std::vector<Contact> c(4);
  c[0].p = c[0].n_out = Eigen::Vector3d(1, 0, 0);
  c[1].p = c[1].n_out = Eigen::Vector3d(-1, 0, 0);
  c[2].p = c[2].n_out = Eigen::Vector3d(0, 0.6, 0.8);
  c[3].p = c[3].n_out = Eigen::Vector3d(0, -0.8, -0.6);
  return c;
}

TEST_F(CliQuality, WrenchesLineGivesTheAnalyticValue) {
  const CliRun run = RunQuality("--evaluator qhull -", std::string(kCrossPolytope) + "\n");
  EXPECT_EQ(run.code, 0) << run.err;
  ASSERT_EQ(run.lines.size(), 1u);
  const json out = json::parse(run.lines[0]);
  EXPECT_NEAR(out["q"].get<double>(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_EQ(out["force_closure"], true);
  EXPECT_EQ(out["evaluator"], "qhull");
  EXPECT_EQ(out["metric"], "l1");
  EXPECT_EQ(out["facet"]["normal"].size(), 6u);
  EXPECT_NEAR(out["facet"]["offset"].get<double>(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(CliQuality, ContactsLineMatchesTheLibraryToFullPrecision) {
  const std::string file = Write("grasps.jsonl", std::string(kSphereContacts) + "\n");
  GraspModel model;
  model.mu = 0.5;
  model.cone_edges = 6;
  const Wrenches W = ContactWrenches(SphereContacts(), model);
  QualityOptions options;
  options.evaluator = Evaluator::kQhull;
  const QualityResult expected = EvaluateQuality(W, options);
  ASSERT_GT(expected.q, 0.0);

  const CliRun run = RunQuality("--evaluator qhull '" + file + "'");
  EXPECT_EQ(run.code, 0) << run.err;
  ASSERT_EQ(run.lines.size(), 1u);
  const json out = json::parse(run.lines[0]);
  EXPECT_EQ(out["q"].get<double>(), expected.q);  // printed so that it reads back exactly
  EXPECT_EQ(out["force_closure"], true);

  // The flags set mu and m when the line does not; the L-infinity metric groups by contact
  // (4^4 Minkowski points).
  const CliRun flags = RunQuality(
      "--evaluator qhull --mu 0.5 --cone-edges 4 --metric linf",
      R"({"contacts": [{"p": [1,0,0], "n": [1,0,0]}, {"p": [-1,0,0], "n": [-1,0,0]},)"
      R"( {"p": [0,0.6,0.8], "n": [0,0.6,0.8]}, {"p": [0,-0.8,-0.6], "n": [0,-0.8,-0.6]}]})"
      "\n");
  EXPECT_EQ(flags.code, 0) << flags.err;
  ASSERT_EQ(flags.lines.size(), 1u);
  options.metric = Metric::kLinf;
  options.group_size = 4;
  model.cone_edges = 4;
  EXPECT_EQ(json::parse(flags.lines[0])["q"].get<double>(),
            EvaluateQuality(ContactWrenches(SphereContacts(), model), options).q);
  EXPECT_EQ(json::parse(flags.lines[0])["metric"], "linf");
}

// A closed box [0,2] x [0,1] x [0,1], faces counter-clockwise seen from outside.
const char* const kBoxOff =
    "OFF\n8 12 0\n"
    "0 0 0\n2 0 0\n2 1 0\n0 1 0\n0 0 1\n2 0 1\n2 1 1\n0 1 1\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
    "3 2 3 7\n3 2 7 6\n3 1 2 6\n3 1 6 5\n3 0 4 7\n3 0 7 3\n";

TEST_F(CliQuality, MeshContactsUseTheMeshNormalsCentreAndRadius) {
  const std::string mesh_path = Write("box.off", kBoxOff);
  const TriangleMesh mesh = LoadMesh(mesh_path);
  const std::vector<std::pair<int, Eigen::Vector2d>> points = {
      {0, {0.2, 0.3}}, {3, {0.25, 0.25}}, {8, {0.3, 0.3}}, {11, {0.1, 0.6}}};
  std::vector<Contact> contacts;
  json line;
  for (const auto& [face, bary] : points) {
    SurfacePoint p;
    p.face = face;
    p.alpha1 = bary[0];
    p.alpha2 = bary[1];
    contacts.push_back(ContactAt(mesh, p));
    line["contacts"].push_back({{"face", face}, {"bary", {bary[0], bary[1]}}});
  }
  const Wrenches W = ContactWrenches(contacts, MeshGraspModel(mesh, 0.7, 8));
  QualityOptions options;
  options.evaluator = Evaluator::kQhull;
  const double expected = EvaluateQuality(W, options).q;

  const CliRun run = RunQuality("--evaluator qhull --mu 0.7 --mesh '" + mesh_path + "'",
                                line.dump() + "\n\n" + line.dump() + "\n");
  EXPECT_EQ(run.code, 0) << run.err;
  ASSERT_EQ(run.lines.size(), 2u) << "the blank line is skipped";
  EXPECT_EQ(json::parse(run.lines[0])["q"].get<double>(), expected);
  EXPECT_EQ(run.lines[0], run.lines[1]);
}

TEST_F(CliQuality, MalformedLinesGetAnErrorAndTheBatchGoesOn) {
  const std::string mesh_path = Write("box.off", kBoxOff);
  const std::string input = std::string(kCrossPolytope) + "\n" +                           // 1
                            "{not json\n" +                                                // 2
                            R"({"mu": 0.5})" + "\n" +                                      // 3
                            R"({"wrenches": [[1,2,3]]})" + "\n" +                          // 4
                            R"({"contacts": [{"p": [0,0,1], "n": [0,0,2]}]})" + "\n" +     // 5
                            R"({"contacts": [{"face": 12, "bary": [0.1,0.1]}]})" + "\n" +  // 6
                            R"({"contacts": [{"face": 0, "bary": [0.1]}]})" + "\n" +       // 7
                            R"({"contacts": [{"p": [0,0,1], "n": [0,0,1]}], "mu": -1})" +
                            "\n" +                  // 8
                            kCrossPolytope + "\n";  // 9
  const CliRun run = RunQuality("--evaluator qhull --mesh '" + mesh_path + "'", input);
  EXPECT_EQ(run.code, 1);
  ASSERT_EQ(run.lines.size(), 9u);
  std::vector<json> out;
  for (const std::string& l : run.lines) out.push_back(json::parse(l));
  EXPECT_NEAR(out[0]["q"].get<double>(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_THAT(out[1]["error"].get<std::string>(), HasSubstr("line 2: invalid JSON"));
  EXPECT_EQ(out[2]["error"], "line 3: expected exactly one of \"wrenches\" and \"contacts\"");
  EXPECT_EQ(out[3]["error"], "line 4: wrench 0: expected 6 numbers");
  EXPECT_EQ(out[4]["error"],
            "line 5: contact 0: contact normal must have unit length, got [0, 0, 2]");
  EXPECT_THAT(out[5]["error"].get<std::string>(), HasSubstr("line 6: contact 0: "));
  EXPECT_THAT(out[5]["error"].get<std::string>(), HasSubstr("12"));
  EXPECT_EQ(out[6]["error"], "line 7: contact 0: \"bary\": expected 2 numbers");
  EXPECT_EQ(out[7]["error"], "line 8: mu must be in [0, 100], got -1");
  EXPECT_EQ(out[8], out[0]);
  EXPECT_TRUE(run.err.empty()) << run.err;
}

// Invalid UTF-8, a NUL byte and an overlong line are bad lines like any other: the batch goes
// on (a message quoting an invalid byte once ended it with no output at all).
TEST_F(CliQuality, BadBytesAndOverlongLinesCostOnlyTheirLine) {
  const std::string input = std::string("{\"wrenches\":[[\xff]]}\n") +                      // 1
                            std::string("{\"wrenches\":[[1,\0,0]]}\n", 23) +                // 2
                            "{\"wrenches\": [" + std::string((1 << 24) + 10, ' ') + "\n" +  // 3
                            kCrossPolytope + "\n";                                          // 4
  const CliRun run = RunQuality("--evaluator qhull -", input);
  EXPECT_EQ(run.code, 1);
  ASSERT_EQ(run.lines.size(), 4u) << run.err;
  std::vector<json> out;
  for (const std::string& l : run.lines) out.push_back(json::parse(l));
  EXPECT_THAT(out[0]["error"].get<std::string>(), HasSubstr("line 1: invalid JSON"));
  EXPECT_THAT(out[1]["error"].get<std::string>(), HasSubstr("line 2: invalid JSON"));
  EXPECT_EQ(out[2]["error"], "line 3: longer than 16777216 bytes");
  EXPECT_NEAR(out[3]["q"].get<double>(), 1.0 / std::sqrt(6.0), 1e-14);
  EXPECT_TRUE(run.err.empty()) << run.err;
}

TEST_F(CliQuality, ExitCodes) {
  EXPECT_EQ(RunQuality("--evaluator qhull", std::string(kCrossPolytope) + "\n").code, 0);
  EXPECT_EQ(RunQuality("--evaluator qhull", "").code, 0);

  const CliRun face_without_mesh =
      RunQuality("", R"({"contacts": [{"face": 0, "bary": [0.1,0.1]}]})"
                     "\n");
  EXPECT_EQ(face_without_mesh.code, 1);
  ASSERT_EQ(face_without_mesh.lines.size(), 1u);
  EXPECT_EQ(json::parse(face_without_mesh.lines[0])["error"],
            "line 1: contact 0: \"face\"/\"bary\" contacts need --mesh");

  const CliRun missing = RunQuality("'" + (dir_ / "missing.jsonl").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.err, HasSubstr("trigrasp: error: "));
  EXPECT_THAT(missing.err, HasSubstr("missing.jsonl: cannot open for reading"));
  EXPECT_TRUE(missing.lines.empty());

  const CliRun metric = RunQuality("--metric l2", "");
  EXPECT_EQ(metric.code, 2);
  EXPECT_EQ(metric.err, "trigrasp: error: --metric: unknown metric 'l2' (expected l1 or linf)\n");

  const CliRun edges = RunQuality("--cone-edges 2", "");
  EXPECT_EQ(edges.code, 2);
  EXPECT_EQ(edges.err, "trigrasp: error: --cone-edges: cone_edges must be in [3, 256], got 2\n");

  EXPECT_EQ(RunQuality("--help").code, 0);
}

}  // namespace
}  // namespace trigrasp
