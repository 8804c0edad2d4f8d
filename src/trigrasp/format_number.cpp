#include "trigrasp/format_number.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace trigrasp {
namespace {

// Enough for "%.17g" of any double: sign, 17 digits, point, "e-308" and the terminator.
constexpr int kBufferSize = 32;

std::string Format(double x, int digits) {
  char buffer[kBufferSize];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
  return buffer;
}

}  // namespace

std::string FormatFull(double x) { return Format(x, 17); }

std::string FormatShortest(double x) {
  // NaN never compares equal to itself, and infinities need no search.
  if (!std::isfinite(x)) return Format(x, 17);
  for (int digits = 1; digits < 17; ++digits) {
    std::string text = Format(x, digits);
    if (std::strtod(text.c_str(), nullptr) == x) return text;
  }
  return Format(x, 17);
}

}  // namespace trigrasp
