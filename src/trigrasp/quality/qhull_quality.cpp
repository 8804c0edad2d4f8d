#include "trigrasp/quality/qhull_quality.h"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "trigrasp/error.h"
#include "trigrasp/quality/internal/reference_quality.h"
#include "trigrasp/quality/internal/validate_input.h"
#include "trigrasp/quality/min_norm_point.h"

namespace trigrasp {
namespace {

// |Q| at most this times the largest wrench norm is the boundary (Q = 0): well above the
// rounding of a support value max_i u . w_i, well below any Q a planner could tell apart.
constexpr double kBoundaryTolerance = 1e-12;
// Singular values of the centred wrenches below this fraction of the largest make the hull
// lower-dimensional (qhull would stop with "initial simplex is flat").
constexpr double kRankTolerance = 1e-9;

// The qhull commands tried in turn. The wrench sets are degenerate by construction (each
// contact's m edges lie on a 2-flat, so many facets are coplanar), and qhull's default merging
// of coplanar facets ('C-0', 'Qx' in 5-d and up) is what makes the first attempt succeed:
//   "Qt"      triangulated output. The nearest facet is read from facet->normal of each output
//             facet; triangulating merged facets keeps their hyperplanes (tricoplanar facets
//             share the merged normal) but gives simplicial facets with exactly 6 vertices, so
//             every facet is well defined and no merged non-simplicial facet is skipped.
//   "Qt Q12"  also accepts wide merges ("Q12: allow wide facets"), qhull's usual remedy for the
//             precision error "wide merge" met on nearly coplanar cone edges.
//   "QJ"      joggles the input (deterministically: qhull's default random seed is fixed), which
//             avoids precision errors altogether at the price of facets of a perturbed set; the
//             supports are recomputed on the exact input, so Q stays within rounding of exact.
constexpr const char* kAttempts[] = {"qhull Qt", "qhull Qt Q12", "qhull QJ"};

struct HullFacets {
  int status = 0;
  std::string message;
  Eigen::Matrix<double, 6, Eigen::Dynamic> normals;
};

// Runs qhull once. qhull reports errors by longjmp back into qh_new_qhull, which returns the
// status; its messages go to an in-memory stream (never stderr) and are kept for the report.
HullFacets RunQhull(const Wrenches& W, const char* command) {
  HullFacets out;
  std::vector<coordT> points(W.data(), W.data() + W.size());
  char* buffer = nullptr;
  size_t buffer_size = 0;
  FILE* err = open_memstream(&buffer, &buffer_size);
  if (!err) throw std::runtime_error("qhull: cannot open an in-memory error stream");
  auto qh = std::make_unique<qhT>();
  qh_zero(qh.get(), err);
  std::string cmd = command;
  out.status = qh_new_qhull(qh.get(), 6, static_cast<int>(W.cols()), points.data(), False,
                            cmd.data(), nullptr, err);
  if (out.status == 0) {
    // FORALLfacets reads the state through the name `qh`.
    facetT* facet;
    int count = 0;
    FORALLfacets { count += facet->normal != nullptr; }
    out.normals.resize(6, count);
    int c = 0;
    FORALLfacets {
      if (!facet->normal) continue;
      for (int k = 0; k < 6; ++k) out.normals(k, c) = facet->normal[k];
      ++c;
    }
  }
  qh->NOerrexit = True;
  qh_freeqhull(qh.get(), !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh.get(), &curlong, &totlong);
  std::fclose(err);
  if (buffer) {
    out.message.assign(buffer, buffer_size);
    std::free(buffer);
  }
  return out;
}

// The first line of qhull's message that says what went wrong.
std::string FirstErrorLine(const std::string& message) {
  size_t start = message.find("qhull");
  if (start == std::string::npos) start = 0;
  const size_t end = message.find('\n', start);
  return message.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

// The Minkowski sum of the contacts' cones: every choice of one column per group, summed.
// Refuses (InputError) when there would be more than options.max_linf_points points.
Wrenches MinkowskiSum(const Wrenches& W, const QualityOptions& options) {
  const int m = options.group_size;
  const int n = static_cast<int>(W.cols() / m);
  long count = 1;
  bool too_many = false;
  for (int i = 0; i < n && !too_many; ++i) {
    if (count > options.max_linf_points / m) {
      too_many = true;
    } else {
      count *= m;
    }
  }
  if (too_many || count > options.max_linf_points) {
    throw InputError("the L-infinity metric would enumerate " + std::to_string(m) + "^" +
                     std::to_string(n) + " Minkowski points, more than max_linf_points = " +
                     std::to_string(options.max_linf_points));
  }
  Wrenches sum(6, count);
  std::vector<int> choice(n, 0);
  for (long p = 0; p < count; ++p) {
    Wrench w = Wrench::Zero();
    for (int i = 0; i < n; ++i) w += W.col(static_cast<Eigen::Index>(i) * m + choice[i]);
    sum.col(p) = w;
    for (int i = n - 1; i >= 0; --i) {  // odometer: the last contact turns fastest
      if (++choice[i] < m) break;
      choice[i] = 0;
    }
  }
  return sum;
}

// Refuses more points than qhull can take in bounded memory: a full 6-D hull of N points in
// general position has O(N^3) facets (512 random cone edges take 0.6 GB and 2.4 s, 1024 take
// 3.6 GB).
void CheckHullSize(const Wrenches& W, const QualityOptions& options) {
  if (W.cols() <= options.max_hull_points) return;
  throw InputError("the qhull reference takes at most max_hull_points = " +
                   std::to_string(options.max_hull_points) + " wrenches, got " +
                   std::to_string(W.cols()));
}

// QhullQuality without the input check.
QualityResult HullQuality(const Wrenches& W) {
  QualityResult result;
  result.evaluator = Evaluator::kQhull;
  const double scale = W.colwise().norm().maxCoeff();
  const double boundary = kBoundaryTolerance * scale;

  const auto outside = [&](const std::string& degeneracy, bool with_facet) {
    const MinNormPointResult nearest = MinNormPoint(W);
    result.q = (nearest.origin_inside || nearest.distance <= boundary) ? 0.0 : -nearest.distance;
    if (with_facet && nearest.distance > 0.0) {
      result.has_facet = true;
      result.facet_normal = -nearest.point / nearest.distance;
      // The exact support in u, so that u . w <= offset holds on the input by construction;
      // it equals -distance to within MinNormPoint's gap tolerance.
      result.facet_offset = (W.transpose() * result.facet_normal).maxCoeff();
    }
    if (!degeneracy.empty()) result.degeneracy = degeneracy;
  };

  const int rank = AffineRank(W, kRankTolerance);
  if (rank < 6) {
    outside("lower-dimensional hull (rank " + std::to_string(rank) + ")", false);
    result.force_closure = result.q > 0.0;
    return result;
  }

  HullFacets hull;
  std::string failures;
  for (const char* command : kAttempts) {
    ++result.iterations;
    hull = RunQhull(W, command);
    if (hull.status == 0) break;
    if (!failures.empty()) failures += "; ";
    failures += "'" + std::string(command + 6) + "' failed with status " +
                std::to_string(hull.status) + " (" + FirstErrorLine(hull.message) + ")";
  }
  if (hull.status != 0) {
    throw std::runtime_error("qhull failed on " + std::to_string(W.cols()) +
                             " wrenches: " + failures);
  }
  if (result.iterations > 1) {
    result.degeneracy = "qhull retried with '" + std::string(kAttempts[result.iterations - 1] + 6) +
                        "' after " + failures;
  }
  result.facets = static_cast<int>(hull.normals.cols());

  // Exact supports of the input in each facet's outward direction.
  const Eigen::VectorXd support = (hull.normals.transpose() * W).rowwise().maxCoeff();
  Eigen::Index nearest = 0;
  const double min_support = support.minCoeff(&nearest);
  if (min_support < -boundary) {
    outside(result.degeneracy, true);
  } else {
    result.q = min_support <= boundary ? 0.0 : min_support;
    result.has_facet = true;
    result.facet_normal = hull.normals.col(nearest);
    result.facet_offset = min_support;
  }
  result.force_closure = result.q > 0.0;
  return result;
}

}  // namespace

int AffineRank(const Wrenches& W, double relative_tolerance) {
  if (W.cols() <= 1) return 0;
  const Wrenches centred = W.colwise() - W.rowwise().mean();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (sigma.size() == 0 || sigma[0] == 0.0) return 0;
  int rank = 0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) rank += sigma[i] > relative_tolerance * sigma[0];
  return rank;
}

QualityResult QhullQuality(const Wrenches& W, const QualityOptions& options) {
  // The columns are read as given, as L1 points, whatever options.metric says.
  internal::ValidateQualityInput(W, QualityOptions{});
  CheckHullSize(W, options);
  const internal::UnitScaled unit(W);
  return unit.Restore(HullQuality(unit.wrenches()));
}

namespace internal {

QualityResult ReferenceQuality(const Wrenches& W, const QualityOptions& options) {
  if (options.metric == Metric::kLinf) return HullQuality(MinkowskiSum(W, options));
  CheckHullSize(W, options);
  return HullQuality(W);
}

}  // namespace internal
}  // namespace trigrasp
