#pragma once

// The planes through hull points that the polish follows as the wrenches move (polish_ascent.cpp):
// where a facet's plane is at the current wrenches, and what it says about Q there. Internal: no
// input checks.

#include <Eigen/Core>
#include <vector>

#include "trigrasp/grasp/contact_wrenches.h"
#include "trigrasp/quality/quality.h"

namespace trigrasp::internal {

// A set of hull points, each the columns of W it sums (one column under kL1, one per contact under
// kLinf), as QualityGradient::facet_points and SupportingPoints give them.
using HullPoints = std::vector<std::vector<int>>;

// The point of the points' affine hull nearest the origin, and its affine weights (summing to 1,
// one per point). For a facet (six points in general position) it is the foot of the facet's plane:
// its norm is the plane's offset and its direction the plane's normal.
struct AffineFoot {
  Wrench point = Wrench::Zero();
  Eigen::VectorXd weights;
};
AffineFoot NearestOnAffineHull(const Wrenches& W, const HullPoints& points);

// An upper bound on Q of W, without evaluating it: Q <= h(u) (HullSupport, hull_facets.h) for every
// unit u (in force closure Q
// is the least of them; outside it, -Q is the distance to a point of the hull, which no direction's
// support value is below). The least h over the normals of the planes through each set of points;
// +infinity when there is none (every foot at the origin).
double PlanesBound(const Wrenches& W, const std::vector<HullPoints>& planes, Metric metric,
                   int group);

}  // namespace trigrasp::internal
