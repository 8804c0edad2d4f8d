// What `--out` may write: episodes are reused only from the same run (planner, settings, inputs,
// build), a file that is not a result is never overwritten, links are written through, a
// directory is refused, and two batches on one file both land in it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace trigrasp {
namespace {

namespace fs = std::filesystem;
using testing_cli::RunTrigrasp;
using testing_cli::Slurp;
using testing_cli::TempDir;

const std::string kMeshes = std::string(TRIGRASP_SOURCE_DIR) + "/datasets/meshes/";

std::set<std::uint64_t> Seeds(const std::string& path) {
  std::set<std::uint64_t> seeds;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    seeds.insert(nlohmann::json::parse(line)["seed"].get<std::uint64_t>());
  return seeds;
}

TEST(CliOut, EpisodesOfAnotherRunAreRefusedNamingTheDifference) {
  const std::string dir = TempDir();
  const std::string joystick = kMeshes + "joystick.off", cube = kMeshes + "cube.off";
  const std::string out = " --episodes 5 --out '" + dir + "/r.jsonl'";
  ASSERT_EQ(RunTrigrasp(dir, "plan '" + joystick + "'" + out).exit_code, 0);
  const std::string before = Slurp(dir + "/r.jsonl");
  const std::string prefix =
      "trigrasp: error: " + dir + "/r.jsonl: holds episodes of another run (";
  const std::string suffix = ", seed 1); use another --out, or --force to recompute them\n";
  auto run = RunTrigrasp(dir, "plan '" + joystick + "'" + out + " --mu 1 --fingers 3");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, prefix +
                         "the settings differ: fingers (3 here, 4 in the file), mu (1.0 here, 0.5 "
                         "in the file)" +
                         suffix);
  run = RunTrigrasp(dir, "plan '" + cube + "'" + out);
  EXPECT_EQ(run.err, prefix + "the input " + cube + " is not the file's run's" + suffix);
  run = RunTrigrasp(dir, "sample '" + joystick + "' --evaluations 50" + out);
  EXPECT_EQ(run.err, prefix + "the planner is \"sample\" here and \"plan\" in the file" + suffix);
  EXPECT_EQ(Slurp(dir + "/r.jsonl"), before);  // nothing lost
  // The same run extends the file; --force recomputes it under the new settings.
  EXPECT_EQ(RunTrigrasp(dir, "plan '" + joystick + "' --episodes 7 --out '" + dir + "/r.jsonl'")
                .exit_code,
            0);
  EXPECT_EQ(Seeds(dir + "/r.jsonl"), (std::set<std::uint64_t>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(Slurp(dir + "/r.jsonl").substr(0, before.size()), before);
  ASSERT_EQ(RunTrigrasp(dir, "plan '" + joystick + "'" + out + " --mu 1 --force").exit_code, 0);
  std::ifstream in(dir + "/r.jsonl");
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines)
    EXPECT_EQ(nlohmann::json::parse(line)["settings"]["mu"], 1.0);
  EXPECT_EQ(lines, 5);
}

TEST(CliOut, AFileThatIsNotAResultIsNeverOverwritten) {
  const std::string dir = TempDir();
  const std::string cube = "'" + kMeshes + "cube.off'";
  for (const char* name : {"notes.txt", "notes.jsonl"}) {
    std::ofstream(dir + "/" + name) << "my notes\n{\"seed\": 1}\n";
    for (const std::string& episodes : {std::string(""), std::string(" --episodes 2")}) {
      const auto run = RunTrigrasp(dir, "plan " + cube + episodes + " --out " + dir + "/" + name);
      EXPECT_EQ(run.exit_code, 2) << name << episodes;
      EXPECT_THAT(run.err, ::testing::HasSubstr("refusing to overwrite it (use another --out)"));
      EXPECT_EQ(Slurp(dir + "/" + name), "my notes\n{\"seed\": 1}\n");
    }
  }
  // A result of its own is replaced.
  ASSERT_EQ(RunTrigrasp(dir, "plan " + cube + " --out " + dir + "/one.json").exit_code, 0);
  EXPECT_EQ(RunTrigrasp(dir, "plan " + cube + " --mu 1 --out " + dir + "/one.json").exit_code, 0);
}

TEST(CliOut, LinksAreWrittenThroughDirectoriesRefusedNothingLeftBehind) {
  const std::string dir = TempDir();
  const std::string cube = "'" + kMeshes + "cube.off'";
  fs::create_directory(dir + "/sub");
  fs::create_symlink("sub/target.jsonl", dir + "/link.jsonl");
  ASSERT_EQ(
      RunTrigrasp(dir, "plan " + cube + " --episodes 2 --out " + dir + "/link.jsonl").exit_code, 0);
  EXPECT_TRUE(fs::is_symlink(dir + "/link.jsonl"));
  EXPECT_EQ(Seeds(dir + "/sub/target.jsonl"), (std::set<std::uint64_t>{1, 2}));
  fs::create_symlink("sub", dir + "/folder_link");
  for (const char* target : {"sub", "folder_link"}) {
    const auto run = RunTrigrasp(dir, "plan " + cube + " --episodes 2 --out " + dir + "/" + target);
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.err, "trigrasp: error: " + dir + "/" + target +
                           (std::string(target) == "sub" ? ": is a directory\n"
                                                         : ": links to a directory\n"));
  }
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  for (const auto& entry : fs::directory_iterator(dir + "/sub"))
    names.insert(entry.path().filename());
  EXPECT_EQ(names, (std::set<std::string>{"sub", "link.jsonl", "folder_link", "target.jsonl",
                                          "stdout.txt", "stderr.txt"}));
}

// Two batches on one file at once (seeds 1-20 and 21-40): the second waits for the first's lock,
// then adds its episodes; no lock file is left.
TEST(CliOut, TwoConcurrentWritersBothLandInTheFile) {
  const std::string dir = TempDir();
  const std::string base = "'" + std::string(TRIGRASP_CLI) + "' plan '" + kMeshes +
                           "joystick.off' --threads 1 --K 20 --restarts 3 --episodes 20 --out '" +
                           dir + "/c.jsonl'";
  const std::string both =
      "(" + base + " --seed 1 2>/dev/null & " + base + " --seed 21 2>/dev/null & wait)";
  ASSERT_EQ(std::system(both.c_str()), 0);
  std::set<std::uint64_t> expected;
  for (std::uint64_t s = 1; s <= 40; ++s) expected.insert(s);
  EXPECT_EQ(Seeds(dir + "/c.jsonl"), expected);
  EXPECT_FALSE(fs::exists(dir + "/c.jsonl.lock"));
}

}  // namespace
}  // namespace trigrasp
