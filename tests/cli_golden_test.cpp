// Golden outputs: the full JSON of `trigrasp plan` and `trigrasp sample` on the five paper meshes
// for a few seeds and settings, compared field by field with tests/data/golden/*.json. Every
// number (17 significant digits) must be the same; only wall times ("seconds") are left out. The
// files were written by the code before the planner and quality layers were restructured, so
// they pin that restructuring (and any later change) to bit-identical results.
//
// After a change that is meant to alter results, regenerate them with
//   TRIGRASP_UPDATE_GOLDEN=1 ctest --test-dir build-asan -R CliGolden
// and say why in the commit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.h"

namespace trigrasp {
namespace {

using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

struct GoldenCase {
  const char* name;  // tests/data/golden/NAME.json
  const char* args;  // run in the source root, so mesh paths in the output are relative
};

const GoldenCase kCases[] = {
    {"plan_joystick_s1", "plan datasets/meshes/joystick.off --seed 1 --trace"},
    {"plan_joystick_s2", "plan datasets/meshes/joystick.off --seed 2 --threads 2"},
    {"plan_c_shape_s1", "plan datasets/meshes/c_shape.off --seed 1 --trace"},
    {"plan_c_shape_s2_noprune", "plan datasets/meshes/c_shape.off --seed 2 --no-prune"},
    {"plan_teapot_s1", "plan datasets/meshes/teapot.off --seed 1 --trace --mu 1"},
    {"plan_teapot_s2", "plan datasets/meshes/teapot.off --seed 2 --threads 2"},
    {"plan_cube_s1", "plan datasets/meshes/cube.off --seed 1 --trace"},
    {"plan_cube_s3_linf", "plan datasets/meshes/cube.off --seed 3 --metric linf --mu 0.4"},
    {"plan_sphere_s1", "plan datasets/meshes/sphere.off --seed 1 --trace"},
    {"plan_sphere_s5_3f", "plan datasets/meshes/sphere.off --seed 5 --fingers 3 --mu 1"},
    {"plan_joystick_s4_literal",
     "plan datasets/meshes/joystick.off --seed 4 --convergence literal --torque-scale unit"},
    {"plan_cube_s2_curve", "plan datasets/meshes/cube.off --seed 2 --K 20 --restarts 3 --curve"},
    {"sample_teapot_s1", "sample datasets/meshes/teapot.off --evaluations 400 --seed 1 --curve"},
    {"plan_sphere_episodes", "plan datasets/meshes/sphere.off --seed 7 --episodes 3 --K 30"},
    {"smooth_cube_s1", "smooth datasets/meshes/cube.off --seed 1 --K 20 --restarts 2 --threads 1"},
    {"smooth_joystick_s2",
     "smooth datasets/meshes/joystick.off --seed 2 --K 20 --restarts 2 --threads 1"},
    {"plan_cloud_cube_s1",
     "plan-cloud --from-mesh datasets/meshes/cube.off --points 2000 --seed 1 --K 20 --restarts 2"},
    {"plan_cloud_sphere_s2",
     "plan-cloud --from-mesh datasets/meshes/sphere.off --points 3000 --noise 0.002 --seed 2 "
     "--K 30 --restarts 3"},
};

// The output without wall times: every "seconds" key is removed, at any depth.
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("seconds");
    j.erase("provenance");  // the build of trigrasp is in it
    for (auto& [key, value] : j.items()) value = WithoutTimes(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = WithoutTimes(value);
  }
  return j;
}

// One JSON value, or (JSON Lines) an array of one value per line.
nlohmann::json ParseOutput(const std::string& text) {
  const auto whole = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!whole.is_discarded()) return whole;
  nlohmann::json lines = nlohmann::json::array();
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

class CliGolden : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(CliGolden, OutputIsBitIdentical) {
  const GoldenCase& c = GetParam();
  const std::string args = c.args;
  if ((!TRIGRASP_BUILT_SMOOTH && args.rfind("smooth ", 0) == 0) ||
      (!TRIGRASP_BUILT_CLOUD && args.rfind("plan-cloud ", 0) == 0)) {
    GTEST_SKIP() << "part not built: " << args;
  }
  const std::string dir = TempDir();
  const testing_cli::CliRun run = RunTrigrasp(dir, c.args, TRIGRASP_SOURCE_DIR);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json got = WithoutTimes(ParseOutput(run.out));
  const std::string path = std::string(TRIGRASP_TEST_DATA) + "/golden/" + c.name + ".json";
  if (std::getenv("TRIGRASP_UPDATE_GOLDEN") != nullptr) {
    std::ofstream(path) << got.dump(1) << "\n";
    GTEST_SKIP() << "wrote " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "no golden file " << path;
  const nlohmann::json want = nlohmann::json::parse(in);
  // The patch shows the first differing fields, not two whole documents. The smooth baseline's
  // numbers once differed from run to run (Ipopt's automatic MUMPS ordering made a solve depend on
  // the solves before it; smooth_planner.cpp now fixes the ordering): for it, a replaced number
  // within 1e-12 of the golden one still counts as equal.
  nlohmann::json diff = nlohmann::json::diff(want, got);
  if (args.rfind("smooth ", 0) == 0) {
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& op : diff) {
      if (op["op"] == "replace" && op["value"].is_number()) {
        const nlohmann::json::json_pointer at(op["path"].get<std::string>());
        const double a = want.at(at).get<double>(), b = op["value"].get<double>();
        if (std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a))) continue;
      }
      kept.push_back(op);
    }
    diff = kept;
  }
  EXPECT_TRUE(diff.empty()) << c.args << "\n" << diff.dump(1).substr(0, 4000);
}

INSTANTIATE_TEST_SUITE_P(PaperMeshes, CliGolden, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace trigrasp
