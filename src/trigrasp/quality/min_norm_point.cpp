#include "trigrasp/quality/min_norm_point.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

#include "trigrasp/error.h"

namespace trigrasp {
namespace {

// The algorithm for points of Rows dimensions (6: wrenches).
template <int Rows>
using Points = Eigen::Matrix<double, Rows, Eigen::Dynamic>;
template <int Rows>
using Point = Eigen::Matrix<double, Rows, 1>;

template <int Rows>
struct Solution {
  Point<Rows> point;
  double distance = 0.0;
  double lower_bound = 0.0;
  std::vector<int> active;
  std::vector<double> weights;
  bool origin_inside = false;
  bool converged = true;
  int iterations = 0;
};

// Columns of the difference matrix whose QR pivot falls below this fraction of the largest one
// are treated as dependent: the active set is then affinely dependent and the minimiser puts no
// weight on them, so the next minor step drops them.
constexpr double kAffineRankThreshold = 1e-11;

// Weights mu (summing to 1) of the point of aff{P_S} nearest to the origin. The differences are
// taken from the column that currently carries the most weight, the one least likely to leave.
template <int Rows>
std::vector<double> AffineMinimizer(const Eigen::Ref<const Points<Rows>>& P,
                                    const std::vector<int>& S, const std::vector<double>& lambda) {
  const int k = static_cast<int>(S.size());
  std::vector<double> mu(k, 0.0);
  if (k == 1) {
    mu[0] = 1.0;
    return mu;
  }
  const int base =
      static_cast<int>(std::max_element(lambda.begin(), lambda.end()) - lambda.begin());
  const Point<Rows> p_b = P.col(S[base]);
  Points<Rows> D(P.rows(), k - 1);
  for (int i = 0, c = 0; i < k; ++i) {
    if (i != base) D.col(c++) = P.col(S[i]) - p_b;
  }
  Eigen::ColPivHouseholderQR<Points<Rows>> qr(D);
  qr.setThreshold(kAffineRankThreshold);
  const Eigen::VectorXd a = qr.solve(-p_b);
  double rest = 1.0;
  for (int i = 0, c = 0; i < k; ++i) {
    if (i == base) continue;
    mu[i] = a[c++];
    rest -= mu[i];
  }
  mu[base] = rest;
  return mu;
}

template <int Rows>
Point<Rows> Combine(const Eigen::Ref<const Points<Rows>>& P, const std::vector<int>& S,
                    const std::vector<double>& w) {
  Point<Rows> x = Point<Rows>::Zero(P.rows());
  for (size_t i = 0; i < S.size(); ++i) x += w[i] * P.col(S[i]);
  return x;
}

template <int Rows>
Solution<Rows> Solve(const Eigen::Ref<const Points<Rows>>& P, const MinNormPointOptions& options) {
  const Eigen::Index n = P.cols();
  if (n == 0) throw InputError("minimum-norm point of an empty point set");
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!P.col(i).allFinite()) {
      throw InputError("minimum-norm point: column " + std::to_string(i) + " is not finite");
    }
  }
  Solution<Rows> result;
  result.point = Point<Rows>::Zero(P.rows());
  Eigen::Index start = 0;
  const double s = P.colwise().norm().maxCoeff(&start);
  P.colwise().squaredNorm().minCoeff(&start);
  if (s == 0.0) {
    result.active = {0};
    result.weights = {1.0};
    result.origin_inside = true;
    return result;
  }
  const int max_iterations =
      options.max_iterations > 0 ? options.max_iterations : static_cast<int>(50 * (n + 7));

  std::vector<int> S = {static_cast<int>(start)};
  std::vector<double> lambda = {1.0};
  Point<Rows> x = P.col(start);
  Eigen::VectorXd dots;
  bool converged = false;
  while (result.iterations < max_iterations) {
    const double xx = x.squaredNorm();
    const double norm_x = std::sqrt(xx);
    if (norm_x <= options.inside_tolerance * s) {
      converged = true;
      break;
    }
    // Major step: the column most opposed to x. Wolfe's rule x.x - x.p_j <= eps, scaled so that
    // it bounds the error of the distance itself: dist >= x.p_j / |x| = |x| - gap / |x|.
    dots.noalias() = P.transpose() * x;
    Eigen::Index j = 0;
    const double min_dot = dots.minCoeff(&j);
    if (xx - min_dot <= options.gap_tolerance * s * norm_x) {
      converged = true;
      break;
    }
    if (std::find(S.begin(), S.end(), static_cast<int>(j)) != S.end()) {
      converged = true;  // no representable progress is left
      break;
    }
    const std::vector<int> S_before = S;
    const std::vector<double> lambda_before = lambda;
    S.push_back(static_cast<int>(j));
    lambda.push_back(0.0);

    // Minor steps: move towards the affine minimiser of S until it lies inside the simplex.
    while (result.iterations < max_iterations) {
      ++result.iterations;
      const std::vector<double> mu = AffineMinimizer<Rows>(P, S, lambda);
      const bool inside_simplex =
          std::all_of(mu.begin(), mu.end(), [&](double m) { return m > options.weight_tolerance; });
      if (inside_simplex) {
        lambda = mu;
        break;
      }
      double theta = 1.0;
      for (size_t i = 0; i < S.size(); ++i) {
        if (mu[i] <= options.weight_tolerance && mu[i] < lambda[i]) {
          theta = std::min(theta, lambda[i] / (lambda[i] - mu[i]));
        }
      }
      theta = std::clamp(theta, 0.0, 1.0);
      size_t write = 0;
      double sum = 0.0;
      for (size_t i = 0; i < S.size(); ++i) {
        const double w = theta * mu[i] + (1.0 - theta) * lambda[i];
        if (w > options.weight_tolerance) {
          S[write] = S[i];
          lambda[write] = w;
          sum += w;
          ++write;
        }
      }
      if (write == 0) {  // cannot happen in exact arithmetic; keep the best column
        write = 1;
        lambda[0] = sum = 1.0;
      }
      S.resize(write);
      lambda.resize(write);
      for (double& w : lambda) w /= sum;
    }
    const Point<Rows> next = Combine<Rows>(P, S, lambda);
    // Each major step strictly decreases |x| in exact arithmetic; when rounding stops that, x is
    // as good as this arithmetic can make it.
    if (next.squaredNorm() >= xx) {
      S = S_before;
      lambda = lambda_before;
      converged = true;
      break;
    }
    x = next;
  }
  result.point = x;
  result.distance = x.norm();
  result.converged = converged;
  result.origin_inside = result.distance <= options.inside_tolerance * s;
  if (result.distance > 0.0) {
    const double lb = (P.transpose() * x).minCoeff() / result.distance;
    result.lower_bound = std::clamp(lb, 0.0, result.distance);
  }
  result.active = S;
  result.weights = lambda;
  return result;
}

template <typename Result, int Rows>
Result Copy(Solution<Rows>&& s) {
  Result r;
  r.point = s.point;
  r.distance = s.distance;
  r.lower_bound = s.lower_bound;
  r.active = std::move(s.active);
  r.weights = std::move(s.weights);
  r.origin_inside = s.origin_inside;
  r.converged = s.converged;
  r.iterations = s.iterations;
  return r;
}

}  // namespace

MinNormPointResult MinNormPoint(const Eigen::Ref<const Eigen::Matrix<double, 6, Eigen::Dynamic>>& P,
                                const MinNormPointOptions& options) {
  return Copy<MinNormPointResult>(Solve<6>(P, options));
}

}  // namespace trigrasp
