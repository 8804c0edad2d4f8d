#include "cli/command.h"

#include <exception>
#include <iostream>
#include <new>

namespace trigrasp::cli {

int RunCommandMain(CommandFn run, int argc, char** argv, int first) {
  try {
    return run(std::vector<std::string>(argv + first, argv + argc));
  } catch (const std::bad_alloc&) {
    std::cerr << "trigrasp: error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "trigrasp: error: " << e.what() << "\n";
  }
  return 2;
}

}  // namespace trigrasp::cli
