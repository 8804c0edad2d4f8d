// libFuzzer's entry for one harness (TRIGRASP_HARNESS, its name): a finding aborts, so that
// libFuzzer saves the input.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const trigrasp::fuzz::Harness& harness = trigrasp::fuzz::HarnessNamed(TRIGRASP_HARNESS);
  const std::string finding = harness.run(data, size);
  if (!finding.empty()) {
    std::fprintf(stderr, "trigrasp fuzz %s: %s\n", harness.name, finding.c_str());
    std::abort();
  }
  return 0;
}
