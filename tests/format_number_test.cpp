#include "trigrasp/format_number.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "trigrasp/random.h"

namespace trigrasp {
namespace {

// What the library's messages wrote before the unit existed: a stream with precision 17.
std::string Stream17(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// The significant digits of a "%g" text: those of the part before the exponent, leading zeros
// left out ("%g" writes no trailing ones).
int SignificantDigits(const std::string& text) {
  int digits = 0;
  bool leading = true;
  for (char c : text.substr(0, text.find('e'))) {
    if (c < '0' || c > '9') continue;
    if (leading && c == '0') continue;
    leading = false;
    ++digits;
  }
  return digits;
}

TEST(FormatFull, SeventeenSignificantDigitsAsAStreamWritesThem) {
  EXPECT_EQ(FormatFull(0.1), "0.10000000000000001");
  EXPECT_EQ(FormatFull(-2.0), "-2");
  EXPECT_EQ(FormatFull(1e-6), "9.9999999999999995e-07");
  EXPECT_EQ(FormatFull(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatFull(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatFull(std::numeric_limits<double>::quiet_NaN()), "nan");
  Rng rng(3);
  for (int i = 0; i < 1000; ++i) {
    const double x = (Uniform01(rng) - 0.5) * std::pow(10.0, UniformInt(rng, 40) - 20);
    EXPECT_EQ(FormatFull(x), Stream17(x));
    EXPECT_EQ(std::strtod(FormatFull(x).c_str(), nullptr), x);
  }
}

TEST(FormatShortest, TheShortestTextThatReadsBack) {
  EXPECT_EQ(FormatShortest(0.1), "0.1");
  EXPECT_EQ(FormatShortest(0.5), "0.5");
  EXPECT_EQ(FormatShortest(1e-6), "1e-06");
  EXPECT_EQ(FormatShortest(-0.0), "-0");
  EXPECT_EQ(FormatShortest(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(FormatShortest(0.1 + 0.2), "0.30000000000000004");
  // The fewest significant digits, in "%g"'s form: 200 needs one, which "%.1g" writes with an
  // exponent (as the meshes of datasets/ and the messages always had it).
  EXPECT_EQ(FormatShortest(200.0), "2e+02");
  EXPECT_EQ(FormatShortest(180.5), "180.5");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatShortest(std::numeric_limits<double>::quiet_NaN()), "nan");
  Rng rng(4);
  for (int i = 0; i < 1000; ++i) {
    const double x = (Uniform01(rng) - 0.5) * std::pow(10.0, UniformInt(rng, 40) - 20);
    const std::string text = FormatShortest(x);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), x) << text;
    // One significant digit fewer would not read back.
    const int digits = SignificantDigits(text);
    if (digits > 1) {
      std::ostringstream fewer;
      fewer.precision(digits - 1);
      fewer << x;
      EXPECT_NE(std::strtod(fewer.str().c_str(), nullptr), x) << text;
    }
  }
}

}  // namespace
}  // namespace trigrasp
