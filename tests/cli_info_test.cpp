// `trigrasp info` through the built command (TRIGRASP_CLI).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"

namespace {

namespace fs = std::filesystem;

using trigrasp::testing_cli::CliRun;
using trigrasp::testing_cli::Slurp;
using trigrasp::testing_cli::TempDir;

CliRun Trigrasp(const std::string& dir, const std::string& args) {
  return trigrasp::testing_cli::RunTrigrasp(dir, args);
}

const char* kCube =
    "OFF\n8 6 0\n"
    "-1 -1 -1\n1 -1 -1\n-1 1 -1\n1 1 -1\n-1 -1 1\n1 -1 1\n-1 1 1\n1 1 1\n"
    "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";

// The cube scaled by 10^e: lengths scale, area and volume too while they fit in a double, and
// beyond that they are null and named in out_of_range (they were null or NaN with no word, and
// the mesh was refused as degenerate from 1e200 and below 1e-100).
TEST(CliInfo, ScaledMeshesSayWhatIsOutOfRange) {
  const std::string dir = TempDir();
  struct Case {
    const char* scale;
    double factor;
    std::vector<std::string> out_of_range;
  } cases[] = {{"1e-300", 1e-300, {"area", "volume"}},
               {"1e-120", 1e-120, {"volume"}},
               {"1e100", 1e100, {}},
               {"1e120", 1e120, {"volume"}},
               {"1e200", 1e200, {"area", "volume"}}};
  for (const Case& c : cases) {
    std::string text = "OFF\n8 6 0\n";
    for (int v = 0; v < 8; ++v)
      for (int k = 0; k < 3; ++k)
        text += std::string((v >> k) & 1 ? "" : "-") + "1" + std::string(c.scale).substr(1) +
                (k < 2 ? " " : "\n");
    text += "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
    const std::string path = dir + "/cube" + c.scale + ".off";
    std::ofstream(path) << text;
    const CliRun run = Trigrasp(dir, "info '" + path + "'");
    ASSERT_EQ(run.exit_code, 0) << c.scale << ": " << run.err;
    const nlohmann::json j = nlohmann::json::parse(run.out);
    EXPECT_NEAR(j["max_radius"].get<double>() / c.factor, std::sqrt(3.0), 1e-12) << c.scale;
    EXPECT_NEAR(j["bbox"]["max"][0].get<double>() / c.factor, 1.0, 1e-15);
    if (c.out_of_range.empty()) {
      EXPECT_FALSE(j.contains("out_of_range"));
      EXPECT_NEAR(j["area"].get<double>() / (c.factor * c.factor), 24.0, 1e-9);
    } else {
      EXPECT_EQ(j["out_of_range"].get<std::vector<std::string>>(), c.out_of_range) << c.scale;
      for (const std::string& name : c.out_of_range) EXPECT_TRUE(j[name].is_null());
    }
  }
}

TEST(CliInfo, PrintsTheMeshAsJson) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/cube.off") << kCube;
  const CliRun run = Trigrasp(dir, "info '" + dir + "/cube.off'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["vertices"], 8);
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_EQ(j["closed"], true);
  EXPECT_EQ(j["boundary_edges"], 0);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["non_manifold_edges"], 0);
  EXPECT_EQ(j["non_manifold_vertices"], 0);
  EXPECT_EQ(j["degenerate_faces"], 0);
  EXPECT_NEAR(j["area"].get<double>(), 24.0, 1e-12);
  EXPECT_NEAR(j["volume"].get<double>(), 8.0, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(j["center_of_mass"][k].get<double>(), 0.0, 1e-14);
    EXPECT_EQ(j["bbox"]["min"][k], -1.0);
    EXPECT_EQ(j["bbox"]["max"][k], 1.0);
  }
  EXPECT_NEAR(j["max_radius"].get<double>(), std::sqrt(3.0), 1e-14);
  EXPECT_FALSE(j.contains("patches"));
}

TEST(CliInfo, CountsPatchesFromTheSideFile) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/cube.off") << kCube;
  std::ofstream(dir + "/cube.patches.json")
      << R"({"patches": [{"name": "a"}, {"name": "b"}], "face_patch": [0, 0, 1, 1, 0, 1]})";
  const CliRun run = Trigrasp(dir, "info '" + dir + "/cube.off'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(nlohmann::json::parse(run.out)["patches"], 2);
}

TEST(CliInfo, OpenMeshHasNullVolume) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/sheet.obj") << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  const CliRun run = Trigrasp(dir, "info '" + dir + "/sheet.obj'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j["volume"].is_null());
  EXPECT_EQ(j["closed"], false);
  EXPECT_EQ(j["boundary_edges"], 4);
}

TEST(CliInfo, BadFileGivesOneErrorLineAndExitCode2) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/bad.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n";
  CliRun run = Trigrasp(dir, "info '" + dir + "/bad.off'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(run.err, "trigrasp: error: " + dir +
                         "/bad.off: face 0 has vertex index 7 out of range (3 vertices)\n");
  run = Trigrasp(dir, "info '" + dir + "/missing.stl'");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: " + dir + "/missing.stl: cannot open file\n");
  run = Trigrasp(dir, "info");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, ::testing::StartsWith("trigrasp: error: info: expected one mesh file"));
}

TEST(CliInfo, HelpExplainsTheFields) {
  const std::string dir = TempDir();
  const CliRun run = Trigrasp(dir, "info --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_THAT(run.out, ::testing::HasSubstr("usage: trigrasp info MESH"));
  EXPECT_THAT(run.out, ::testing::HasSubstr("center_of_mass"));
}

}  // namespace
