// build_meshes: writes the five paper objects (NAME.off, NAME.patches.json) into a folder.
#include <chrono>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "datasets/datasets.h"

namespace {

constexpr const char* kUsage =
    "usage: build_meshes [--out DIR] [--teapot FILE]\n"
    "\n"
    "Builds the joystick, C shape, teapot, cube and sphere of the paper's Table I (the joystick\n"
    "and the C shape as CGAL unions) and writes NAME.off and NAME.patches.json into DIR.\n"
    "The output is the same, byte for byte, on every run.\n"
    "\n"
    "  --out DIR      output folder (default: datasets/meshes)\n"
    "  --teapot FILE  Newell teapot control points (default: the source tree's\n"
    "                 datasets/newell_teapot.json)\n";

}  // namespace

int main(int argc, char** argv) {
  std::string out = "datasets/meshes";
  std::string teapot = trigrasp::datasets::DefaultTeapotPath();
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string arg = argv[i];
      auto value = [&](const std::string& flag) -> std::string {
        if (arg.rfind(flag + "=", 0) == 0) return arg.substr(flag.size() + 1);
        if (i + 1 >= argc) throw std::invalid_argument(flag + ": expected a value");
        return argv[++i];
      };
      if (arg == "--help" || arg == "-h") {
        std::fputs(kUsage, stdout);
        return 0;
      } else if (arg == "--out" || arg.rfind("--out=", 0) == 0) {
        out = value("--out");
      } else if (arg == "--teapot" || arg.rfind("--teapot=", 0) == 0) {
        teapot = value("--teapot");
      } else {
        throw std::invalid_argument("unknown argument '" + arg + "' (see --help)");
      }
    }
    const auto start = std::chrono::steady_clock::now();
    const std::vector<trigrasp::datasets::DatasetFiles> files =
        trigrasp::datasets::BuildDatasets(teapot);
    trigrasp::datasets::WriteDatasets(files, out);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& f : files) std::printf("%s/%s.off\n", out.c_str(), f.name.c_str());
    std::fprintf(stderr, "build_meshes: %zu objects in %.2f s\n", files.size(), seconds);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "build_meshes: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
