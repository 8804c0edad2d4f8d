#pragma once

// TRIGRASP_CHECK(condition, message): an internal invariant of the library. When it fails, the
// library has a bug (not the caller's input): it prints "trigrasp: internal error at FILE:LINE:
// MESSAGE (CONDITION)" on stderr and aborts. Always on, also in Release builds. Bad input from a
// caller is never checked with it: that is an InputError (trigrasp/error.h) thrown at the public
// boundary, in the library's own words.

namespace trigrasp::internal {

[[noreturn]] void CheckFailed(const char* file, int line, const char* condition,
                              const char* message);

}  // namespace trigrasp::internal

#define TRIGRASP_CHECK(condition, message)                                          \
  do {                                                                              \
    if (!(condition)) {                                                             \
      ::trigrasp::internal::CheckFailed(__FILE__, __LINE__, #condition, (message)); \
    }                                                                               \
  } while (false)
