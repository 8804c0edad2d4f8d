#pragma once

#include <string>
#include <vector>

namespace trigrasp::cli {

// The body of a subcommand. args excludes the program and subcommand names. Returns the exit
// code; throws InputError for bad input (RunCommandMain prints "trigrasp: error: <what>" and
// exits 2).
using CommandFn = int (*)(const std::vector<std::string>& args);

// The sections `trigrasp --help` lists the commands in, by concern, in this order.
enum class CommandGroup {
  kPlanning,         // a grasp on a mesh
  kBaselines,        // the planners it is compared with
  kDataSets,         // labels for many objects
  kMeshesAndGrasps,  // what a mesh, a grasp or a result is
};

// A subcommand that `trigrasp` runs in its own process. Each registers itself from its own .cpp
// file with TRIGRASP_COMMAND, so adding one touches no shared file.
struct Command {
  const char* name;
  CommandGroup group;
  const char* summary;  // one line for `trigrasp --help`
  CommandFn run;
};

std::vector<Command>& Commands();

struct CommandRegistrar {
  explicit CommandRegistrar(Command command) { Commands().push_back(command); }
};

// Runs `run` on argv[first..argc) and turns what it throws into one line on stderr,
// "trigrasp: error: <what>", and exit code 2: for `trigrasp` and for the commands that are
// executables of their own (trigrasp-smooth, trigrasp-plan-cloud).
int RunCommandMain(CommandFn run, int argc, char** argv, int first = 1);

// The folder of the running executable, from /proc/self/exe (argv[0] may be a bare name found on
// PATH, or a symbolic link elsewhere); "" when it cannot be read. Where `trigrasp` finds the
// executables it runs (beside it) and the viewer's asset (../share/trigrasp).
std::string OwnFolder();

// The viewer's script (`trigrasp view`), BIN/../share/trigrasp/viewer.js beside the running
// executable, read. Throws InputError saying what to install when it is missing.
std::string ReadViewerAsset();

// The end of every planning command's --help.
extern const char* const kPlanHelpFooter;

}  // namespace trigrasp::cli

#define TRIGRASP_COMMAND(ident, name, group, summary, fn)            \
  static ::trigrasp::cli::CommandRegistrar trigrasp_command_##ident( \
      {name, ::trigrasp::cli::CommandGroup::group, summary, fn})
