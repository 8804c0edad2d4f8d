// Every fuzzing harness (tests/fuzz/harnesses.h) on its seed corpus (tests/fuzz/corpus/NAME/)
// and on every input that ever failed it (tests/fuzz/regressions/NAME/): each must be handled,
// accepted or refused in words, with no finding.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "harnesses.h"

namespace trigrasp::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> InputsOf(const std::string& name) {
  std::vector<fs::path> files;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path dir = fs::path(TRIGRASP_SOURCE_DIR) / "tests" / "fuzz" / kind / name;
    if (!fs::is_directory(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

class FuzzRegression : public ::testing::TestWithParam<std::string> {};

TEST_P(FuzzRegression, EveryKnownInputIsHandled) {
  const Harness& harness = HarnessNamed(GetParam());
  const std::vector<fs::path> inputs = InputsOf(GetParam());
  EXPECT_FALSE(inputs.empty()) << "no corpus for " << GetParam();
  for (const fs::path& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(harness.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), "")
        << path;
  }
}

std::vector<std::string> Names() {
  std::vector<std::string> names;
  for (const Harness& h : Harnesses()) names.push_back(h.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzRegression, ::testing::ValuesIn(Names()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace trigrasp::fuzz
