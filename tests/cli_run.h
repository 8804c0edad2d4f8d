#pragma once

// Running the built `trigrasp` command (TRIGRASP_CLI) from a test: a temporary folder per test
// case, and the exit code, stdout and stderr of one run.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trigrasp::testing_cli {

// A fresh folder for the running test case: TMP/trigrasp_<suite>/<test>.
inline std::string TempDir() {
  namespace fs = std::filesystem;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) /
                       (std::string("trigrasp_") + info->test_suite_name()) / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int exit_code;
  std::string out, err;
};

// Runs `trigrasp ARGS` in the folder `cwd`, with stdout and stderr captured in files of `dir`.
// ARGS is passed to the shell as it is: quote paths yourself.
inline CliRun RunTrigrasp(const std::string& dir, const std::string& args,
                          const std::string& cwd = ".") {
  const std::string out = dir + "/stdout.txt", err = dir + "/stderr.txt";
  const std::string command = "cd '" + cwd + "' && '" + std::string(TRIGRASP_CLI) + "' " + args +
                              " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
}

}  // namespace trigrasp::testing_cli
