#pragma once

// Real meshes for the tests: five of CGAL's demo meshes (Debian's libcgal-demo, in ./reproduce's
// packages), extracted from its data.tar.gz into a folder of the test process's own.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace trigrasp {
namespace testing_meshes {

inline const char* const kDemoMeshes[] = {"elephant", "anchor", "cactus", "couplingdown",
                                          "dragknob"};

// The folder holding data/meshes/NAME.off for each of kDemoMeshes (removed by the caller).
inline std::string DemoMeshDir() {
  const std::string archive = "/usr/share/doc/libcgal-dev/data.tar.gz";
  const std::string dir = (std::filesystem::path(::testing::TempDir()) /
                           ("trigrasp-cgal-demo-" + std::to_string(::getpid())))
                              .string();
  std::filesystem::create_directories(dir);
  std::string command = "tar -xzf " + archive + " -C '" + dir + "'";
  for (const char* name : kDemoMeshes) command += std::string(" data/meshes/") + name + ".off";
  EXPECT_EQ(std::system(command.c_str()), 0)
      << "could not read " << archive << " (Debian's libcgal-demo, in ./reproduce's packages)";
  return dir;
}

}  // namespace testing_meshes
}  // namespace trigrasp
