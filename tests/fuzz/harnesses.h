#pragma once

// The fuzzing harnesses of trigrasp's front door: every parser of user input, each with the
// properties its output must have. One harness takes one input and returns "" when it was handled
// correctly (accepted with its invariants holding, or refused with an InputError) and otherwise
// what went wrong: another exception, a broken invariant, a disagreement with the reference.
// libFuzzer drives them (fuzz_entry.cpp, `./reproduce fuzz`); fuzz_regression_test runs the
// seed corpus and every input that ever failed through them in the ordinary test suite.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace trigrasp::fuzz {

struct Harness {
  const char* name;  // "mesh_off", ...: also the folder of its corpus and its regressions
  std::string (*run)(const std::uint8_t* data, std::size_t size);
};

// Every harness built here (the cloud one only with TRIGRASP_BUILD_CLOUD).
const std::vector<Harness>& Harnesses();

// The harness of that name; aborts when there is none.
const Harness& HarnessNamed(const std::string& name);

}  // namespace trigrasp::fuzz
