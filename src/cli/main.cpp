// The `trigrasp` command: a list of subcommands, each in its own file.
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "cli/command.h"
#include "trigrasp/error.h"

namespace trigrasp::cli {

std::vector<Command>& Commands() {
  static std::vector<Command> commands;
  return commands;
}

namespace {

void PrintUsage(std::ostream& out) {
  auto commands = Commands();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return std::strcmp(a.name, b.name) < 0; });
  out << "usage: trigrasp COMMAND [OPTIONS] [ARGS]\n\n"
         "Force-closure grasp planning on triangle meshes (Ferrari-Canny quality).\n\n"
         "commands:\n";
  for (const Command& c : commands) {
    out << "  " << c.name << std::string(std::max<size_t>(2, 14 - std::strlen(c.name)), ' ')
        << c.summary << "\n";
  }
  out << "\n`trigrasp COMMAND --help` describes each command.\n"
         "Bad input: one line 'trigrasp: error: ...' on stderr and exit code 2.\n";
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
    if (name != c.name) continue;
    try {
      return c.run(std::vector<std::string>(argv + 2, argv + argc));
    } catch (const std::bad_alloc&) {
      std::cerr << "trigrasp: error: out of memory\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "trigrasp: error: " << e.what() << "\n";
      return 2;
    }
  }
  std::cerr << "trigrasp: error: unknown command '" << name << "' (see trigrasp --help)\n";
  return 2;
}
