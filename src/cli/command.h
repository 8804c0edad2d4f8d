#pragma once

#include <string>
#include <vector>

namespace trigrasp::cli {

// A subcommand of `trigrasp`. Each registers itself from its own .cpp file with
// TRIGRASP_COMMAND, so adding one touches no shared file.
struct Command {
  const char* name;
  const char* summary;  // one line for `trigrasp --help`
  // args excludes the program and subcommand names. Returns the exit code; throws InputError
  // for bad input (main prints "trigrasp: error: <what>" and exits 2).
  int (*run)(const std::vector<std::string>& args);
};

std::vector<Command>& Commands();

struct CommandRegistrar {
  explicit CommandRegistrar(Command command) { Commands().push_back(command); }
};

}  // namespace trigrasp::cli

#define TRIGRASP_COMMAND(ident, name, summary, fn) \
  static ::trigrasp::cli::CommandRegistrar trigrasp_command_##ident({name, summary, fn})
