#include "trigrasp/check.h"

#include <gtest/gtest.h>

namespace trigrasp {
namespace {

TEST(TrigraspCheck, PassingConditionDoesNothing) {
  int evaluated = 0;
  TRIGRASP_CHECK(++evaluated == 1, "evaluated once");
  EXPECT_EQ(evaluated, 1);
}

TEST(TrigraspCheckDeathTest, FailingConditionAbortsWithFileLineAndMessage) {
  EXPECT_DEATH(TRIGRASP_CHECK(1 + 1 == 3, "arithmetic is broken"),
               "trigrasp: internal error at .*check_test.cpp:[0-9]+: arithmetic is broken "
               "\\(1 \\+ 1 == 3\\)");
}

}  // namespace
}  // namespace trigrasp
