#include "trigrasp/planner/internal/facet_planes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

#include "trigrasp/internal/hull_facets.h"

namespace trigrasp::internal {
namespace {

// The general path's differences in fixed-size storage up to this many (a facet's points under
// kL1 are at most the grasp's columns, 4 contacts x 8 edges), so that the decomposition of the
// polish's many facets with more than six points allocates nothing.
constexpr int kMaxStackedDifferences = 32;

// The foot from the least-norm solution of the differences' least-squares problem (a complete
// orthogonal decomposition), for points not in general position or not six; Differences stores
// the 6 by k - 1 differences.
template <class Differences>
void GeneralFoot(const Eigen::Matrix<double, 6, Eigen::Dynamic>& P, AffineFoot* foot) {
  const Eigen::Index k = P.cols();
  const Differences D = P.rightCols(k - 1).colwise() - P.col(0);
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Differences::MaxColsAtCompileTime, 1> c =
      Eigen::CompleteOrthogonalDecomposition<Differences>(D).solve(-P.col(0));
  foot->point = P.col(0) + D * c;
  foot->weights.resize(k);
  foot->weights(0) = 1.0 - c.sum();
  foot->weights.tail(k - 1) = c;
}

}  // namespace

AffineFoot NearestOnAffineHull(const Wrenches& W, const HullPoints& points) {
  const int k = static_cast<int>(points.size());
  Eigen::Matrix<double, 6, Eigen::Dynamic> P(6, k);
  for (int j = 0; j < k; ++j) {
    P.col(j).setZero();
    for (const int c : points[j]) P.col(j) += W.col(c);
  }
  AffineFoot foot;
  foot.point = P.col(0);
  foot.weights.setOnes(1);
  if (k == 6) {
    // The usual facet, six points in general position: the normal equations of the affine hull's
    // point nearest the origin, in fixed size.
    Eigen::Matrix<double, 6, 5> D;
    for (int j = 1; j < 6; ++j) D.col(j - 1) = P.col(j) - P.col(0);
    const Eigen::Matrix<double, 5, 5> DtD = D.transpose() * D;
    const Eigen::LDLT<Eigen::Matrix<double, 5, 5>> ldlt(DtD);
    const Eigen::Matrix<double, 5, 1> c = ldlt.solve(-D.transpose() * P.col(0));
    const Wrench nearest = P.col(0) + D * c;
    // Well conditioned when the solve reproduces the normal equations; else the general path.
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && c.allFinite() &&
        (D.transpose() * nearest).norm() <= 1e-9 * DtD.norm()) {
      foot.point = nearest;
      foot.weights.resize(6);
      foot.weights(0) = 1.0 - c.sum();
      foot.weights.tail(5) = c;
      return foot;
    }
  }
  if (k > 1 && k - 1 <= kMaxStackedDifferences) {
    GeneralFoot<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxStackedDifferences>>(P, &foot);
  } else if (k > 1) {
    GeneralFoot<Eigen::MatrixXd>(P, &foot);
  }
  return foot;
}

double PlanesBound(const Wrenches& W, const std::vector<HullPoints>& planes, Metric metric,
                   int group) {
  double bound = std::numeric_limits<double>::infinity();
  for (const HullPoints& points : planes) {
    const Wrench x = NearestOnAffineHull(W, points).point;
    const double offset = x.norm();
    if (offset > 0.0) bound = std::min(bound, HullSupport(W, x / offset, metric, group));
  }
  return bound;
}

}  // namespace trigrasp::internal
