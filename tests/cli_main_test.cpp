// `trigrasp` itself: the command list, the commands that are executables of their own, and that
// the core command loads none of the heavy libraries (PCL, VTK, Ipopt, Ceres, Boost) those need.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>

#include "cli_run.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_cli::CliRun;
using testing_cli::RunTrigrasp;
using testing_cli::TempDir;

const std::string kCube = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/cube.off";

// `trigrasp ARGS` with the environment assignments `env` ("NAME=value ..."), output captured.
CliRun RunWithEnvironment(const std::string& env, const std::string& args) {
  const std::string dir = TempDir();
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string command =
      env + " '" + std::string(TRIGRASP_CLI) + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing_cli::Slurp(out),
          testing_cli::Slurp(err)};
}

// The file names of the shared libraries the dynamic loader initialised while `trigrasp ARGS`
// ran (LD_DEBUG=libs prints "calling init: PATH" for each, dlopen'ed ones included).
std::set<std::string> LoadedLibraries(const std::string& args, int* exit_code) {
  const CliRun run = RunWithEnvironment("LD_DEBUG=libs", args);
  *exit_code = run.exit_code;
  std::set<std::string> names;
  std::istringstream lines(run.err);
  std::string line;
  const std::string marker = "calling init: ";
  while (std::getline(lines, line)) {
    const auto at = line.find(marker);
    if (at != std::string::npos) names.insert(fs::path(line.substr(at + marker.size())).filename());
  }
  return names;
}

void ExpectNoHeavyLibrary(const std::string& args) {
  int exit_code = -1;
  const std::set<std::string> names = LoadedLibraries(args, &exit_code);
  EXPECT_EQ(exit_code, 0) << args;
  // The listing works at all: the C library is always there.
  EXPECT_TRUE(std::any_of(names.begin(), names.end(),
                          [](const std::string& n) { return n.rfind("libc.so", 0) == 0; }))
      << args << ": no libraries listed";
  for (const std::string& name : names) {
    for (const char* heavy : {"libpcl", "libvtk", "libipopt", "libceres", "libboost", "libflann",
                              "libdmumps", "libglog", "libhdf5", "libmujoco"}) {
      EXPECT_NE(name.rfind(heavy, 0), 0u) << args << " loads " << name;
    }
  }
}

TEST(CliMain, HelpLoadsNoHeavyLibrary) { ExpectNoHeavyLibrary("--help"); }

TEST(CliMain, InfoLoadsNoHeavyLibrary) { ExpectNoHeavyLibrary("info '" + kCube + "'"); }

TEST(CliMain, PlanAndSampleLoadNoHeavyLibrary) {
  ExpectNoHeavyLibrary("plan '" + kCube + "' --K 5 --restarts 1 --threads 1");
  ExpectNoHeavyLibrary("sample '" + kCube + "' --evaluations 5");
}

TEST(CliMain, HelpListsEveryCommandWithItsSummary) {
  const CliRun run = RunTrigrasp(TempDir(), "--help");
  EXPECT_EQ(run.exit_code, 0);
  const std::string smooth_state = TRIGRASP_BUILT_SMOOTH ? "" : " [not built]";
  const std::string cloud_state = TRIGRASP_BUILT_CLOUD ? "" : " [not built]";
  const std::string label_state = TRIGRASP_BUILT_LABEL ? "" : " [not built]";
  const std::string simulate_state = TRIGRASP_BUILT_SIMULATE ? "" : " [not built]";
  // By concern, each group's commands in the order of their names.
  EXPECT_THAT(run.out,
              HasSubstr("\nPlanning:\n"
                        "  plan          plan a force-closure grasp with the triangle-walking "
                        "planner\n"
                        "  plan-cloud    plan a grasp on a point cloud (PCL normals), judged on "
                        "the true mesh" +
                        cloud_state +
                        "\n"
                        "  plan-jaw      plan a parallel-jaw grasp (two soft contacts; finger "
                        "boxes and a palm)\n"
                        "\n"
                        "Baselines:\n"
                        "  sample        the random-sampling baseline (best of N random grasps)\n"
                        "  smooth        the smooth-surface baseline: contacts held on patches "
                        "(Ipopt)" +
                        smooth_state +
                        "\n"
                        "\n"
                        "Data sets:\n"
                        "  label         grasp labels for a data set: HDF5 per object, resumable, "
                        "sharded (Slurm)" +
                        label_state +
                        "\n"
                        "\n"
                        "Meshes, grasps and results:\n"
                        "  info          print what the mesh core sees in a mesh file (JSON)\n"
                        "  quality       Ferrari-Canny Q of grasps given as JSON Lines\n"
                        "  simulate      every grasp of a result in physics (MuJoCo): held, "
                        "resisted wrenches, q_sim" +
                        simulate_state +
                        "\n"
                        "  view          a result as one self-contained web page (three.js, "
                        "offline)\n\n"));
  EXPECT_EQ(RunTrigrasp(TempDir(), "").exit_code, 2);  // no command: the list, and exit 2
}

TEST(CliMain, UnknownCommandIsOneLine) {
  const CliRun run = RunTrigrasp(TempDir(), "plot x.off");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "trigrasp: error: unknown command 'plot' (see trigrasp --help)\n");
}

// `trigrasp` copied alone into a folder: the commands that are executables of their own say
// what is missing, in one line, and exit 2.
TEST(CliMain, AMissingCommandExecutableIsOneClearLine) {
  const std::string dir = TempDir();
  const fs::path folder = fs::canonical(dir);
  fs::copy_file(TRIGRASP_CLI, folder / "trigrasp");
  struct Case {
    const char* command;
    const char* executable;
    bool built;
    const char* option;
    const char* needs;
  };
  for (const Case& c : {Case{"smooth", "trigrasp-smooth", TRIGRASP_BUILT_SMOOTH != 0,
                             "TRIGRASP_BUILD_SMOOTH", "Ipopt and Ceres"},
                        Case{"plan-cloud", "trigrasp-plan-cloud", TRIGRASP_BUILT_CLOUD != 0,
                             "TRIGRASP_BUILD_CLOUD", "PCL"},
                        Case{"simulate", "trigrasp-simulate", TRIGRASP_BUILT_SIMULATE != 0,
                             "TRIGRASP_BUILD_SIMULATE", "libmujoco-dev"}}) {
    const std::string out = dir + "/out.txt", err = dir + "/err.txt";
    const std::string command =
        "cd '" + dir + "' && ./trigrasp " + c.command + " --help >'" + out + "' 2>'" + err + "'";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << c.command;
    EXPECT_EQ(testing_cli::Slurp(out), "");
    const std::string why =
        c.built ? (folder / c.executable).string() + " is missing (" + c.executable +
                      " is installed beside trigrasp; build or install it again)"
                : std::string("not built into this trigrasp (configure with -D") + c.option +
                      "=ON, which needs " + c.needs + ")";
    EXPECT_EQ(testing_cli::Slurp(err),
              "trigrasp: error: " + std::string(c.command) + ": " + why + "\n");
  }
}

// Found next to the executable itself, not next to how it was called: through a symbolic link in
// another folder, `trigrasp smooth` still runs the trigrasp-smooth beside the real file.
TEST(CliMain, ACommandExecutableIsFoundThroughASymbolicLink) {
  if (!TRIGRASP_BUILT_CLOUD) GTEST_SKIP() << "plan-cloud is not built";
  const std::string dir = TempDir();
  fs::create_symlink(TRIGRASP_CLI, fs::path(dir) / "tg");
  const std::string out = dir + "/out.txt";
  const std::string command = "cd '" + dir + "' && ./tg plan-cloud --help >'" + out + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
  EXPECT_THAT(testing_cli::Slurp(out),
              HasSubstr("usage: trigrasp plan-cloud (CLOUD | --from-mesh MESH) [OPTIONS]"));
}

}  // namespace
}  // namespace trigrasp
