#include "trigrasp/grasp/metric.h"

#include "trigrasp/error.h"

namespace trigrasp {

const char* MetricName(Metric metric) {
  switch (metric) {
    case Metric::kL1:
      return "l1";
    case Metric::kLinf:
      return "linf";
  }
  return "?";
}

Metric ParseMetric(const std::string& name) {
  if (name == "l1") return Metric::kL1;
  if (name == "linf") return Metric::kLinf;
  throw InputError("unknown metric '" + name + "' (expected l1 or linf)");
}

}  // namespace trigrasp
