// The `trigrasp` command: a list of subcommands, each in its own file. Those that need PCL or
// Ipopt are executables of their own beside this one (git-style), so that `trigrasp` itself loads
// neither and starts in milliseconds.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli/command.h"

namespace trigrasp::cli {

std::vector<Command>& Commands() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

// A subcommand that is an executable of its own, found in the folder of the running `trigrasp`
// (the build tree's bin/ or the installed bindir, where both are put).
struct ExternalCommand {
  const char* name;
  CommandGroup group;
  const char* summary;     // one line for `trigrasp --help`
  const char* executable;  // its file name
  bool built;              // its CMake option was on when this `trigrasp` was built
  const char* option;      // that option
  const char* needs;       // what the option needs installed
};

#ifndef TRIGRASP_BUILT_SMOOTH
#define TRIGRASP_BUILT_SMOOTH 0
#endif
#ifndef TRIGRASP_BUILT_CLOUD
#define TRIGRASP_BUILT_CLOUD 0
#endif
#ifndef TRIGRASP_BUILT_SIMULATE
#define TRIGRASP_BUILT_SIMULATE 0
#endif

const ExternalCommand kExternal[] = {
    {"smooth", CommandGroup::kBaselines,
     "the smooth-surface baseline: contacts held on patches (Ipopt)", "trigrasp-smooth",
     TRIGRASP_BUILT_SMOOTH != 0, "TRIGRASP_BUILD_SMOOTH", "Ipopt and Ceres"},
    {"plan-cloud", CommandGroup::kPlanning,
     "plan a grasp on a point cloud (PCL normals), judged on the true mesh", "trigrasp-plan-cloud",
     TRIGRASP_BUILT_CLOUD != 0, "TRIGRASP_BUILD_CLOUD", "PCL"},
    {"label", CommandGroup::kDataSets,
     "grasp labels for a data set: HDF5 per object, resumable, sharded (Slurm)", "trigrasp-label",
     TRIGRASP_BUILT_LABEL != 0, "TRIGRASP_BUILD_LABEL", "libhdf5-dev"},
    {"simulate", CommandGroup::kMeshesAndGrasps,
     "every grasp of a result in physics (MuJoCo): held, resisted wrenches, q_sim",
     "trigrasp-simulate", TRIGRASP_BUILT_SIMULATE != 0, "TRIGRASP_BUILD_SIMULATE", "libmujoco-dev"},
};

const char* GroupTitle(CommandGroup group) {
  switch (group) {
    case CommandGroup::kPlanning:
      return "Planning";
    case CommandGroup::kBaselines:
      return "Baselines";
    case CommandGroup::kDataSets:
      return "Data sets";
    case CommandGroup::kMeshesAndGrasps:
      return "Meshes, grasps and results";
  }
  return "";
}

void PrintUsage(std::ostream& out) {
  struct Line {
    CommandGroup group;
    std::string name, summary;
  };
  std::vector<Line> lines;
  for (const Command& c : Commands()) lines.push_back({c.group, c.name, c.summary});
  for (const ExternalCommand& c : kExternal) {
    lines.push_back({c.group, c.name, std::string(c.summary) + (c.built ? "" : " [not built]")});
  }
  std::sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) {
    return a.group != b.group ? a.group < b.group : a.name < b.name;
  });
  out << "usage: trigrasp COMMAND [OPTIONS] [ARGS]\n\n"
         "Force-closure grasp planning on triangle meshes (Ferrari-Canny quality).\n";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const Line& l = lines[i];
    if (i == 0 || l.group != lines[i - 1].group) out << "\n" << GroupTitle(l.group) << ":\n";
    out << "  " << l.name << std::string(std::max<size_t>(2, 14 - l.name.size()), ' ') << l.summary
        << "\n";
  }
  out << "\n`trigrasp COMMAND --help` lists the options of each command, by concern.\n"
         "Bad input: one line 'trigrasp: error: ...' on stderr and exit code 2.\n";
}

int Fail(const std::string& what) {
  std::cerr << "trigrasp: error: " << what << "\n";
  return 2;
}

// Replaces this process with the command's executable, passing on the arguments after the
// command's name; returns only on failure, with the exit code.
int Dispatch(const ExternalCommand& c, int argc, char** argv) {
  if (!c.built) {
    return Fail(std::string(c.name) + ": not built into this trigrasp (configure with -D" +
                c.option + "=ON, which needs " + c.needs + ")");
  }
  const std::string folder = OwnFolder();
  if (folder.empty()) {
    return Fail(std::string(c.name) + ": cannot find the folder of trigrasp (/proc/self/exe: " +
                std::strerror(errno) + ")");
  }
  const std::string path = folder + "/" + c.executable;
  if (::access(path.c_str(), X_OK) != 0) {
    return Fail(std::string(c.name) + ": " + path + " is missing (" + c.executable +
                " is installed beside trigrasp; build or install it again)");
  }
  std::vector<char*> args = {const_cast<char*>(path.c_str())};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  ::execv(path.c_str(), args.data());
  return Fail(std::string(c.name) + ": cannot run " + path + " (" + std::strerror(errno) + ")");
}

}  // namespace
}  // namespace trigrasp::cli

int main(int argc, char** argv) {
  using namespace trigrasp::cli;
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    PrintUsage(std::cout);
    return argc < 2 ? 2 : 0;
  }
  const std::string name = argv[1];
  for (const Command& c : Commands()) {
    if (name == c.name) return RunCommandMain(c.run, argc, argv, 2);
  }
  for (const ExternalCommand& c : kExternal) {
    if (name == c.name) return Dispatch(c, argc, argv);
  }
  return Fail("unknown command '" + name + "' (see trigrasp --help)");
}
