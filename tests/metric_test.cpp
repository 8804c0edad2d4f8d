// metric.h: the metrics' names, read back, and an unknown name refused in the library's words.
#include "trigrasp/grasp/metric.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

TEST(Metric, NamesReadBackAsTheirMetric) {
  EXPECT_STREQ(MetricName(Metric::kL1), "l1");
  EXPECT_STREQ(MetricName(Metric::kLinf), "linf");
  for (const Metric m : {Metric::kL1, Metric::kLinf}) EXPECT_EQ(ParseMetric(MetricName(m)), m);
}

TEST(Metric, AnUnknownNameIsRefusedWithTheNamesThatAreKnown) {
  for (const std::string name : {"L1", "l2", "", "linf "}) {
    EXPECT_THAT(
        [&] { ParseMetric(name); },
        testing::ThrowsMessage<InputError>("unknown metric '" + name + "' (expected l1 or linf)"));
  }
}

}  // namespace
}  // namespace trigrasp
