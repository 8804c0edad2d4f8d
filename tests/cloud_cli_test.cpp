// `trigrasp plan-cloud` end to end: the record it writes and the errors it gives.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cstdio>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include <cmath>

namespace {

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

std::filesystem::path Dir() {
  // One folder per process (ctest runs the test cases of this file in parallel), removed when the
  // process ends.
  static const struct Folder {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("trigrasp_cloud_cli_test_" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } folder;
  return folder.path;
}

CliRun Cli(const std::string& args) {
  const std::string err_path = (Dir() / "stderr.txt").string();
  const std::string cmd = std::string(TRIGRASP_CLI) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

// An octahedron: a closed mesh with 8 faces, small enough to sample in a test.
std::string Octahedron() {
  const std::string path = (Dir() / "octahedron.off").string();
  std::ofstream(path) << "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
                         "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  return path;
}

TEST(PlanCloudCli, FromMeshWritesBeliefTruthAndNormalError) {
  const CliRun r = Cli("plan-cloud --from-mesh " + Octahedron() +
                       " --points 1500 --noise 0.002 --K 20 --restarts 2 --seed 3 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["planner"], "plan-cloud");
  EXPECT_EQ(j["points"], 1500);
  EXPECT_EQ(j["q"], j["q_belief"]);
  EXPECT_TRUE(j["q_true"].is_number());
  ASSERT_EQ(j["contacts"].size(), 4u);
  for (const auto& c : j["contacts"]) {
    EXPECT_TRUE(c["point"].is_number_integer());
    EXPECT_TRUE(c["true"]["face"].is_number_integer());
  }
  const auto& e = j["normal_error"];
  // 10.35 measured: at 1500 points a third of the samples are within a neighbourhood of one of
  // the 12 edges, where the fitted plane blends two faces 70.5 degrees apart.
  EXPECT_LT(e["mean_deg"].get<double>(), 15.0);
  EXPECT_EQ(e["flipped_fraction"].get<double>(), 0.0);
  EXPECT_EQ(j["settings"]["torque_origin"], "mesh");
  EXPECT_EQ(j["seed"], 3);
  EXPECT_EQ(j["points_visited"].size(), 4u);

  // The same seed gives the same record with another thread count (seconds aside).
  const CliRun again = Cli("plan-cloud --from-mesh " + Octahedron() +
                           " --points 1500 --noise 0.002 --K 20 --restarts 2 --seed 3 --threads 2");
  ASSERT_EQ(again.code, 0) << again.err;
  auto k = nlohmann::json::parse(again.out);
  EXPECT_EQ(k["q_true"], j["q_true"]);
  EXPECT_EQ(k["contacts"], j["contacts"]);
}

// The episode's bounds are the mesh planner's: an evaluation bound ends restarts the same on 1 and
// 2 threads; a time limit that passes in the K phase leaves no grasp, said in the record.
TEST(PlanCloudCli, TheBoundsEndAnEpisodeWithTheirTermination) {
  const std::string common = "plan-cloud --from-mesh " + Octahedron() +
                             " --points 1500 --K 30 --restarts 4 --seed 4 --max-evaluations 60";
  const CliRun one = Cli(common + " --threads 1"), two = Cli(common + " --threads 2");
  ASSERT_EQ(one.code, 0) << one.err;
  ASSERT_EQ(two.code, 0) << two.err;
  const auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  EXPECT_EQ(a["termination"], "evaluation_limit");
  EXPECT_LE(a["evaluations"].get<long>(), 60);
  EXPECT_EQ(a["contacts"], b["contacts"]);
  EXPECT_EQ(a["evaluations"], b["evaluations"]);
  EXPECT_EQ(a["settings"]["max_evaluations"], 60);
  const CliRun late = Cli("plan-cloud --from-mesh " + Octahedron() +
                          " --points 1500 --K 100000000 --restarts 2 --time-limit 0.2");
  ASSERT_EQ(late.code, 0) << late.err;
  const auto c = nlohmann::json::parse(late.out);
  EXPECT_EQ(c["termination"], "time_limit");
  EXPECT_TRUE(c["contacts"].empty());
  EXPECT_TRUE(c["q"].is_null());
  EXPECT_TRUE(c["q_true"].is_null());
}

TEST(PlanCloudCli, FileCloudWithoutAMeshUsesTheCentroid) {
  const std::string cloud = (Dir() / "octa_cloud.ply").string();
  std::ofstream out(cloud);
  out << "ply\nformat ascii 1.0\nelement vertex 600\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n";
  // A sphere of radius 2 about (5, 0, 0) on a Fibonacci lattice.
  for (int i = 0; i < 600; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / 600.0, r = std::sqrt(1.0 - z * z);
    const double phi = i * 2.399963229728653;
    out << 5 + 2 * r * std::cos(phi) << " " << 2 * r * std::sin(phi) << " " << 2 * z << "\n";
  }
  out.close();
  const CliRun r = Cli("plan-cloud " + cloud + " --K 20 --restarts 2 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["q_true"].is_null());
  EXPECT_TRUE(j["normal_error"].is_null());
  EXPECT_EQ(j["settings"]["torque_origin"], "cloud");
  EXPECT_NEAR(j["settings"]["torque"]["origin"][0].get<double>(), 5.0, 1e-3);
  EXPECT_NEAR(j["settings"]["torque"]["scale"].get<double>(), 2.0, 1e-3);
  EXPECT_GT(j["q"].get<double>(), 0.0);

  const CliRun with_mesh =
      Cli("plan-cloud " + cloud + " --mesh " + Octahedron() + " --K 5 --restarts 1 --threads 1");
  ASSERT_EQ(with_mesh.code, 0) << with_mesh.err;
  EXPECT_TRUE(nlohmann::json::parse(with_mesh.out)["q_true"].is_number());
}

TEST(PlanCloudCli, TooFewPointsForTheNeighbourhood) {
  const std::string path = (Dir() / "ten.pcd").string();
  std::ofstream out(path);
  out << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 10\nHEIGHT 1\n"
         "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA ascii\n";
  for (int i = 0; i < 10; ++i) out << i << " " << i * i << " " << (i % 3) << "\n";
  out.close();
  const CliRun r = Cli("plan-cloud " + path);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "trigrasp: error: " + path +
                       ": 10 points, fewer than the 16 neighbours a normal is fitted to (k 16)\n");
  const CliRun nan = Cli("plan-cloud " + (Dir() / "missing.pcd").string());
  EXPECT_EQ(nan.code, 2);
  EXPECT_EQ(nan.err,
            "trigrasp: error: " + (Dir() / "missing.pcd").string() + ": cannot open file\n");
}

TEST(PlanCloudCli, OptionErrors) {
  EXPECT_THAT(Cli("plan-cloud").err, ::testing::HasSubstr("expected one CLOUD argument"));
  EXPECT_EQ(Cli("plan-cloud x.pcd --k 8 --radius 0.1").err,
            "trigrasp: error: --k and --radius: give one neighbourhood, not both\n");
  EXPECT_EQ(Cli("plan-cloud x.pcd --noise 0.1").err,
            "trigrasp: error: --noise: only with --from-mesh\n");
}

// The cloud options' own messages name their fields; the command adds the flag. Each is reported
// before the mesh (which does not exist here) is read.
TEST(PlanCloudCli, ALibraryMessageGetsTheFlagOfItsField) {
  const std::string mesh = (Dir() / "missing.off").string();
  struct Case {
    std::string args, err;
  } cases[] = {
      {"--points 0", "--points: points must be at least 1, got 0"},
      {"--noise -0.5",
       "--noise: noise must be in [0, 10] (times the bounding-box diagonal), got -0.5"},
      // 1e40 once aborted inside PCL, 1e20 gave another cause.
      {"--noise 1e40",
       "--noise: noise must be in [0, 10] (times the bounding-box diagonal), got 1e+40"},
      {"--noise 1e20",
       "--noise: noise must be in [0, 10] (times the bounding-box diagonal), got 1e+20"},
      {"--k 2", "--k: k must be at least 3 (a plane through the neighbours), got 2"},
      {"--radius -1", "--radius: radius must be finite and >= 0 (0: the k nearest points), got -1"},
      {"--orient-k 0", "--orient-k: orient_k must be at least 1, got 0"},
      {"--step-radius 0", "--step-radius: step_radius must be finite and > 0, got 0"},
      {"--fingers 1", "--fingers: fingers must be at least 2, got 1"},
      {"--points x", "--points: expected an integer, got 'x'"},
  };
  for (const Case& c : cases) {
    const CliRun r = Cli("plan-cloud --from-mesh " + mesh + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.err, "trigrasp: error: " + c.err + "\n");
  }
}

// `trigrasp plan-cloud` runs the executable trigrasp-plan-cloud beside trigrasp, arguments as
// given.
TEST(PlanCloudCli, TrigraspDispatchesToItsOwnExecutable) {
  const CliRun help = Cli("plan-cloud --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_THAT(help.out,
              ::testing::StartsWith("usage: trigrasp plan-cloud (CLOUD | --from-mesh MESH)"));
  EXPECT_THAT(help.out, ::testing::HasSubstr("\nThe cloud:\n  --from-mesh MESH        sample"));
  EXPECT_THAT(help.out,
              ::testing::HasSubstr("\nThe planner:\n  --fingers N             contacts n"));
  EXPECT_EQ(help.err, "");
  // An argument with a space reaches it as one argument.
  const std::string spaced = (Dir() / "a cloud.pcd").string();
  const CliRun missing = Cli("plan-cloud '" + spaced + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(missing.err, "trigrasp: error: " + spaced + ": cannot open file\n");
}

}  // namespace
