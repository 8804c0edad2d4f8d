#include "trigrasp/quality/internal/support_min_norm_point.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "trigrasp/quality/internal/fast_tolerances.h"

namespace trigrasp::internal {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Weights = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;
using End = SupportMinNormResult::End;

// Least squares min |A beta - b| for a 6 by c matrix A (c <= 6, columns in a[0..c-1]) by
// modified Gram-Schmidt with column pivoting, applied to b alongside, which is backward stable for
// least squares. Columns whose remaining norm is below 6 eps of the first pivot are dependent and
// get weight zero, as in a rank-revealing QR. Unrolled for the sizes of Wolfe's corral: Eigen's
// general QR costs more in bookkeeping than in arithmetic here.
void PivotedLeastSquares(Wrench a[6], int c, Wrench b, double beta[6]) {
  int perm[6];
  double r[6][6];
  double rhs[6];
  double norm2[6];
  for (int j = 0; j < c; ++j) {
    perm[j] = j;
    norm2[j] = a[j].squaredNorm();
  }
  int rank = 0;
  double first = 0.0;
  for (int k = 0; k < c; ++k) {
    int p = k;
    for (int j = k + 1; j < c; ++j) {
      if (norm2[j] > norm2[p]) p = j;
    }
    if (p != k) {
      std::swap(a[k], a[p]);
      std::swap(perm[k], perm[p]);
      std::swap(norm2[k], norm2[p]);
      for (int i = 0; i < k; ++i) std::swap(r[i][k], r[i][p]);
    }
    const double length = a[k].norm();  // recomputed: the running norms only choose the pivot
    if (k == 0) first = length;
    if (!(length > 6.0 * std::numeric_limits<double>::epsilon() * first)) break;
    a[k] /= length;
    r[k][k] = length;
    for (int j = k + 1; j < c; ++j) {
      r[k][j] = a[k].dot(a[j]);
      a[j] -= r[k][j] * a[k];
      norm2[j] = a[j].squaredNorm();
    }
    rhs[k] = a[k].dot(b);
    b -= rhs[k] * a[k];
    rank = k + 1;
  }
  double x[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (int k = rank - 1; k >= 0; --k) {
    double v = rhs[k];
    for (int j = k + 1; j < rank; ++j) v -= r[k][j] * x[j];
    x[k] = v / r[k][k];
  }
  for (int k = 0; k < c; ++k) beta[perm[k]] = k < rank ? x[k] : 0.0;
}

// Minimum-norm point of the affine hull of the corral's points: weights alpha, summing to 1.
// Least squares on the edge vectors with a rank-revealing factorisation, which stays accurate when
// the corral is close to affinely dependent (cone edges of one contact are coplanar).
bool AffineMinNorm(const SupportSimplex& points, Weights* alpha) {
  const int k = static_cast<int>(points.cols());
  alpha->resize(k);
  if (k == 1) {
    (*alpha)(0) = 1.0;
    return true;
  }
  Wrench edges[6];
  for (int i = 1; i < k; ++i) edges[i - 1] = points.col(i) - points.col(0);
  double beta[6];
  PivotedLeastSquares(edges, k - 1, -points.col(0), beta);
  double sum = 0.0;
  for (int i = 0; i < k - 1; ++i) {
    if (!std::isfinite(beta[i])) return false;
    (*alpha)(i + 1) = beta[i];
    sum += beta[i];
  }
  (*alpha)(0) = 1.0 - sum;
  return true;
}

template <class Support>
class Search {
 public:
  Search(const Support& support, double scale, double cutoff, SupportMinNormResult* out)
      : support_(support), scale_(scale), cutoff_(cutoff), out_(*out), corral_(out->simplex) {}

  void Run(const Wrench& start_direction) {
    out_.end = Wolfe(start_direction);
    if (out_.end == End::kFullSimplex) out_.end = Complete();
  }

 private:
  // Support query with its count and the cutoff test: true when h proves Q < cutoff.
  bool Query(const Wrench& u, Wrench* point, double* value) {
    ++out_.queries;
    *value = support_(u, point);
    return *value < cutoff_ - kCutoffMargin;
  }
  End BelowCutoff(double bound) {
    out_.value = bound;
    return End::kBelowCutoff;
  }
  End Fail(const char* why) {
    out_.failure = why;
    return End::kFailed;
  }

  // kFullSimplex here means "the origin is in the corral's hull": Complete() finishes it.
  End Wolfe(const Wrench& start_direction);
  End Complete();

  const Support& support_;
  const double scale_;
  const double cutoff_;
  SupportMinNormResult& out_;
  SupportSimplex& corral_;
};

// Wolfe's algorithm with support queries: a finite active-set method, exact up to rounding.
template <class Support>
End Search<Support>::Wolfe(const Wrench& start_direction) {
  Wrench s;
  double h;
  if (Query(start_direction, &s, &h)) return BelowCutoff(h);
  corral_.resize(6, 1);
  corral_.col(0) = s;
  Weights lambda(1), alpha;
  lambda(0) = 1.0;
  Wrench x = s;
  const double zero = kZeroTol * scale_;
  for (int major = 0; major < kMaxWolfeIterations; ++major) {
    const double norm = x.norm();
    if (norm <= zero || corral_.cols() == 7) return End::kFullSimplex;
    const Wrench u = -x / norm;
    if (Query(u, &s, &h)) return BelowCutoff(h);
    // h = -x.s / |x|: optimal when x.s >= x.x up to rounding.
    if (x.squaredNorm() + h * norm <= kGapTol * scale_ * scale_ &&
        norm + h <= kGapDistanceTol * scale_) {
      out_.value = -norm;
      out_.direction = u;
      return End::kOutside;
    }
    const int k = static_cast<int>(corral_.cols());
    corral_.conservativeResize(6, k + 1);
    corral_.col(k) = s;
    lambda.conservativeResize(k + 1);
    lambda(k) = 0.0;
    for (int minor = 0; minor <= 7; ++minor) {
      if (!AffineMinNorm(corral_, &alpha)) return Fail("singular corral");
      if (alpha.minCoeff() > kBaryTol) {
        lambda = alpha;
        break;
      }
      // Step from lambda towards alpha until a weight reaches zero; drop the zero weights.
      double theta = 1.0;
      for (int i = 0; i < alpha.size(); ++i) {
        if (alpha(i) <= kBaryTol && lambda(i) - alpha(i) > 0.0) {
          theta = std::min(theta, lambda(i) / (lambda(i) - alpha(i)));
        }
      }
      lambda = lambda + theta * (alpha - lambda);
      int write = 0;
      Eigen::Index drop = 0;
      lambda.minCoeff(&drop);
      for (int i = 0; i < lambda.size(); ++i) {
        if (i == drop || lambda(i) <= kBaryTol) continue;
        if (write != i) {
          corral_.col(write) = corral_.col(i);
          lambda(write) = lambda(i);
        }
        ++write;
      }
      corral_.conservativeResize(6, write);
      lambda.conservativeResize(write);
      lambda /= lambda.sum();
    }
    x = corral_ * lambda;
  }
  return Fail("minimum-norm point did not terminate");
}

// The origin is in the hull of the corral: add support points orthogonal to its affine span
// until it is a full-dimensional simplex, or find the hull flat in some direction.
template <class Support>
End Search<Support>::Complete() {
  while (corral_.cols() < 7) {
    const int k = static_cast<int>(corral_.cols());
    Wrench v;
    if (k == 1) {
      v = Wrench::UnitX();
    } else {
      Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6> edges(6, k - 1);
      for (int i = 1; i < k; ++i) edges.col(i - 1) = corral_.col(i) - corral_.col(0);
      Eigen::HouseholderQR<Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 6>> qr(edges);
      const Matrix6 q = qr.householderQ();
      v = q.col(k - 1);
    }
    Wrench plus, minus;
    double h_plus, h_minus;
    if (Query(v, &plus, &h_plus)) return BelowCutoff(h_plus);
    if (Query(-v, &minus, &h_minus)) return BelowCutoff(h_minus);
    const double base = v.dot(corral_.col(0));
    const double up = h_plus - base;
    const double down = h_minus + base;
    if (std::max(up, down) <= kFlatTol * scale_) return End::kLowerDimensional;
    corral_.conservativeResize(6, k + 1);
    corral_.col(k) = up >= down ? plus : minus;
  }
  return End::kFullSimplex;
}

}  // namespace

template <class Support>
SupportMinNormResult SupportMinNormPoint(const Support& support, const Wrench& start_direction,
                                         double scale, double cutoff) {
  SupportMinNormResult result;
  Search<Support>(support, scale, cutoff, &result).Run(start_direction);
  return result;
}

template SupportMinNormResult SupportMinNormPoint(const L1Support&, const Wrench&, double, double);
template SupportMinNormResult SupportMinNormPoint(const LinfSupport&, const Wrench&, double,
                                                  double);

}  // namespace trigrasp::internal
