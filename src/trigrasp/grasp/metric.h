#pragma once

#include <string>

namespace trigrasp {

// How the contacts' wrenches combine into the set whose largest inscribed ball is Q
// (docs/design.md, "Definitions").
enum class Metric {
  kL1,    // the paper's: the convex hull of all n m elementary wrenches
  kLinf,  // the Minkowski sum of the contacts' cones (m^n points)
};

const char* MetricName(Metric metric);  // "l1", "linf"
// Throws InputError naming the bad value and the accepted ones.
Metric ParseMetric(const std::string& name);

}  // namespace trigrasp
