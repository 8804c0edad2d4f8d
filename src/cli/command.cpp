#include "cli/command.h"

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <new>

#include "app/view.h"
#include "trigrasp/error.h"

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

const char* const kPlanHelpFooter =
    "\nLengths are in metres: the mesh is scaled to metres as it is read (--units).\n"
    "Bad input: one line 'trigrasp: error: ...' on stderr, exit code 2. A mesh on which\n"
    "no force-closure grasp was found is not an error: force_closure is false, exit 0.\n";

std::string OwnFolder() {
  char path[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) return "";
  const std::string self(path, static_cast<size_t>(n));
  return self.substr(0, self.find_last_of('/'));
}

std::string ReadViewerAsset() {
  const std::string bin = OwnFolder();
  if (bin.empty()) {
    throw InputError(std::string("cannot find the folder of trigrasp: ") + std::strerror(errno));
  }
  const std::string path = bin.substr(0, bin.find_last_of('/')) + "/share/trigrasp/viewer.js";
  std::ifstream probe(path);
  if (!probe) {
    throw InputError("the viewer asset " + path +
                     " is missing: it is built from three.js when Node.js and npm are "
                     "installed (apt-get install nodejs npm), then cmake --build again");
  }
  return app::ReadFileText(path, "the viewer asset");
}

}  // namespace trigrasp::cli
