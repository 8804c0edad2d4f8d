#include "trigrasp/check.h"

#include <cstdio>
#include <cstdlib>

namespace trigrasp::internal {

void CheckFailed(const char* file, int line, const char* condition, const char* message) {
  std::fprintf(stderr, "trigrasp: internal error at %s:%d: %s (%s)\n", file, line, message,
               condition);
  std::fflush(stderr);
  std::abort();
}

}  // namespace trigrasp::internal
